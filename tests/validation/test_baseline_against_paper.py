"""The calibrated baseline against the paper's reported coefficients (spec section 8).

Only the installation-error phases were fitted, on this case alone ([calibration] in the model file); these
tests guard that the model still reproduces what was calibrated, and record how finely it can: with the LTCA
mesh stiffness (the model file's) and with the paper's published curves (the core issue's placeholder, with
the phases calibrated for it)."""

import tomllib

import pytest

from fgmbs.load_sharing import load_sharing
from fgmbs.model import load_model
from fgmbs.physics.assembly import assemble
from fgmbs.solve import simulate

pytestmark = pytest.mark.validation


def run(overrides=None):
    from tests.conftest import MODELS

    t = load_model(MODELS / "fgdpsts.toml", overrides)  # the file's 8 O10 turns after the transient
    return t, load_sharing(simulate(t, progress=False), assemble(t))


@pytest.fixture(scope="module")
def baseline():
    return run()


@pytest.fixture(scope="module")
def placeholder():
    from tests.conftest import MODELS

    return run(tomllib.loads((MODELS / "fgdpsts.toml").read_text())["calibration"]["placeholder"])


def test_stage_one_reproduces_the_paper(baseline):
    t, ls = baseline
    paper = t.paper_reference
    # issue: within +-0.005; the standard error of the per-turn means is ~0.002, so this is a real check
    assert ls.omega["I"] == pytest.approx(paper["Omega_I"], abs=0.005)
    assert ls.pairs["12"].spread < 0.005
    for pair in ("12", "13"):  # paper: 1129.33 and 1046.0 N m
        assert ls.pairs[pair].mean_torque == pytest.approx(paper["mean_torque_Nm"][pair], rel=5e-3)


def test_stage_two_reaches_the_paper_within_its_spread(baseline):
    t, ls = baseline
    paper = t.paper_reference
    # The paper's per-pinion convention. With the LTCA stiffness no phase of O6 or O7 brings Omega610 below
    # about 0.923 (the calibration's scans, [calibration] reach): pinion O4's split stays 0.009 short of the
    # paper's (measured 0.9232 +- 0.0063 against 0.914), pinion O5's meets it (0.9477 against 0.948).
    assert ls.omega["II"] == pytest.approx(paper["Omega_II"], abs=0.015)
    for pair in ("610", "710", "810", "910"):
        assert ls.pairs[pair].mean == pytest.approx(paper["Omega"][pair], abs=2 * ls.pairs[pair].spread), pair
    for pair in ("810", "910"):
        assert ls.pairs[pair].mean == pytest.approx(paper["Omega"][pair], abs=0.005), pair


def test_paper_curves_reproduce_the_core_calibration(placeholder):
    """The paper's own stiffness curves with the phases calibrated for them (the
    core issue): Omega_I 1.0378 and Omega_II 1.0865 against 1.0383 and 1.0860.
    The +-0.005 on stage II holds because the calibration aimed at it; its
    per-turn spread is +-0.011, so finer agreement is not resolved."""
    t, ls = placeholder
    paper = t.paper_reference
    assert ls.omega["I"] == pytest.approx(paper["Omega_I"], abs=0.005)
    assert ls.omega["II"] == pytest.approx(paper["Omega_II"], abs=0.005)


def test_branch_pattern_is_the_papers(baseline):
    _, ls = baseline
    omega = {n: p.mean for n, p in ls.pairs.items()}
    # paper: path O2 carries more than O3; each pinion's second idler carries more than its first
    assert omega["12"] > 1 > omega["13"]
    assert omega["610"] < 1 < omega["710"] and omega["810"] < 1 < omega["910"]
    assert omega["710"] > omega["910"]  # paper: 1.086 > 1.052
