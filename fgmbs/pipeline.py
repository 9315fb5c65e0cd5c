"""One simulation from model to load sharing: the chain the command line, the
studies and the calibration share."""

from __future__ import annotations

from dataclasses import dataclass

from fgmbs.load_sharing import LoadSharing, load_sharing
from fgmbs.model.transmission import Transmission
from fgmbs.physics.assembly import Assembly, assemble
from fgmbs.results import Results
from fgmbs.solve import simulate


@dataclass
class Run:
    transmission: Transmission
    assembly: Assembly
    results: Results  # with the coefficient series `dlsc.MESH` added
    load_sharing: LoadSharing


def run(t: Transmission, duration: float | None = None, step: float | None = None, progress: bool = True) -> Run:
    """Simulate and compute the load-sharing coefficients."""
    results = simulate(t, duration=duration, step=step, progress=progress)
    asm = assemble(t)
    ls = load_sharing(results, asm)
    results.series.update({f"dlsc.{name}": series for name, series in ls.series.items()})
    return Run(t, asm, results, ls)
