"""Every script in scripts/ runs (on small settings) and prints what it promises."""

import json
import subprocess
import sys
from pathlib import Path

import pytest
import trimesh

ROOT = Path(__file__).resolve().parents[1]


def script(name, *args, timeout=300):
    result = subprocess.run(
        [sys.executable, str(ROOT / "scripts" / name), *args],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=timeout,
        check=False,
    )
    assert result.returncode == 0, result.stderr
    return result.stdout


@pytest.mark.slow
def test_bench_prints_its_figures():
    out = script(
        "bench.py",
        "--duration",
        "0.01",
        "--repeat",
        "1",
        "--scipy-duration",
        "0.0005",
        "--turns",
        "1",
        "--tolerance",
        "1",
    )
    for figure in (
        "steps per second",
        "simulated seconds per wall second",
        "ratio Exudyn / scipy speed",
        "compiled floor",
        "ratio floor / Exudyn per step",
        "one study case",
        "the rule before issue 21",
    ):
        assert figure in out


def test_step_profile_prints_where_a_step_goes():
    out = script("profile_step.py", "--duration", "0.002", "--repeat", "1")
    for figure in (
        "mesh laws",
        "spline laws",
        "design floor",
        "Exudyn alone",
        "fraction of the design floor",
        "twice the reference speed",
        "every connector built-in linear",
        "the mesh laws, all else built-in linear",
    ):
        assert figure in out


def test_ltca_bench_prints_its_figures():
    out = script("bench_ltca.py")
    for figure in ("every pair computed on its own", "from scratch", "from the cache", "10 pairs"):
        assert figure in out


def test_harmonic_bench_prints_the_sweeps_time():
    out = script("bench_harmonic.py", "--points", "5", "--repeat", "1")
    for figure in ("harmonic sweep of 5 speeds", "ms per speed", "leaves contact"):
        assert figure in out


def test_calibration_procedure_runs_and_reports_phases():
    out = script("calibrate.py", "--points", "2", "--passes", "1", "--duration", "0.02")
    report = json.loads(out[out.index("{\n") :])
    assert set(report["phases_deg"]) == {f"gear.{g}.installation_phase_deg" for g in ("O1", "O2", "O3", "O6", "O8")}
    assert set(report["check"]) >= {"12", "610", "810"}


def test_mesh_script_regenerates_the_committed_meshes(tmp_path):
    script("make_meshes.py", "--out", str(tmp_path))
    for committed in (ROOT / "meshes").glob("*/*.ply"):
        fresh = trimesh.load(tmp_path / committed.parent.name / committed.name, process=False)
        stored = trimesh.load(committed, process=False)
        assert (
            abs(fresh.vertices - stored.vertices).max() if len(fresh.vertices) == len(stored.vertices) else 1.0
        ) < 1e-6, committed.name


def test_error_bars_runs_a_reference_and_tabulates_its_windows(tmp_path):
    # the planetary stage on 40 mesh cycles: windows of 2-17 periods, the rule before issue 21 beside the new one
    script("error_bars.py", "simulate", "planetary", "--periods", "40", "--cache", str(tmp_path))
    out = script("error_bars.py", "analyse", "planetary", "--starts", "4", "--cache", str(tmp_path))
    assert "| case | hunting period | least coverage, new (old), N = 2 / 4 / 8 / 16 / 17 | stated / rms, new |" in out
    # a periodic response: every window's mean is the long run's to rounding, covered, with no ratio to state
    (row,) = [line for line in out.splitlines() if line.startswith("| planetary | ")]
    # and its hunting period is 1: every mesh cycle is the same (modal.hunting_period)
    assert row.split(" | ")[1:4] == [
        "1",
        "100% (100%) / 100% (100%) / 100% (100%) / 100% (100%) / 100% (100%)",
        "exact / exact / exact / exact / exact",
    ]
    assert json.loads((tmp_path / "table.json").read_text())[0]["periods"] == 40
