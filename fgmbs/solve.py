"""Run one simulation: choose the step, build the Exudyn system, integrate
with Exudyn's explicit Runge-Kutta solver, watch for divergence, and collect
the sensors into `Results`."""

from __future__ import annotations

import sys
import time as clock
from dataclasses import dataclass

import exudyn as exu
import numpy as np

from fgmbs.builder import build
from fgmbs.model.transmission import Transmission
from fgmbs.physics import modal
from fgmbs.physics.assembly import Assembly, assemble
from fgmbs.postprocess import element_series
from fgmbs.results import Results

RUNAWAY_DISPLACEMENT = 1e-3  # [m] a lateral displacement no gearbox survives: the integration has diverged
CHECK_EVERY = 500  # steps between divergence checks and progress updates


class SimulationDiverged(RuntimeError):
    """The integration blew up; the message names the likely cause and a stable step."""


@dataclass(frozen=True)
class RunPlan:
    step: float  # [s]
    step_reason: str
    stable_step: float  # [s]
    highest_frequency: float  # highest natural frequency of the linearised model [Hz]
    duration: float  # [s]
    transient: float  # [s]
    steps: int


def plan(asm: Assembly, duration: float | None = None, step: float | None = None) -> RunPlan:
    """Step, transient and duration: given values first, then the model
    file's [solver], then what the linearised model implies."""
    s = asm.transmission.solver
    choice = modal.choose_step(asm)
    h = step or s.step or choice.step
    reason = "given" if (step or s.step) else choice.reason
    transient = s.transient if s.transient is not None else modal.transient_bound(asm)
    slowest = modal.excitation_periods(asm)[0][0]
    total = duration or s.duration or transient + s.averaging_turns * slowest
    steps = int(np.ceil(total / h - 1e-6))  # never end short of the last averaging period
    return RunPlan(h, reason, choice.stable_step, choice.highest_frequency, total, min(transient, total / 2), steps)


def simulate(
    t: Transmission,
    duration: float | None = None,
    step: float | None = None,
    progress: bool = True,
    solver: str = "RK44",
    initial: tuple[np.ndarray, np.ndarray] | None = None,
) -> Results:
    """Simulate a transmission, from `initial` = (coordinates, velocities) in
    Assembly order or, by default, from its static state under load at rest."""
    asm = assemble(t)
    run = plan(asm, duration, step)
    q0, v0 = initial if initial is not None else (asm.static_state(), np.zeros(asm.n))
    model = build(asm, q0, v0, asm.initial_slip(q0))
    mbs = model.mbs
    lateral = np.array([j for g in t.gears for j in (asm.start[g], asm.start[g] + 1)])
    record = t.solver.record_every

    settings = exu.SimulationSettings()
    settings.timeIntegration.numberOfSteps = run.steps
    settings.timeIntegration.endTime = run.steps * run.step
    settings.timeIntegration.verboseMode = 0
    settings.timeIntegration.explicit.computeEndOfStepAccelerations = False  # saves a fifth RHS call per step
    settings.solution.file.write = False
    settings.timeIntegration.automaticStepSize = False
    settings.solution.sensors.writePeriod = run.step * record * (1 - 1e-9)
    settings.show.computationTime = False
    settings.show.statistics = False

    bar = _progress_bar(run.duration, t.name) if progress else None
    failure = {}
    counter = [0]
    check_every = max(1, min(CHECK_EVERY, run.steps // 50))

    def monitor(mbs_, time_now):
        counter[0] += 1
        if counter[0] % check_every:
            return True
        q = mbs_.systemData.GetODE2Coordinates()
        if not np.all(np.isfinite(q)):
            failure.update(time=time_now, what="a coordinate became NaN or infinite")
            return False
        worst = np.abs(q[lateral]).max()
        if worst > RUNAWAY_DISPLACEMENT:
            failure.update(time=time_now, what=f"a lateral displacement reached {worst * 1e3:.2f} mm")
            return False
        if bar is not None:
            bar.update(time_now - bar.n)
        return True

    mbs.SetPreStepUserFunction(monitor)
    started = clock.perf_counter()
    # Exudyn warns on every run that the mesh elements allocate their result vectors each step; that cost is
    # measured in scripts/bench.py, the warning would only hide our own output
    exu.config.printToConsole = False
    try:
        mbs.SolveDynamic(settings, solverType=getattr(exu.DynamicSolverType, solver))
    except RuntimeError as exc:  # Exudyn reports a failed step as a generic RuntimeError
        failure.setdefault("time", float("nan"))
        failure.setdefault("what", f"Exudyn stopped: {exc}")
    finally:
        exu.config.printToConsole = True
    wall = clock.perf_counter() - started
    if bar is not None:
        bar.close()
    time, q, v, slip = _collect(model, asm)
    bad = ~np.all(np.isfinite(q), axis=1) | (np.abs(q[:, lateral]).max(axis=1, initial=0.0) > RUNAWAY_DISPLACEMENT)
    if bad.any() and not failure:  # blew up between two checks
        failure.update(time=float(time[np.argmax(bad)]), what="a coordinate became NaN or ran away")
    if failure:
        raise SimulationDiverged(
            f"{t.source}: the integration diverged at t = {failure['time']:.4g} s ({failure['what']}). "
            f"The step {run.step:.3g} s is likely above the stability limit of this model or the model is "
            f"non-physical; the linearised model is stable below about {run.stable_step / modal.STEP_SAFETY:.3g} s: "
            f"try --step {run.stable_step / 2:.3g}. No results were written."
        )
    series = {"q": q, "v": v, "slip": slip, **element_series(asm, time, q, v, slip)}
    info = {
        "model": t.name,
        "source": t.source,
        "content_hash": t.content_hash,
        "solver": solver,
        "duration_s": run.steps * run.step,
        "step_s": run.step,
        "step_reason": run.step_reason,
        "stable_step_s": run.stable_step,
        "highest_natural_frequency_Hz": run.highest_frequency,
        "steps": run.steps,
        "wall_s": wall,
        "transient_s": run.transient,
        "dof_names": asm.dof_names,
        "nominal_force_N": asm.kin.nominal_force,
        "steps_per_s": run.steps / wall,
        "realtime_factor": run.steps * run.step / wall,
    }
    return Results(time, series, info)


def _collect(model, asm: Assembly) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Sensor data -> time [s], coordinates and velocities in Assembly order,
    and the slip of every spline [m]."""
    mbs = model.mbs
    time = None
    q = v = None
    for body, sensor in model.coordinate_sensors.items():
        data = mbs.GetSensorStoredData(sensor)
        vel = mbs.GetSensorStoredData(model.velocity_sensors[body])
        if time is None:
            time = data[:, 0]
            q = np.zeros((len(time), asm.n))
            v = np.zeros((len(time), asm.n))
        i = asm.start[body]
        width = data.shape[1] - 1
        q[:, i : i + width] = data[:, 1:]
        v[:, i : i + width] = vel[:, 1:]
    slip = np.zeros((len(time), asm.slip_size))
    for k, gear in enumerate(asm.spline_params):
        slip[:, 2 * k : 2 * k + 2] = mbs.GetSensorStoredData(model.slip_sensors[gear])[:, 1:3]
    return time, q, v, slip


def _progress_bar(duration: float, name: str):
    from tqdm import tqdm

    return tqdm(
        total=duration,
        desc=f"simulating {name}",
        unit="s sim",
        file=sys.stderr,
        bar_format="{desc}: {percentage:3.0f}%|{bar}| {n:.3f}/{total:.3f} s [{elapsed}<{remaining}]",
    )
