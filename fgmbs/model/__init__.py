"""Plain description of a transmission and its model-file loader (no Exudyn)."""

from fgmbs.model.loader import load_model
from fgmbs.model.transmission import ModelError, Transmission

__all__ = ["ModelError", "Transmission", "load_model"]
