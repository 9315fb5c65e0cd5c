"""fgmbs: vibration and load sharing of gear transmissions as Exudyn multibody systems."""

__version__ = "0.1.0"
