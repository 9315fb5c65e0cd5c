"""Results of one simulation: named time series and run information, saved
to and loaded from one .npz file."""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np


@dataclass
class Results:
    """`time` [s] and named series sampled at those times, SI units:
    `q`, `v` (samples x coordinates, names in info["dof_names"]),
    `mesh_force.NAME` (along the tooth normal; with [solver] record_every > 1
    the mean over each block of that many steps, its extremes in
    `mesh_force_peak.NAME` and `mesh_force_least.NAME`) [N], `mesh_deflection.NAME`
    (along the tooth normal) [m], `mesh_axial_force.NAME` (helical meshes:
    F_bn sin(beta_b), the flank's sign) [N], `gear_thrust.GEAR` (helical gears:
    the sum of their meshes' axial forces along the gear's axis) [N],
    `bearing_force.GEAR` (samples x 2) [N], `spline_force.GEAR` (samples x 2)
    [N], `spline_radius.GEAR` [m], `spline_slip.GEAR` (samples x 2, the point
    the spline shaft bends about) [m], `slip` (all of them, the first-order
    state), `pin_force.PLANET` (samples x 2: radial, tangential; a planet
    bearing's load) [N], `shaft_torque.NAME` [N m], `dlsc.NAME` [-]."""

    time: np.ndarray
    series: dict[str, np.ndarray]
    info: dict = field(default_factory=dict)

    def __getitem__(self, name: str) -> np.ndarray:
        return self.series[name]

    def coordinate(self, dof: str) -> np.ndarray:
        """One coordinate over time, by name ("O4.x", "O10.phi")."""
        return self.series["q"][:, self.info["dof_names"].index(dof)]

    def save(self, path: str | Path) -> Path:
        """Write time [s] in float64 and the series in float32 (7 significant
        digits, finer than any tolerance of the model), without the velocities
        `v` and the coefficient series `dlsc.*`, which follow from the rest:
        a baseline run is then ~100 MB instead of ~300 MB, written in a second."""
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        kept = {
            f"series:{k}": v.astype(np.float32)
            for k, v in self.series.items()
            if k != "v" and not k.startswith("dlsc.")
        }
        np.savez(path, time=self.time, info=np.array(json.dumps(self.info, default=float)), **kept)
        return path

    @classmethod
    def load(cls, path: str | Path) -> Results:
        with np.load(path) as data:
            series = {k.split(":", 1)[1]: data[k] for k in data.files if k.startswith("series:")}
            return cls(data["time"], series, json.loads(str(data["info"])))
