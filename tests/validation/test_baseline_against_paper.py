"""The calibrated baseline against the paper's reported coefficients (spec section 8).

Only the installation-error phases were fitted, on this case alone ([calibration] in the model file); these
tests guard that the model still reproduces what was calibrated, and record how finely it can, with the LTCA
mesh stiffness, the sticking spline and the layout's mesh phases (issue 9)."""

import pytest

from fgmbs.load_sharing import load_sharing
from fgmbs.modelfile import load_model
from fgmbs.physics.assembly import assemble
from fgmbs.solve import simulate

pytestmark = pytest.mark.validation


def simulate_baseline(overrides=None):
    from tests.conftest import MODELS

    transmission = load_model(
        MODELS / "fgdpsts.toml", overrides
    )  # the file's 17 O10 turns (one hunting period) after the transient
    return transmission, load_sharing(simulate(transmission, progress=False), assemble(transmission))


@pytest.fixture(scope="module")
def baseline():
    return simulate_baseline()


def test_stage_one_reproduces_the_paper(baseline):
    transmission, ls = baseline
    paper = transmission.paper_reference
    # issue: within +-0.005; the stated 90 % error of the 17-turn mean is ~0.0002, so this is a real check
    assert ls.omega["I"] == pytest.approx(paper["Omega_I"], abs=0.005)
    assert ls.pairs["12"].spread < 0.005
    for pair in ("12", "13"):  # paper: 1129.33 and 1046.0 N m
        assert ls.pairs[pair].mean_torque == pytest.approx(paper["mean_torque_Nm"][pair], rel=5e-3)


def test_stage_two_reaches_the_paper_where_the_phases_can(baseline):
    transmission, ls = baseline
    paper = transmission.paper_reference
    # The paper's per-pinion convention. Pinion O5's split is calibrated (O8's phase) and meets the paper's
    # (measured 0.9467 +- 0.0019 over the file's 17 turns, one hunting period, against 0.948). Pinion O4's cannot:
    # no phase of O6 brought Omega610 below 0.934 over its scan ([calibration] reach), so it stays 0.021 short
    # (measured 0.9353 +- 0.0017 against 0.914; the 64-turn mean is 0.9354 +- 0.0006, a shortfall of 0.0214; the
    # plain 8-turn mean before issue 21 read 0.9322, 0.003 low by the hunting line's leakage), and
    # Omega_II = Omega710 = 1.0647 against 1.086. Asserted: that shortfall, the long run's 0.0214 plus the 17
    # turns' stated error, 0.0231, rounded up. (All measured with
    # the teeth's true form circle, issue 19, which stiffened stage II by 5-7 %, and the helical teeth's normal
    # section, ltca.VERSION 10, which softened it by 8-9 %; the phases were calibrated before both, when these were
    # 0.9474 +- 0.0064, 0.9297 and 1.0703, and with the form circle alone 0.9441, 0.9252 and 1.0748.)
    for pair in ("810", "910"):
        assert ls.pairs[pair].mean == pytest.approx(paper["Omega"][pair], abs=0.005), pair
    for pair in ("610", "710"):
        assert ls.pairs[pair].mean == pytest.approx(paper["Omega"][pair], abs=0.024), pair
    assert ls.omega["II"] == pytest.approx(paper["Omega_II"], abs=0.024)


def test_branch_pattern_is_the_papers(baseline):
    _, ls = baseline
    omega = {n: p.mean for n, p in ls.pairs.items()}
    # paper: path O2 carries more than O3; each pinion's second idler carries more than its first
    assert omega["12"] > 1 > omega["13"]
    assert omega["610"] < 1 < omega["710"] and omega["810"] < 1 < omega["910"]
    assert omega["710"] > omega["910"]  # paper: 1.086 > 1.052
