"""The reference machine (models/fgdpsts.toml) simulated end to end: symmetry,
torque balance through every ratio, step convergence, divergence handling and
the command line's outputs."""

import json
import os
import re
import subprocess
import sys

import numpy as np
import pytest

from fgmbs.cli import main
from fgmbs.load_sharing import load_sharing
from fgmbs.modelfile import load_model
from fgmbs.physics.assembly import assemble
from fgmbs.solve import SimulationDiverged, simulate

SYMMETRIC = {
    # no errors, equal connecting shafts and splines, isotropic linear stage-II supports: the two power paths and
    # the two branches of each pinion are images of each other (O5's branch is O4's turned about O10's axis by
    # 63.9 degrees). A per-coordinate clearance is a square dead zone, which that turn does not map onto itself,
    # so the stage-II clearances are zero here.
    "installation_error_um": 0.0,
    "eccentricity_error_um": 0.0,
    "support_clearance_stage2_um": 0.0,
    "shaft.35.stiffness_Nm_per_rad": 4.82e6,
    "shaft.35.damping_Nm_s_per_rad": 21.2,
    "spline.O5.stiffness_N_per_m": 2.12e11,
    "spline.O4.damping_N_s_per_m": [3.19e4, 3.19e4],
    "spline.O5.damping_N_s_per_m": [3.19e4, 3.19e4],
    **{f"bearing.{g}.stiffness_N_per_m": [2.09e11, 2.09e11] for g in ("O6", "O7", "O8", "O9")},
    **{f"bearing.{g}.damping_N_s_per_m": [1.96e4, 1.96e4] for g in ("O6", "O7", "O8", "O9")},
    "bearing.O10.stiffness_N_per_m": [5.12e12, 5.12e12],
    "bearing.O10.damping_N_s_per_m": [9.16e5, 9.16e5],
    "solver.transient_s": 0.2,
    "solver.duration_s": 0.25,
}


@pytest.fixture(scope="module")
def baseline():
    from tests.conftest import MODELS

    transmission = load_model(
        MODELS / "fgdpsts.toml", {"solver.averaging_turns": 2}
    )  # 2 of the file's 17 turns: quicker
    asm = assemble(transmission)
    r = simulate(transmission, progress=False)
    return transmission, asm, r, load_sharing(r, asm)


def symmetric_sharing(path, **extra):
    transmission = load_model(path, {**SYMMETRIC, **extra})
    asm = assemble(transmission)
    return {n: p.mean_global for n, p in load_sharing(simulate(transmission, progress=False), asm).pairs.items()}


def test_symmetric_machine_with_floating_pinions_shares_load_equally(reference_model_path):
    # frictionless splines: each pinion floats until its two branches carry equal loads
    omega = symmetric_sharing(
        reference_model_path, **{"spline.O4.friction_coefficient": 0.0, "spline.O5.friction_coefficient": 0.0}
    )
    for name, value in omega.items():
        assert value == pytest.approx(1.0, abs=1e-3), name  # issue: every branch 1 within 1e-3


def test_symmetric_machine_paths_are_images_of_each_other(reference_model_path):
    # with spline friction the pinions stick (the radial imbalance of their idler loops, ~1 kN, stays far below
    # the friction limit tau_0 F_N = 23.8 kN), so only the two power paths are images of each other
    omega = symmetric_sharing(reference_model_path)
    assert omega["12"] == pytest.approx(1.0, abs=1e-3) and omega["13"] == pytest.approx(1.0, abs=1e-3)
    for a, b in (("46", "58"), ("47", "59"), ("610", "810"), ("710", "910")):
        assert omega[a] == pytest.approx(omega[b], abs=1e-3), (a, b)


def test_mean_torques_balance_through_every_ratio(baseline):
    transmission, _, _, ls = baseline
    t_in = transmission.operating.input_torque
    torque = {n: p.mean_torque for n, p in ls.pairs.items()}
    # steady state: the mean of every inertia torque vanishes, so the stage-I meshes carry T_in ...
    assert torque["12"] + torque["13"] == pytest.approx(t_in, rel=5e-3)
    # ... and the four idler-output meshes T_in (190/29)(51/24) about the idler axes
    idlers = sum(torque[n] for n in ("610", "710", "810", "910"))
    assert idlers == pytest.approx(t_in * 190 / 29 * 51 / 24, rel=5e-3)


def test_baseline_reports_a_steady_averaging_window(baseline):
    transmission, _, r, ls = baseline
    # the slowest excitation is O10's eccentricity: one turn is 1 / 2.4817 Hz = 0.4030 s
    assert ls.window.label == "turn of O10" and ls.window.period == pytest.approx(0.40295, rel=1e-4)
    assert ls.window.periods == transmission.solver.averaging_turns
    assert ls.window.start >= r.info.transient_s


@pytest.mark.slow
def test_halving_the_step_leaves_the_means_while_the_teeth_stay_in_contact(reference_model_path):
    # 5 um errors: every mesh keeps contact (min force > 0), the forced response is smooth and the means converge
    transmission = load_model(reference_model_path, {"installation_error_um": 5.0, "eccentricity_error_um": 5.0})
    asm = assemble(transmission)
    coarse = load_sharing(simulate(transmission, progress=False), asm)
    assert min(p.minimum_force_ratio for p in coarse.pairs.values()) > 0.3
    fine = load_sharing(simulate(transmission, step=coarse_step(transmission) / 2, progress=False), asm)
    for group in ("I", "II"):
        assert fine.omega[group] == pytest.approx(coarse.omega[group], abs=1e-3)  # issue: below 1e-3


def coarse_step(transmission):
    from fgmbs.solve import plan

    return plan(assemble(transmission)).step


@pytest.mark.slow
def test_halving_the_step_moves_the_baseline_means_only_within_their_spread(baseline):
    # baseline: 50 um errors make meshes lose contact; the response is then sensitive to tiny perturbations
    # (spec section 10) and a halved step is such a perturbation. The means must agree within the statistical
    # spread of their per-turn means (3 standard errors), not to 1e-3: see the closing note of the core issue.
    transmission, asm, r, ls = baseline
    fine = load_sharing(simulate(transmission, step=r.info.step_s / 2, progress=False), asm)
    for name, pair in ls.pairs.items():
        spread = np.hypot(pair.spread, fine.pairs[name].spread)
        assert abs(fine.pairs[name].mean - pair.mean) <= 3 * spread, name


def test_diverging_integration_stops_with_a_stable_step_and_writes_nothing(tmp_path, reference_model_path, capsys):
    transmission = load_model(reference_model_path)
    with pytest.raises(SimulationDiverged, match=r"diverged at t = .* try --step \d"):
        simulate(transmission, duration=0.01, step=5e-5, progress=False)
    out = tmp_path / "run"
    code = main(
        ["run", str(reference_model_path), "--duration", "0.01", "--step", "5e-5", "--out", str(out), "--quiet"]
    )
    assert code == 3 and not out.exists()
    assert "stable below about" in capsys.readouterr().err


def test_cli_run_writes_summary_histories_and_plot(tmp_path, reference_model_path):
    out, summary = tmp_path / "run", tmp_path / "s.json"
    code = main(
        [
            "run",
            str(reference_model_path),
            "--duration",
            "0.06",
            "--set",
            "solver.transient_s=0.01",
            "--set",
            "backlash_stage1_um=5",
            "--out",
            str(out),
            "--json",
            str(summary),
            "--quiet",
        ]
    )
    assert code == 0
    data = json.loads(summary.read_text())
    for key in ("model", "duration_s", "step_s", "steps", "wall_s", "dlsc", "mean_torque_Nm", "speeds_rpm"):
        assert key in data
    assert data["overall_ratio"] == pytest.approx(190 / 29 * 216 / 24, rel=1e-6)  # spec section 1: 58.966
    for key in ("Omega_I", "Omega_II", "Omega_II_global", "pairs"):
        assert key in data["dlsc"]
    for pair in ("12", "13", "610", "710", "810", "910"):
        assert set(data["dlsc"]["pairs"][pair]) >= {"mean", "peak"}
    assert data["dlsc"]["Omega_I"] == max(data["dlsc"]["pairs"][p]["mean"] for p in ("12", "13"))
    assert data["mesh_stiffness"]["610"]["source"].startswith("LTCA")  # the model file's stiffness, stated
    # the paper's stage-II convention: each pinion's two branches average to exactly 1
    pairs = data["dlsc"]["pairs"]
    assert pairs["610"]["mean"] + pairs["710"]["mean"] == pytest.approx(2.0, abs=1e-12)
    assert (out / "dlsc.png").stat().st_size > 10_000
    from fgmbs.results import Results

    saved = Results.load(out / "results.npz")
    assert saved.info.steps == data["steps"]
    assert np.array_equal(saved.time, saved.time[np.argsort(saved.time)])
    assert saved.coordinate("O4.x").shape == saved.time.shape


@pytest.mark.parametrize(
    # --step=-5e-6: argparse takes a bare "-5e-6" for an option (it is no plain negative number)
    "option",
    [["--duration", "-1"], ["--duration", "0"], ["--step", "0"], ["--step=-5e-6"], ["--step", "nan"]],
)
def test_cli_refuses_a_duration_or_step_that_is_not_positive_in_one_sentence(option, spur_pair_path, tmp_path, capsys):
    for command in ("run", "sweep"):
        extra = ["--param", "mesh.12.backlash_um", "--values", "0"] if command == "sweep" else []
        with pytest.raises(SystemExit) as stop:
            main([command, str(spur_pair_path), *option, *extra, "--out", str(tmp_path / command), "--quiet"])
        err = capsys.readouterr().err
        assert stop.value.code == 2 and err.count("\n") == 1, err  # one line: no usage block, no traceback
        assert f"argument {option[0].split('=')[0]}: expected" in err and "> 0" in err
        assert not (tmp_path / command).exists()


def test_cli_run_says_the_size_of_its_results_file_and_full_results_keeps_every_series(
    spur_pair_path, tmp_path, capsys
):
    from fgmbs.results import Results

    for flag, kept in (([], False), (["--full-results"], True)):
        out = tmp_path / "full" if flag else tmp_path / "default"
        assert main(["run", str(spur_pair_path), "--duration", "0.002", "--out", str(out), "--quiet", *flag]) == 0
        path = out / "results.npz"
        printed = re.search(
            r"results\.npz \(time histories, ([0-9.]+) MB(, every series in float64)?\)", capsys.readouterr().out
        )
        assert printed and float(printed[1]) == pytest.approx(path.stat().st_size / 1e6, rel=5e-3)  # 3 digits
        assert bool(printed[2]) == kept
        saved = Results.load(path)
        assert ("v" in saved.series) == kept and ("dlsc.12" in saved.series) == kept


def test_cli_run_too_short_for_one_mesh_cycle_is_one_sentence(spur_pair_path, tmp_path, capsys):
    # the spur pair's mesh cycle is 0.1 ms: 50 us holds no averaging period
    assert main(["run", str(spur_pair_path), "--duration", "5e-5", "--out", str(tmp_path / "r"), "--quiet"]) == 2
    *warned, error = capsys.readouterr().err.splitlines()
    assert error.startswith(f"fgmbs: {spur_pair_path}: ") and "simulate longer (--duration)" in error
    assert all(line.startswith("fgmbs: warning: ") for line in warned)  # the short run's warning: one line


def test_cli_recording_logs_no_rerun_warning(spur_pair_path, tmp_path):
    # a home rerun has never seen, so that the check covers fgmbs switching analytics off before rerun starts
    env = {k: v for k, v in os.environ.items() if not k.startswith("XDG_")}
    env.update(HOME=str(tmp_path / "home"), RUST_LOG="warn")
    done = subprocess.run(
        [sys.executable, "-m", "fgmbs.cli", "run", str(spur_pair_path), "--duration", "0.002", "--quiet"]
        + ["--out", str(tmp_path / "out"), "--rerun", str(tmp_path / "run.rrd")],
        capture_output=True,
        text=True,
        env=env,
        check=False,
    )
    assert done.returncode == 0, done.stderr
    assert "WARN" not in done.stderr and "time_panel" not in done.stderr, done.stderr  # the blueprint is whole
    config = json.loads((tmp_path / "home" / ".config" / "rerun" / "analytics.json").read_text())
    assert config["analytics_enabled"] is False


def test_a_tolerance_finer_than_the_step_resolves_stops_at_once_and_says_so(tmp_path, capsys):
    from tests.conftest import MODELS

    # 1e-6 is finer than the step resolves: halving it moves the coefficients by 2e-5 in the steady state
    # (tests/integration/test_spline_sticking.py) and more over the first turn after a short start, so the run
    # stops at its planned 2 turns with that move as its floor instead of averaging on towards 1e-6
    json_path = tmp_path / "s.json"
    args = [
        "run",
        str(MODELS / "fgdpsts.toml"),
        "--set",
        "solver.averaging_turns=1",
        "--set",
        "solver.transient_s=0.05",
    ]
    args += ["--tolerance", "1e-6", "--quiet", "--out", str(tmp_path / "r"), "--json", str(json_path)]
    assert main(args) == 0
    precision = json.loads(json_path.read_text())["precision"]
    assert not precision["met"] and precision["periods"] == 2 and precision["floor"] is None
    assert 2e-5 < precision["step_floor"] < 1e-3
    out = capsys.readouterr().out
    assert "error ≤ 1e-06 is below what the step of 1.18e-05 s resolves: halving it moves a coefficient by" in out
