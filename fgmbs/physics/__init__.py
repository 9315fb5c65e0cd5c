"""Pure physics of gear transmissions: geometry and kinematics, force laws,
error excitation, mesh stiffness curves and the linearised system. No Exudyn."""
