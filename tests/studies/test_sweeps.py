"""Sweeps: the same table serially and on Dask, nothing lost on interruption,
failing cases reported while the others complete."""

import json
import os
import signal
import subprocess
import sys
import time

import pytest

from fgmbs.studies.cases import cartesian
from fgmbs.studies.execute import run_sweep
from fgmbs.studies.store import Store
from fgmbs.studies.table import flat, write_tables

GRID = {"mesh.12.backlash_um": [0.0, 5.0], "bearing_stiffness_factor": [0.5, 1.0, 2.0]}


def comparable(rows):
    """Rows without what may differ between runs of the same case (wall time)."""
    return [{k: v for k, v in flat(r).items() if k != "wall_s"} for r in rows]


def test_serial_and_dask_cluster_give_identical_tables(tmp_path, spur_pair_path):
    distributed = pytest.importorskip("dask.distributed")
    cases = cartesian(spur_pair_path, GRID, duration=0.004)
    serial = run_sweep(cases, Store(tmp_path / "serial"), scheduler="serial", progress=False)
    with (
        distributed.LocalCluster(
            n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1", dashboard_address=None
        ) as cluster,
        distributed.Client(cluster) as client,
    ):
        on_dask = run_sweep(cases, Store(tmp_path / "dask"), scheduler=client, progress=False)
    assert [r["status"] for r in serial] == ["ok"] * 6
    assert comparable(serial) == comparable(on_dask)  # the simulation is deterministic: equal to the last bit


def test_failing_case_is_reported_and_the_others_complete(tmp_path, spur_pair_path):
    cases = cartesian(spur_pair_path, {"mesh.12.backlash_um": [0.0, -3.0, 5.0]}, duration=0.004)
    rows = run_sweep(cases, Store(tmp_path), progress=False)
    assert [r["status"] for r in rows] == ["ok", "failed", "ok"]
    assert "'backlash_um': expected a half backlash >= 0, got -3.0" in rows[1]["error"]
    csv_path, json_path = write_tables(rows, tmp_path)
    assert json.loads(json_path.read_text())["cases"][1]["status"] == "failed"
    assert "failed" in csv_path.read_text()


def sweep_command(out, *extra):
    return [
        sys.executable,
        "-m",
        "fgmbs.cli",
        "sweep",
        "models/spur_pair.toml",
        "--param",
        "mesh.12.backlash_um",
        "--values",
        "0,2,4,6,8,10",
        "--duration",
        "0.08",
        "--workers",
        "1",
        "--quiet",
        "--out",
        str(out),
        *extra,
    ]


def test_killed_sweep_resumes_without_recomputing_finished_cases(tmp_path):
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    out = tmp_path / "interrupted"
    process = subprocess.Popen(
        sweep_command(out), cwd=root, start_new_session=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL
    )
    cases = out / "cases"
    deadline = time.time() + 120
    while time.time() < deadline and len(list(cases.glob("*.json")) if cases.exists() else []) < 2:
        time.sleep(0.05)
    os.killpg(process.pid, signal.SIGKILL)  # the whole session: the sweep and its worker
    process.wait()
    finished = {p.name: (p.stat().st_mtime_ns, p.read_text()) for p in cases.glob("*.json")}
    assert 2 <= len(finished) < 6, "killed mid-way"
    # every stored case is whole: Store.put writes a temporary file and renames it
    assert all(json.loads(text)["status"] == "ok" for _, text in finished.values())

    subprocess.run(sweep_command(out), cwd=root, check=True, capture_output=True)
    after = {p.name: (p.stat().st_mtime_ns, p.read_text()) for p in cases.glob("*.json")}
    assert len(after) == 6
    for name, state in finished.items():
        assert after[name] == state, "a finished case was computed again"
    fresh = tmp_path / "fresh"
    subprocess.run(sweep_command(fresh), cwd=root, check=True, capture_output=True)
    table = lambda folder: [
        {k: v for k, v in c.items() if k != "wall_s"} for c in json.loads((folder / "table.json").read_text())["cases"]
    ]
    assert table(out) == table(fresh)


def test_unknown_knob_or_study_is_one_sentence_and_nothing_runs(tmp_path, capsys):
    from fgmbs.cli import main

    code = main(
        [
            "sweep",
            "models/spur_pair.toml",
            "--param",
            "backlash_um",
            "--values",
            "0,1",
            "--out",
            str(tmp_path / "s"),
            "--quiet",
        ]
    )
    assert code == 2 and "'backlash_um' is neither a knob of this model" in capsys.readouterr().err
    assert not (tmp_path / "s").exists()
    assert main(["study", "gearbox_noise", "--out", str(tmp_path / "t"), "--quiet"]) == 2
    assert "unknown study 'gearbox_noise'" in capsys.readouterr().err
