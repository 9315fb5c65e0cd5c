"""Plain description of a transmission and its model-file loader (no Exudyn)."""

from fgmbs.model.loader import load_model
from fgmbs.model.transmission import ModelError, RunError, Transmission

__all__ = ["ModelError", "RunError", "Transmission", "load_model"]
