"""Plain description of a transmission and its model-file loader (no Exudyn).

The loader is imported on first use of `load_model` (PEP 562): the physics
modules read the data classes of `fgmbs.model.transmission`, and the loader
calls physics (LTCA, kinematics), so importing it with the package would make
`import fgmbs.physics.involute` circular."""

from fgmbs.model.transmission import ModelError, RunError, Transmission

__all__ = ["ModelError", "RunError", "Transmission", "load_model"]


def __getattr__(name: str):
    if name == "load_model":
        from fgmbs.model.loader import load_model

        return load_model
    raise AttributeError(f"module 'fgmbs.model' has no attribute {name!r}")
