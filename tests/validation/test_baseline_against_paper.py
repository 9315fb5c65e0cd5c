"""The calibrated baseline against the paper's reported coefficients (spec section 8).

Only the installation-error phases were fitted, on this case alone ([calibration] in the model file); this test
guards that the model still reproduces what was calibrated, and records how finely it can."""

import pytest

from fgmbs.load_sharing import load_sharing
from fgmbs.model import load_model
from fgmbs.physics.assembly import assemble
from fgmbs.solve import simulate

pytestmark = pytest.mark.validation


@pytest.fixture(scope="module")
def baseline():
    from tests.conftest import MODELS

    t = load_model(MODELS / "fgdpsts.toml")  # the file's 8 O10 turns after the transient
    return t, load_sharing(simulate(t, progress=False), assemble(t))


def test_stage_one_reproduces_the_paper(baseline):
    t, ls = baseline
    paper = t.paper_reference
    # issue: within +-0.005; the standard error of the per-turn means is ~0.003, so this is a real check
    assert ls.omega["I"] == pytest.approx(paper["Omega_I"], abs=0.005)
    assert ls.pairs["12"].spread < 0.005
    for pair in ("12", "13"):  # paper: 1129.33 and 1046.0 N m
        assert ls.pairs[pair].mean_torque == pytest.approx(paper["mean_torque_Nm"][pair], rel=5e-3)


def test_stage_two_reproduces_the_paper_within_its_spread(baseline):
    t, ls = baseline
    paper = t.paper_reference
    # the paper's per-pinion convention; the per-turn means scatter by ~0.03, their standard error is ~0.012:
    # agreement to the issue's +-0.005 holds for this calibration but is finer than the model can resolve
    assert ls.omega["II"] == pytest.approx(paper["Omega_II"], abs=0.005)
    for pair in ("610", "710", "810", "910"):
        assert ls.pairs[pair].mean == pytest.approx(paper["Omega"][pair], abs=2 * ls.pairs[pair].spread), pair


def test_branch_pattern_is_the_papers(baseline):
    _, ls = baseline
    omega = {n: p.mean for n, p in ls.pairs.items()}
    # paper: path O2 carries more than O3; each pinion's second idler carries more than its first
    assert omega["12"] > 1 > omega["13"]
    assert omega["610"] < 1 < omega["710"] and omega["810"] < 1 < omega["910"]
    assert omega["710"] > omega["910"]  # paper: 1.086 > 1.052
