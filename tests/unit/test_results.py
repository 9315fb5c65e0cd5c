"""The results file (fgmbs.results.Results.save / load): compressed, the mesh
forces and time exact, the rest to float32, what is left out recoverable from
what is kept, and everything exact with `full`."""

import json
import zipfile
from pathlib import Path

import numpy as np
import pytest

from fgmbs.load_sharing import load_sharing
from fgmbs.modelfile import RunError, load_model
from fgmbs.physics.assembly import assemble
from fgmbs.pipeline import simulate_and_share
from fgmbs.postprocess import axial_forces
from fgmbs.results import Results
from fgmbs.solve import RunLengthWarning, simulate

MODELS = Path(__file__).parents[2] / "models"


@pytest.fixture(scope="module")
def spur_run():
    return simulate_and_share(load_model(MODELS / "spur_pair.toml"), duration=2e-3, progress=False)


def test_the_saved_file_is_compressed_and_gives_the_run_s_coefficients_exactly(spur_run, tmp_path):
    results = spur_run.results
    path = results.save(tmp_path / "results.npz")
    with zipfile.ZipFile(path) as archive:
        assert {m.compress_type for m in archive.infolist()} == {zipfile.ZIP_DEFLATED}
    saved = Results.load(path)
    assert np.array_equal(saved.time, results.time) and saved.info == results.info
    assert np.array_equal(saved["mesh_force.12"], results["mesh_force.12"])  # float64: the coefficients' source
    # the coefficients from the file are the summary's to the last bit, so the series need not be kept
    assert load_sharing(saved, spur_run.assembly).as_dict() == spur_run.load_sharing.as_dict()
    assert "dlsc.12" not in saved.series and "v" not in saved.series
    # the rest in float32: 7 significant digits of every coordinate
    assert saved["q"].dtype == np.float32 and np.array_equal(saved["q"], results["q"].astype(np.float32))
    assert saved.coordinate("pinion.phi").shape == saved.time.shape


def test_full_results_keep_every_series_exactly(spur_run, tmp_path):
    results = spur_run.results
    saved = Results.load(results.save(tmp_path / "results.npz", full=True))
    assert set(saved.series) == set(results.series)
    for name, values in results.series.items():
        assert saved[name].dtype == np.float64 and np.array_equal(saved[name], values), name


def test_the_axial_forces_left_out_follow_exactly_from_the_saved_mesh_forces(tmp_path):
    transmission = load_model(MODELS / "fgdpsts.toml")
    with pytest.warns(RunLengthWarning):  # 17 steps: no coefficient, but a helical mesh's series
        results = simulate(transmission, duration=2e-4, progress=False)
    saved = Results.load(results.save(tmp_path / "results.npz"))
    assert not any(name.startswith(("mesh_axial_force.", "gear_thrust.")) for name in saved.series)
    axial, thrust = axial_forces(assemble(transmission), {n: saved[f"mesh_force.{n}"] for n in transmission.meshes})
    assert axial and all(np.array_equal(f, results[f"mesh_axial_force.{n}"]) for n, f in axial.items())
    assert thrust and all(np.array_equal(f, results[f"gear_thrust.{g}"]) for g, f in thrust.items())


def _with_record(path: Path, record: dict, to: Path) -> Path:
    """A copy of the results file at `path` whose run record is `record`."""
    with np.load(path) as data:
        arrays = {k: data[k] for k in data.files}
    np.savez(to, **{**arrays, "info": np.array(json.dumps(record))})
    return to


def test_a_results_file_of_an_older_fgmbs_loads_or_is_refused_in_one_sentence(spur_run, tmp_path):
    path = spur_run.results.save(tmp_path / "results.npz")
    with np.load(path) as data:
        record = json.loads(str(data["info"]))
    # a file written before the typed record (the same 19 keys, no precision without --tolerance) loads as it was
    older = Results.load(_with_record(path, {k: v for k, v in record.items() if k != "precision"}, tmp_path / "a.npz"))
    assert older.info == spur_run.results.info and older.info.precision is None
    # one that recorded more (a key this fgmbs does not know) loads, without it: it crashed with a TypeError
    other = Results.load(_with_record(path, {**record, "reference_periods": 64}, tmp_path / "c.npz"))
    assert other.info == spur_run.results.info
    # one from before the run-length floor (issue 11) lacks what the summary reads: refused, naming file and fix
    lacking = {k: v for k, v in record.items() if not k.startswith("averaging_floor") and k != "warnings"}
    oldest = _with_record(path, lacking, tmp_path / "b.npz")
    with pytest.raises(RunError) as refused:
        Results.load(oldest)
    message = str(refused.value)
    assert message.startswith(f"{oldest}: ") and message.count(". ") == 0 and "fgmbs run MODEL --out FOLDER" in message
    assert "lacks averaging_floor_periods, averaging_floor_reason, warnings" in message
