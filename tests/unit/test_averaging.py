"""Run length and tolerance-driven averaging (fgmbs.solve.plan, fgmbs.pipeline):
the floor of the averaging window, and the stopping rule of --tolerance on a
stream of white noise whose stated error is known."""

import re
from dataclasses import replace
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from fgmbs.modelfile import load_model
from fgmbs.physics.assembly import assemble
from fgmbs.pipeline import average_to_tolerance, periods_for
from fgmbs.results import Results
from fgmbs.solve import RunLengthWarning, plan, run_record

MODELS = Path(__file__).parents[2] / "models"
# the spur pair with a hunting tooth: 20 and 41 teeth, both gears eccentric; every pinion tooth meets every gear
# tooth once in lcm(20, 41) = 820 mesh cycles = 20 turns of the gear, the slowest excitation
HUNTING_PAIR = {
    "gear.gear.teeth": 41,
    "gear.gear.centre_mm": [91.5, 0.0, 0.0],  # r1 + r2 = 30 + 61.5 mm
    "gear.pinion.eccentricity_um": 5.0,
    "gear.gear.eccentricity_um": 5.0,
}


class NoiseStream:
    """A stand-in for fgmbs.solve.Simulation whose mesh force is F_nom (1 + sigma e) with e i.i.d. standard
    normal, 64 samples a period, no transient: the true coefficient is 1, and the stated error of n periods
    is Student's t_0.95 sigma / sqrt(64 n), as for any white noise (fgmbs.load_sharing)."""

    samples_per_period = 64

    def __init__(self, asm, sigma, periods):
        self.asm, self.sigma = asm, sigma
        period = 1.0 / asm.kin.meshes["12"].mesh_frequency
        self.plan = SimpleNamespace(transient=0.0, period=period)
        self.planned = replace(plan(asm), transient=0.0)  # the record's plan, with the stream's transient
        self.periods = periods
        self.advanced_to = []
        self.noise = np.random.default_rng(0).standard_normal(2000 * self.samples_per_period + 1)

    def advance(self, end):
        self.periods = round(end / self.plan.period)
        self.advanced_to.append(self.periods)

    def results(self):
        m = self.samples_per_period
        time = np.arange(self.periods * m + 1) * self.plan.period / m  # the last sample opens the next period
        force = self.asm.kin.nominal_force["12"] * (1 + self.sigma * self.noise[: len(time)])
        record = run_record(self.asm, self.planned, "stand-in", float(time[-1]), len(time) - 1, wall=0.0)
        return Results(time, {"mesh_force.12": force}, record)


def test_tolerance_stops_where_the_noise_implies_and_the_mean_meets_it():
    # stated error 1.66 sigma / sqrt(64 n) (t at 4 n - 1 degrees of freedom): below 2e-4 from n ~ 108 on; the
    # rule stops within 10 % of it (each estimate scatters by a few per cent), going forward only, and the mean
    # it stops at is within the tolerance of the true 1
    asm = assemble(load_model(MODELS / "spur_pair.toml"))
    sigma, tolerance = 0.01, 2e-4
    stream = NoiseStream(asm, sigma, periods=20)
    precision, _, ls = average_to_tolerance(stream, tolerance, max_duration=1000 * stream.plan.period)
    expected = (1.66 * sigma / tolerance) ** 2 / NoiseStream.samples_per_period
    assert precision.met and precision.standard_error < tolerance and precision.floor is None
    assert abs(precision.periods - expected) <= 0.1 * expected, (precision.periods, expected, stream.advanced_to)
    assert stream.advanced_to == sorted(stream.advanced_to)  # whole periods, never going back
    assert abs(ls.pairs["12"].mean - 1) < tolerance


def test_tolerance_not_reached_within_max_duration_says_so():
    # 1.5e-4 needs ~190 periods; 150 reach ~1.7e-4: within FLOOR_MARGIN of the tolerance, so the run goes on
    # to max_duration and says it is not met
    asm = assemble(load_model(MODELS / "spur_pair.toml"))
    stream = NoiseStream(asm, 0.01, periods=20)
    precision, _, _ = average_to_tolerance(stream, 1.5e-4, max_duration=150 * stream.plan.period)
    assert not precision.met and precision.periods == 150 and precision.floor is None
    assert precision.standard_error == pytest.approx(1.66 * 0.01 / np.sqrt(64 * 150), rel=0.1)


def test_a_tolerance_out_of_reach_stops_at_once_with_the_floor():
    # 1e-5 against 1.2e-3 at 20 periods: 1000 periods reach ~1.7e-4 at best, more than FLOOR_MARGIN times
    # the tolerance; the run stops at its first window and states that floor instead of running 980 periods
    asm = assemble(load_model(MODELS / "spur_pair.toml"))
    stream = NoiseStream(asm, 0.01, periods=20)
    precision, _, _ = average_to_tolerance(stream, 1e-5, max_duration=1000 * stream.plan.period)
    assert not precision.met and precision.periods == 20 and stream.advanced_to == []
    assert precision.floor == pytest.approx(precision.standard_error * np.sqrt(20 / 1000), rel=1e-9)
    assert precision.floor == pytest.approx(1.66 * 0.01 / np.sqrt(64 * 1000), rel=0.15)


def test_periods_for_inverts_the_standard_error_of_the_mean():
    # scatter 0.05 from SE 0.01 over 25 periods: (0.05 / 0.002)^2 = 625 periods reach SE 0.002, 626 pass below it
    assert periods_for(0.01, 25, 0.002) == 626


def test_default_run_covers_the_floor_and_a_short_duration_warns():
    asm = assemble(load_model(MODELS / "spur_pair.toml", {"solver.averaging_turns": 1}))
    run_plan = plan(asm)
    # no eccentricity: the averaging unit is the mesh cycle, and 20 of them are the floor (modal.MIN_MESH_CYCLES)
    assert run_plan.period == pytest.approx(1e-4) and run_plan.periods == 20 and run_plan.floor_periods == 20
    assert run_plan.steps * run_plan.step >= run_plan.transient + 20 * run_plan.period
    with pytest.warns(RunLengthWarning, match=r"averages 2 × 0.0001 s \(mesh cycle 12\).*at least 0.002 s"):
        plan(asm, duration=2e-4)


def test_the_floor_covers_a_turn_of_every_eccentric_gear():
    asm = assemble(load_model(MODELS / "spur_pair.toml", {"gear.pinion.eccentricity_um": 5.0}))
    run_plan = plan(asm)
    # the pinion's turn (20 mesh cycles, 2 ms) is the slowest excitation; two of them give a standard error
    assert (
        run_plan.period == pytest.approx(2e-3) and run_plan.period_label == "turn of pinion" and run_plan.periods == 2
    )


@pytest.mark.parametrize("duration", [-1.0, 0.0, float("nan")])
def test_a_non_positive_duration_is_one_sentence(duration):
    asm = assemble(load_model(MODELS / "spur_pair.toml"))
    with pytest.raises(ValueError, match=r"spur_pair.toml: --duration .*expected a positive time"):
        plan(asm, duration=duration)


def test_cli_tolerance_reports_the_standard_error_reached(tmp_path, capsys):
    import json

    from fgmbs.cli import main

    # the hunting pair: its stated error is below 0.05 from the first 2 gear turns on, but a window shorter than
    # the hunting period (20 turns) does not see the line of 1/20 cycle a turn (41/20 pinion turns - 2 gear
    # turns), so the tolerance is met only at 20, not before
    args = ["run", str(MODELS / "spur_pair.toml"), "--quiet", "--out", str(tmp_path / "r")]
    args += ["--json", str(tmp_path / "s.json")] + [f"--set={k}={v}" for k, v in HUNTING_PAIR.items()]
    assert main([*args, "--tolerance", "0.05"]) == 0
    data = json.loads((tmp_path / "s.json").read_text())
    precision = data["precision"]
    assert precision["met"] and precision["standard_error"] < 0.05 and precision["periods"] == 20
    assert data["dlsc"]["window_period"]["proven_from_periods"] == 20
    assert precision["estimator"] == "harmonic-regression mean, 90 % sandwich error over quarter periods"
    capsys.readouterr()
    # 1e-4 is out of reach within 0.5 s (122 turns): the run goes to the hunting period, then stops with the floor
    assert main([*args, "--tolerance", "1e-4", "--max-duration", "0.5"]) == 0
    precision = json.loads((tmp_path / "s.json").read_text())["precision"]
    assert not precision["met"] and precision["periods"] == 20 and precision["floor"] > 2e-4
    out = capsys.readouterr().out
    assert f"error ≤ 0.0001 is out of reach within --max-duration 0.5 s: about {precision['floor']:.2g} at best" in out
    # 1e-6 is finer than the step resolves (halving it moves the coefficient by more): it stops at its planned 2
    # turns and says so, before any averaging, and the half-step run's own single period warns of nothing
    assert main([*args, "--tolerance", "1e-6", "--max-duration", "0.5"]) == 0
    precision = json.loads((tmp_path / "s.json").read_text())["precision"]
    assert not precision["met"] and precision["periods"] == 2 and precision["step_floor"] > 1e-6
    out, err = capsys.readouterr()
    assert "error ≤ 1e-06 is below what the step of 5e-06 s resolves" in out and "warning" not in err
    # within 12 turns it never gets to the hunting period: not met, whatever its error
    assert main([*args, "--tolerance", "0.05", "--max-duration", "0.0492"]) == 0
    precision = json.loads((tmp_path / "s.json").read_text())["precision"]
    assert not precision["met"] and precision["periods"] == 12 and precision["floor"] is None
    assert "error (90 %) ≤ 0.05 NOT reached within 0.0492 s" in capsys.readouterr().out


def test_the_default_max_duration_holds_two_hunting_periods(tmp_path):
    import json

    from fgmbs.cli import main

    # the hunting pair plans 2 gear turns, so ten planned windows (20 turns) would end at its first hunting period
    # and leave a tolerance no room beyond it (a study case of stage I's errors alone: 29 face-gear turns against
    # 20); the default takes two hunting periods, 40 turns of 4.1 ms
    args = ["run", str(MODELS / "spur_pair.toml"), "--quiet", "--out", str(tmp_path / "r")]
    args += ["--json", str(tmp_path / "s.json")] + [f"--set={k}={v}" for k, v in HUNTING_PAIR.items()]
    assert main([*args, "--tolerance", "1e-9"]) == 0
    precision = json.loads((tmp_path / "s.json").read_text())["precision"]
    assert precision["max_duration"] == pytest.approx(40 * 0.0041, rel=1e-9) and not precision["met"]


def test_a_max_duration_shorter_than_the_planned_run_is_one_sentence(capsys):
    from fgmbs.cli import main

    assert main(["run", str(MODELS / "spur_pair.toml"), "--tolerance", "0.01", "--max-duration", "1e-4"]) == 2
    assert "is shorter than the planned run of 0.002 s; give a longer one" in capsys.readouterr().err


def test_the_progress_bar_ends_at_100_percent_even_when_averaging_goes_on(capsys):
    # tolerance runs extend the run: the bar's total grows with it instead of passing 100 % (tqdm warned at 102 %)
    from fgmbs.pipeline import simulate_and_share

    transmission = load_model(MODELS / "spur_pair.toml", {"gear.pinion.eccentricity_um": 5.0})
    simulate_and_share(transmission, progress=True, tolerance=1e-6, max_duration=0.012)
    shown = [int(p) for p in re.findall(r"(\d+)%\|", capsys.readouterr().err)]
    assert shown and max(shown) == 100 and shown[-1] == 100


def test_a_coefficient_without_a_standard_error_says_why():
    from fgmbs.pipeline import simulate_and_share
    from fgmbs.report import summary, table

    transmission = load_model(MODELS / "spur_pair.toml")
    with pytest.warns(RunLengthWarning):
        done = simulate_and_share(
            transmission, duration=1.5e-4, progress=False
        )  # one mesh cycle after no transient: one period mean
    text = table(summary(done.results, done.load_sharing, done.assembly), {})
    assert "none (1 period)" in text and "nan" not in text


@pytest.mark.parametrize(
    "value, tolerance, shown",
    [
        (0.000337, 0.0003, "0.000337"),  # the trial's: 4 decimals printed it as its tolerance, 0.0003
        (0.0123, 0.01, "0.0123"),  # two digits beyond the tolerance's last
        (0.25, 0.01, "0.2500"),
        (0.00029999, 0.0003, "0.00029999"),  # met by a hair: more digits until it reads below
        (0.0003000004, 0.0003, "0.0003000004"),  # missed by a hair: reads above
        (0.0003, 0.0003, "0.000300"),  # equal: nothing to tell apart
        (float("inf"), 0.01, "inf"),  # fewer than two periods
    ],
)
def test_a_standard_error_is_printed_with_the_digits_its_tolerance_needs(value, tolerance, shown):
    from fgmbs.report import fmt_against

    assert fmt_against(value, tolerance) == shown


def test_the_tolerance_sentence_tells_the_error_reached_from_the_tolerance():
    from fgmbs.pipeline import simulate_and_share
    from fgmbs.report import summary, table

    done = simulate_and_share(load_model(MODELS / "spur_pair.toml"), duration=2e-3, progress=False)
    data = summary(done.results, done.load_sharing, done.assembly)
    data["precision"] = {
        "tolerance": 0.0003,
        "standard_error": 0.000337,
        "worst": "12",
        "met": False,
        "periods": 12,
        "max_duration": 0.024,
    }
    assert "error (90 %) ≤ 0.0003 NOT reached within 0.024 s: largest 0.000337 (Ω12) after 12 periods" in table(
        data, {}
    )


@pytest.mark.parametrize("turns, caveat", [(8, True), (20, False), (2, False)])
def test_a_window_shorter_than_the_hunting_period_says_its_error_is_not_proven(turns, caveat):
    # scripts/error_bars.py measured the stated 90 % error to cover in every long run at 2 periods and from the
    # hunting period on, not at 4 and 8 (a line slower than the window): the table says so for 3 periods up to
    # the hunting period, here 8 of the hunting pair's 20 gear turns
    from fgmbs.pipeline import simulate_and_share
    from fgmbs.report import summary, table

    transmission = load_model(MODELS / "spur_pair.toml", HUNTING_PAIR)
    done = simulate_and_share(transmission, duration=turns * 0.0041, progress=False)
    data = summary(done.results, done.load_sharing, done.assembly)
    assert data["dlsc"]["window_period"]["periods"] == turns
    sentence = f"measured to cover from the hunting period of 20 periods on (and at 2); over {turns} a line slower"
    assert (sentence in table(data, {})) == caveat
