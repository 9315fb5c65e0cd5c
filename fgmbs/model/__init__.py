"""Plain description of a transmission and its model-file loader (no Exudyn)."""

from fgmbs.model.transmission import (  # noqa: F401
    Bearing,
    Gear,
    LoadSharingGroup,
    Mesh,
    ModelError,
    Operating,
    Rotor,
    Shaft,
    SolverSettings,
    Spline,
    StiffnessCurve,
    Transmission,
)
from fgmbs.model.loader import load_model  # noqa: F401
