"""Element forces from the recorded motion: the same force laws as the
connectors (fgmbs.physics.force_laws) evaluated on the sampled states."""

from __future__ import annotations

import numpy as np

from fgmbs.physics.assembly import Assembly


def element_series(
    asm: Assembly, time: np.ndarray, q: np.ndarray, v: np.ndarray, slip: np.ndarray
) -> dict[str, np.ndarray]:
    """Mesh forces and deflections, bearing and spline forces, spline radial
    displacements and slips, and shaft torques over time."""
    t = asm.transmission
    out = {}
    x, _, _ = asm.mesh_states(time, q, v)
    force = asm.mesh_forces(time, q, v)
    for j, name in enumerate(asm.mesh_names):
        out[f"mesh_deflection.{name}"] = x[:, j]
        out[f"mesh_force.{name}"] = force[:, j]
    bearing = asm.bearing_forces(q, v)
    for i, b in enumerate(t.bearings):
        out[f"bearing_force.{b.gear}"] = bearing[:, 2 * i : 2 * i + 2]
    for s in t.splines:
        j = asm.start[s.gear]
        out[f"spline_force.{s.gear}"] = np.stack(asm.spline_forces(s.gear, q, v, slip)[:2], axis=-1)
        out[f"spline_radius.{s.gear}"] = np.hypot(q[:, j], q[:, j + 1])
        k = 2 * list(asm.spline_params).index(s.gear)
        out[f"spline_slip.{s.gear}"] = slip[:, k : k + 2]
    for i, s in enumerate(t.shafts):
        out[f"shaft_torque.{s.name}"] = asm.shaft_torque(i, q, v)
    return out
