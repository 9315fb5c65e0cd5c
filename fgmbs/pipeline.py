"""One simulation from model to load sharing: the chain the command line, the
studies and the calibration share, with averaging that can continue, whole
periods at a time, until the coefficients' stated errors (90 % errors of
the harmonic-regression means, fgmbs.load_sharing) are below a tolerance."""

from __future__ import annotations

import warnings
from collections.abc import Callable
from dataclasses import asdict, dataclass, replace

import numpy as np

from fgmbs.load_sharing import ESTIMATOR, LoadSharing, Window, load_sharing
from fgmbs.model.transmission import RunError, Transmission
from fgmbs.physics import modal
from fgmbs.physics.assembly import Assembly
from fgmbs.results import Results
from fgmbs.solve import RunLengthWarning, Simulation

# without --max-duration a tolerance run averages at most this many planned windows, and at least this many
# hunting periods (modal.hunting_period: a study case whose excitation is stage I's face gears has one of 29 of
# their turns, beyond ten windows of 2)
MAX_DURATION_FACTOR = 10
MAX_DURATION_HUNTING = 2
# a tolerance counts as out of reach when even this many times the 1/sqrt(n) floor of max_duration is above it:
# the stated error of a short window, a sandwich over few blocks, scatters about the line longer windows follow
FLOOR_MARGIN = 2.0
# a tolerance below it is first checked against what the step resolves (one more short run at half the step):
# halving the step moves the reference machine's coefficients by 2e-5 (tests/integration/test_spline_sticking.py),
# so from 1e-4 up the step cannot be what limits a tolerance, and no run pays for the check
STEP_CHECK = 1e-4


@dataclass(frozen=True)
class Precision:
    """How far tolerance-driven averaging got."""

    tolerance: float  # asked stated error of every pair coefficient [-]
    standard_error: float  # the largest stated error reached [-] (inf: fewer than two periods)
    worst: str  # the coefficient that has it (a pair, or "PAIR global")
    met: bool
    periods: int  # whole periods averaged
    max_duration: float  # [s] the limit the run was allowed
    floor: float | None = None  # out of reach: the least error max_duration can give, where the run stopped at once
    # below what the step resolves: how far halving the step moves a coefficient (step_resolution), where the run
    # stopped at once
    step_floor: float | None = None
    estimator: str = ESTIMATOR


@dataclass
class Run:
    transmission: Transmission
    assembly: Assembly
    results: Results  # with the coefficient series `dlsc.MESH` added
    load_sharing: LoadSharing
    precision: Precision | None = None  # with a tolerance only


def simulate_and_share(
    transmission: Transmission,
    duration: float | None = None,
    step: float | None = None,
    progress: bool = True,
    tolerance: float | None = None,
    max_duration: float | None = None,
    customize: Callable | None = None,
) -> Run:
    """Simulate and compute the load-sharing coefficients. With `tolerance`,
    averaging continues, whole periods of the slowest excitation at a time,
    until every pair coefficient's stated error is below it or the run
    reaches `max_duration` [s] (default: MAX_DURATION_FACTOR planned windows
    after the transient, at least MAX_DURATION_HUNTING hunting periods)."""
    if tolerance is not None and not (np.isfinite(tolerance) and tolerance > 0):
        raise RunError(f"{transmission.source}: --tolerance {tolerance!r}: expected a positive error, e.g. 0.01")
    sim = Simulation(transmission, duration, step, progress, customize=customize)
    p = sim.plan
    sim.advance(p.steps * p.step)
    if tolerance is None:
        precision, results = None, sim.results()
        ls = load_sharing(results, sim.asm)
    else:
        hunting = modal.hunting_period(sim.asm) or 0
        most = max(MAX_DURATION_FACTOR * p.periods, MAX_DURATION_HUNTING * hunting)
        limit = max_duration if max_duration is not None else p.transient + most * p.period
        if limit < p.duration - 1e-12:
            sim.close()
            raise RunError(
                f"{transmission.source}: --max-duration {limit:.4g} s is shorter than the planned run of {p.duration:.4g} s; "
                "give a longer one"
            )
        resolution = step_resolution(sim, customize) if tolerance < STEP_CHECK else 0.0
        precision, results, ls = average_to_tolerance(sim, tolerance, limit, resolution)
        results.info = replace(results.info, precision=asdict(precision))
    sim.close()
    results.series.update({f"dlsc.{name}": series for name, series in ls.series.items()})
    return Run(transmission, sim.asm, results, ls, precision)


def step_resolution(sim: Simulation, customize: Callable | None = None) -> float:
    """How far halving the step moves the pair coefficients (the largest move, in its group's convention or
    globally): `sim`'s run and one at half its step from the same static start, both averaged over the
    transient's first whole period. The window's own error is the same in both, so the difference is the
    step's: RK4's error falls like h^4, and the move is 15/16 of the error at the step."""
    p = sim.plan
    window = Window(p.transient, p.transient + p.period, p.period, p.period_label, 1)
    coarse = load_sharing(sim.results(), sim.asm, window).pairs
    with warnings.catch_warnings():  # its one period is all it is for: the plan's floor is the main run's concern
        warnings.simplefilter("ignore", RunLengthWarning)
        half = Simulation(sim.transmission, window.end, p.step / 2, progress=False, customize=customize)
    half.advance(window.end)
    fine = load_sharing(half.results(), half.asm, window).pairs
    half.close()
    return max(max(abs(fine[n].mean - c.mean), abs(fine[n].mean_global - c.mean_global)) for n, c in coarse.items())


def periods_for(standard_error: float, periods: int, tolerance: float) -> int:
    """Fewest whole periods whose stated error falls below `tolerance`, for
    a per-period scatter s = standard_error sqrt(periods): SE_n = s / sqrt(n)
    < tolerance  <=>  n > (s / tolerance)^2 (the sandwich error of
    fgmbs.load_sharing falls like 1/sqrt(n) with the residual's blocks)."""
    if not np.isfinite(standard_error):
        return max(periods + 1, 2)
    scatter = standard_error * np.sqrt(periods)
    return int(np.floor((scatter / tolerance) ** 2)) + 1


def average_to_tolerance(
    sim: Simulation, tolerance: float, max_duration: float, step_floor: float = 0.0
) -> tuple[Precision, Results, LoadSharing]:
    """Continue `sim` by whole periods until every pair's stated error is
    below `tolerance` or `max_duration` [s] is reached; how far it got, and
    the results and coefficients it stopped at. Each continuation runs
    half the periods the scatter so far predicts (`periods_for`), at least one:
    a scatter estimated from few periods is biased high, and halving the
    distance stops within a period of the count the scatter implies instead
    of overshooting it. Below the hunting period (LoadSharing.proven_from,
    17 O10 turns on the reference machine) it goes straight there: a
    shorter window's stated error does not see the lines slower than it
    (modal.hunting_period) and is too wide to predict from (on the baseline
    0.03 at 2 turns, 0.002 at 17). From
    there a tolerance below the floor that `max_duration` can reach at that
    rate, even from an error FLOOR_MARGIN times too high, stops at once and
    says the floor; so does a tolerance below `step_floor`, what the step
    resolves (step_resolution): no averaging gets below the step's own
    error."""
    p = sim.plan
    most = int(np.floor((max_duration - p.transient) / p.period + 1e-9))
    while True:
        results = sim.results()
        ls = load_sharing(results, sim.asm)
        errors = ls.standard_errors()
        worst = max(errors, key=errors.get)
        n = ls.window.periods
        if step_floor > tolerance:
            return (
                Precision(tolerance, errors[worst], worst, False, n, max_duration, step_floor=step_floor),
                results,
                ls,
            )
        proven = ls.proven_from or most + 1  # a model without a hunting period never proves its errors
        if (errors[worst] < tolerance and n >= proven) or n >= most:
            met = bool(errors[worst] < tolerance and n >= proven)
            return Precision(tolerance, errors[worst], worst, met, n, max_duration), results, ls
        if n < proven:
            sim.advance(p.transient + min(proven, most) * p.period)
            continue
        floor = errors[worst] * np.sqrt(n / most)
        if floor > FLOOR_MARGIN * tolerance:  # not looped on until max_duration
            return Precision(tolerance, errors[worst], worst, False, n, max_duration, floor), results, ls
        needed = max(periods_for(e, n, tolerance) for e in errors.values())
        sim.advance(p.transient + min(n + max(1, -(-(needed - n) // 2)), most) * p.period)
