"""Sweep specs -> cases, and the pure, picklable evaluation of one case."""

from __future__ import annotations

import hashlib
import itertools
import json
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path


@dataclass(frozen=True)
class Case:
    """One simulation of a sweep: the model file, the swept values, fixed
    overrides and run options. Its key names it in the results store."""

    model: str
    params: dict
    fixed: dict = field(default_factory=dict)
    duration: float | None = None
    step: float | None = None
    histories: str | None = None  # folder to save the time histories to (not part of the key)

    @property
    def key(self) -> str:
        """Content hash of the model file, the overrides and the run options:
        the same case of a rerun has the same key, a changed model file a new one."""
        text = Path(self.model).read_bytes()
        spec = json.dumps(
            {"params": self.params, "fixed": self.fixed, "duration": self.duration, "step": self.step},
            sort_keys=True,
            default=float,
        )
        return hashlib.sha256(text + spec.encode()).hexdigest()[:20]


def cartesian(
    model: str,
    grid: dict[str, list],
    fixed: dict | None = None,
    duration: float | None = None,
    step: float | None = None,
) -> list[Case]:
    """Every combination of the grid's values, in the grid's order (first name slowest)."""
    names = list(grid)
    return [
        Case(str(model), dict(zip(names, values)), dict(fixed or {}), duration, step)
        for values in itertools.product(*(grid[n] for n in names))
    ]


def evaluate(case: Case) -> dict:
    """Simulate one case and return its row: parameters, coefficients, pinion
    displacements, wall time and status. Never raises for a bad value or a
    diverging run: those come back as status "failed" with the error."""
    from fgmbs.model import ModelError, load_model
    from fgmbs.pipeline import run
    from fgmbs.solve import SimulationDiverged

    started = time.perf_counter()
    row = {"key": case.key, "case": asdict(case), "params": case.params}
    try:
        t = load_model(case.model, {**case.fixed, **case.params})
        done = run(t, duration=case.duration, step=case.step, progress=False)
        results, ls = done.results, done.load_sharing
    except (ModelError, SimulationDiverged, ValueError) as exc:
        return {**row, "status": "failed", "error": str(exc), "wall_s": time.perf_counter() - started}
    if case.histories:
        results.save(Path(case.histories) / f"{case.key}.npz")
    dlsc = ls.as_dict()
    inside = (results.time >= ls.window.start) & (results.time <= ls.window.end)
    radial = {
        g: {
            "mean_um": float(results[f"spline_radius.{g}"][inside].mean() * 1e6),
            "max_um": float(results[f"spline_radius.{g}"][inside].max() * 1e6),
        }
        for g in (s.gear for s in t.splines)
    }
    return {
        **row,
        "status": "ok",
        "error": "",
        "dlsc": dlsc,
        "spline_radius": radial,
        "mean_torque_Nm": {n: p.mean_torque for n, p in ls.pairs.items()},
        "wall_s": time.perf_counter() - started,
    }
