"""Results of one simulation: named time series and the run's record, saved
to and loaded from one .npz file."""

from __future__ import annotations

import json
import zipfile
from dataclasses import MISSING, asdict, dataclass, fields
from pathlib import Path

import numpy as np

from fgmbs.model.transmission import RunError

FULL_PRECISION = ("mesh_force.", "mesh_force_peak.", "mesh_force_least.")  # saved in float64 by default
# left out by default besides the velocities: what follows exactly from the mesh forces (fgmbs.load_sharing,
# fgmbs.postprocess.axial_forces)
DERIVED = ("dlsc.", "mesh_axial_force.", "gear_thrust.")


@dataclass(frozen=True)
class RunRecord:
    """What one run was and how it went, filled by fgmbs.solve.run_record for every integrator (Exudyn,
    scipy's solve_ivp, the numba floor) and kept in the results file; the names are the JSON summary's."""

    model: str
    source: str  # the model file
    content_hash: str  # of the model file's content with its overrides
    solver: str  # the integrator ("RK44", "solve_ivp RK45", "RK4 (numba)")
    duration_s: float  # simulated time: the run's end, after the last sample with record_every > 1
    step_s: float
    step_reason: str
    stable_step_s: float  # the longest stable RK4 step
    highest_natural_frequency_Hz: float  # of the linearised model
    steps: int  # integration steps (solve_ivp: right-hand-side evaluations, it reports no step count)
    wall_s: float  # wall time of the integration alone
    transient_s: float
    averaging_floor_periods: int  # fewest periods that make the coefficients meaningful
    averaging_floor_reason: str
    warnings: tuple[str, ...]  # the plan's RunLengthWarning sentences
    dof_names: tuple[str, ...]  # the columns of `q` and `v`
    nominal_force_N: dict[str, float]  # mesh -> nominal tooth-normal force
    steps_per_s: float  # nan for a run that took no wall time
    realtime_factor: float  # simulated over wall time
    # with --tolerance: how far the averaging got (fgmbs.pipeline.Precision as a dict), else None
    precision: dict | None = None
    ramp: dict | None = None  # a run-up's ramp (fgmbs.physics.ramp.Ramp.as_dict), else None: a steady run

    @classmethod
    def from_json(cls, text: str, path: Path) -> RunRecord:
        """The record a results file keeps; one from an fgmbs that recorded less is refused in one sentence,
        and what another fgmbs recorded beyond these fields is left out (a record is about the run, not needed
        to read its series: the long runs of scripts/error_bars.py had kept a `reference_periods`)."""
        data = json.loads(text)
        missing = [f.name for f in fields(cls) if f.name not in data and f.default is MISSING]
        if missing:
            raise RunError(
                f"{path}: the results file comes from an older fgmbs whose run record lacks {', '.join(missing)}; "
                "simulate the model again (fgmbs run MODEL --out FOLDER) to write it anew"
            )
        known = {f.name for f in fields(cls)}
        data = {k: v for k, v in data.items() if k in known}
        return cls(**{**data, "warnings": tuple(data["warnings"]), "dof_names": tuple(data["dof_names"])})


@dataclass
class Results:
    """`time` [s] and named series sampled at those times, SI units:
    `q`, `v` (samples x coordinates, names in info.dof_names),
    `mesh_force.NAME` (along the tooth normal; with [solver] record_every > 1
    the mean over each block of that many steps, its extremes in
    `mesh_force_peak.NAME` and `mesh_force_least.NAME`) [N], `mesh_deflection.NAME`
    (along the tooth normal) [m], `transmission_error.NAME` (along the transverse
    line of action, from the bodies' motion: Assembly.transmission_errors) [m], `mesh_axial_force.NAME` (helical meshes:
    F_bn sin(beta_b), the flank's sign) [N], `gear_thrust.GEAR` (helical gears:
    the sum of their meshes' axial forces along the gear's axis) [N],
    `bearing_force.GEAR` (samples x 2) [N], `spline_force.GEAR` (samples x 2)
    [N], `spline_radius.GEAR` [m], `spline_slip.GEAR` (samples x 2, the point
    the spline shaft bends about) [m], `slip` (all of them, the first-order
    state), `pin_force.PLANET` (samples x 2: radial, tangential; a planet
    bearing's load) [N], `shaft_torque.NAME` [N m], `dlsc.NAME` [-]."""

    time: np.ndarray
    series: dict[str, np.ndarray]
    info: RunRecord

    def __getitem__(self, name: str) -> np.ndarray:
        return self.series[name]

    def coordinate(self, dof: str) -> np.ndarray:
        """One coordinate over time, by name ("O4.x", "O10.phi")."""
        return self.series["q"][:, self.info.dof_names.index(dof)]

    def save(self, path: str | Path, full: bool = False) -> Path:
        """Write a compressed .npz. By default: time [s] and the mesh forces (the
        coefficients' source: load_sharing of the file gives the summary's
        coefficients to the last bit) in float64, every other series in float32
        (7 significant digits, finer than any tolerance of the model), without
        the velocities `v` and the series that follow exactly from the mesh
        forces (`dlsc.*`, `mesh_axial_force.*`, `gear_thrust.*`): 96 MB for a
        baseline run. `full`: every series in float64 (baseline: 327 MB)."""
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        arrays = {"time": self.time, "info": np.array(json.dumps(asdict(self.info), default=float))}
        for name, values in self.series.items():
            if full or name.startswith(FULL_PRECISION):
                arrays[f"series:{name}"] = values
            elif name != "v" and not name.startswith(DERIVED):
                # a 2-D series column by column: one coordinate's history compresses better than one instant's
                # coordinates (sizes on docs/benchmarks.md)
                arrays[f"series:{name}"] = np.asfortranarray(values, dtype=np.float32)
        # zlib level 1, not np.savez_compressed's 6: on these noisy floats level 6 takes several times as long for
        # a file hardly smaller (measured on docs/benchmarks.md)
        with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED, compresslevel=1) as archive:
            for name, values in arrays.items():
                with archive.open(f"{name}.npy", "w", force_zip64=True) as member:
                    np.lib.format.write_array(member, values)
        return path

    @classmethod
    def load(cls, path: str | Path) -> Results:
        with np.load(path) as data:
            series = {k.split(":", 1)[1]: data[k] for k in data.files if k.startswith("series:")}
            return cls(data["time"], series, RunRecord.from_json(str(data["info"]), Path(path)))
