"""The coefficients' mean and its stated error (fgmbs.load_sharing), on
synthetic signals whose mean is known: a quasi-periodic sum of
incommensurate sines (lines at combinations of two known rotation
frequencies, and weaker ones the fit does not know), an i.i.d. stream and
the logistic map at r = 4 (a chaotic orbit of mean 1/2, uncorrelated from
one iteration to the next). Time is in periods, 64 samples each."""

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from fgmbs.load_sharing import HarmonicRegression, Window, line_candidates, load_sharing
from fgmbs.modelfile import load_model
from fgmbs.physics.assembly import assemble
from fgmbs.results import Results
from fgmbs.solve import plan, run_record

MODELS = Path(__file__).parents[2] / "models"
SAMPLES = 64  # per period
ROOT2, GOLDEN = np.sqrt(2), (1 + np.sqrt(5)) / 2
# the rotation frequencies sqrt 2 and e [cycles per period] and their sum: the lines the fit is given
KNOWN = [ROOT2, np.e, ROOT2 + np.e]
# the signal's lines: the known ones, then three weaker ones the fit does not know (incommensurate with them)
FREQUENCIES = np.array([*KNOWN, np.sqrt(11), 3.3 * np.pi, 7.77 * np.sqrt(3)])
AMPLITUDES = np.array([0.02, 0.015, 0.01, 0.005, 0.005, 0.005])
WINDOWS = 400


def times(periods):
    return (np.arange(periods * SAMPLES) + 0.5) / SAMPLES


def sines(rng, periods):
    """WINDOWS windows of the quasi-periodic signal of mean 1, each at random phases."""
    phases = rng.uniform(0, 2 * np.pi, (WINDOWS, len(FREQUENCIES), 1))
    return 1 + (AMPLITUDES[:, None] * np.sin(2 * np.pi * FREQUENCIES[:, None] * times(periods) + phases)).sum(axis=1)


def iid(rng, periods):
    return 1 + 0.05 * rng.standard_normal((WINDOWS, periods * SAMPLES))


def logistic(rng, periods):
    """Orbits of x -> 4 x (1 - x) from random starts (invariant density 1 / (pi sqrt(x (1 - x))), mean 1/2);
    a burn-in of 100 iterations leaves the start's neighbourhood."""
    x = rng.uniform(0.01, 0.99, WINDOWS)
    orbit = np.empty((WINDOWS, periods * SAMPLES))
    for i in range(-100, periods * SAMPLES):
        x = 4 * x * (1 - x)
        if i >= 0:
            orbit[:, i] = x
    return orbit


def errors(signal, mean, periods, seed):
    """Over WINDOWS windows: |regression mean - mean|, the stated errors and the plain means' errors."""
    fit = HarmonicRegression(times(periods), periods, KNOWN)
    y = signal(np.random.default_rng(seed), periods)
    fitted = [fit.mean(row) for row in y]
    error = np.abs(np.array([m for m, _ in fitted]) - mean)
    return error, np.array([fit.error(b) for _, b in fitted]), np.abs(y.mean(axis=1) - mean)


def rms(x):
    return float(np.sqrt(np.mean(x**2)))


def test_the_regression_at_4_periods_beats_the_plain_mean_at_8_on_a_quasi_periodic_signal():
    # the plain mean of whole periods keeps each line's last part cycle, about a / (2 pi f T); fitting the
    # known lines leaves only the unknown, weaker ones: measured 7.8e-5 at 4 periods against 3.4e-4 plain at 8
    # (7.5e-4 plain at 4)
    regression_4 = rms(errors(sines, 1.0, 4, 0)[0])
    plain_8 = rms(errors(sines, 1.0, 8, 1)[2])
    assert regression_4 < 0.5 * plain_8, (regression_4, plain_8)


def test_with_no_line_to_fit_the_mean_is_the_plain_mean_of_the_samples():
    fit = HarmonicRegression(times(4), 4, [])
    y = np.random.default_rng(2).standard_normal(4 * SAMPLES)
    assert fit.lines == [] and fit.mean(y)[0] == pytest.approx(y.mean(), abs=1e-14)


def test_lines_closer_than_the_window_resolves_are_dropped():
    # 1/N apart at least, and 1/N from 0: at 2 periods 1.414 and 1.618 (0.2 apart) cannot both be fitted,
    # the first (lower-order) one stays; 0.2 cycles per period, below 1/2, is not told from the mean
    fit = HarmonicRegression(times(2), 2, [ROOT2, GOLDEN, 0.2, 3.1])
    assert fit.lines == [ROOT2, 3.1]


@pytest.mark.parametrize("signal, mean", [(iid, 1.0), (logistic, 0.5)], ids=["iid", "logistic"])
@pytest.mark.parametrize("periods", [2, 8])
def test_the_stated_error_covers_90_percent_of_windows_of_a_random_signal(signal, mean, periods):
    # uncorrelated samples: the sandwich, unbiased on white noise, times Student's t at the blocks' degrees of
    # freedom, covers 90 % in expectation; 400 windows resolve coverage to +-1.5 % (measured 87-91 %), and
    # the stated error of a 90 % interval of a normal error is 1.645 rms (measured 1.6-1.8)
    error, stated, _ = errors(signal, mean, periods, 3)
    assert 0.85 <= np.mean(error <= stated) <= 0.95
    assert 1.4 < stated.mean() / rms(error) < 2.0


def test_the_stated_error_covers_a_quasi_periodic_signal_and_overstates_it():
    # the unknown lines leak into the mean like 1/T, the sandwich falls like 1/sqrt(T): it covers every window
    # and overstates the error by more, the longer the window (measured 5.6x at 4 periods, 24x at 16)
    ratio = {}
    for periods in (4, 16):
        error, stated, _ = errors(sines, 1.0, periods, 4)
        assert np.mean(error <= stated) == 1.0
        ratio[periods] = stated.mean() / rms(error)
    assert 2 < ratio[4] < ratio[16]


def test_a_stage_two_coefficient_states_the_error_of_its_linearised_ratio():
    # F_610 = F_nom (1 + s(t)), its sub-group partner F_710 = F_nom (1 - s(t)) with s of zero mean: the ratio
    # F_610 / mean(F_610, F_710) is 1 + s, whose sandwich error is that of s; the global one the same
    asm = assemble(load_model(MODELS / "fgdpsts.toml"))
    window = Window(0.0, 8.0, 1.0, "test", 8)
    time = times(8)
    s = 0.01 * np.random.default_rng(5).standard_normal(len(time))
    nominal = asm.kin.nominal_force
    forces = {f"mesh_force.{n}": np.full_like(time, nominal[n]) for n in asm.transmission.meshes}
    forces["mesh_force.610"] = nominal["610"] * (1 + s)
    forces["mesh_force.710"] = nominal["710"] * (1 - s)
    record = run_record(asm, replace(plan(asm), transient=0.0), "stand-in", 8.0, len(time) - 1, wall=0.0)
    pairs = load_sharing(Results(time, forces, record), asm, window).pairs
    fit = HarmonicRegression(time, 8, line_candidates(asm, window))
    expected = fit.error(fit.mean(s)[1])
    assert pairs["610"].spread == pytest.approx(expected, rel=1e-9)
    assert pairs["710"].spread == pytest.approx(expected, rel=1e-9)
    assert pairs["810"].spread == pytest.approx(0.0, abs=1e-12)  # a constant force: nothing to scatter


def test_the_bias_factor_needs_no_matrix_of_blocks_by_bins():
    # the white-noise scaling of the sandwich, written out, equals its dense form (blocks x bins) to rounding, and
    # a window of many short periods (a spur pair's 4 s: 40 000 mesh cycles of 20 samples, whose dense form would
    # take 954 GiB) is done in memory
    rng = np.random.default_rng(7)
    time = np.sort(rng.uniform(0, 6, 3000))
    fit = HarmonicRegression(time, 6, [0.53, 1.7, 2.2])
    u = fit.pseudo_inverse[0]
    indicator = np.zeros((fit.block.max() + 1, len(fit.rows)))
    indicator[fit.block, np.arange(len(fit.rows))] = u
    sums = indicator - (indicator @ fit.design) @ fit.pseudo_inverse
    assert fit.bias == pytest.approx(np.sqrt(np.sum(u**2 / fit.counts) / np.sum(sums**2 / fit.counts)), rel=1e-12)
    many = HarmonicRegression(np.arange(800_000) / 20, 40_000, [0.05, 0.025, 0.075])
    assert 1.0 < many.bias < 1.001  # three lines taken out of 800 000 samples barely shorten the residual


def test_the_hunting_period_is_the_tooth_counts_one():
    from fgmbs.physics import modal

    # the reference machine per O10 turn: input pinion 1710/29 turns, pinions 9, idlers 216/51 = 72/17; its
    # slowest low-order line is 4 idler - 2 pinion + 1 O10 = -1/17 cycle a turn (order 7), and every line below
    # one cycle a turn of order <= 7 is a multiple of 1/17 (the input pinion's need order >= 8): 17 turns
    assert modal.hunting_period(assemble(load_model(MODELS / "fgdpsts.toml"))) == 17
    # a spur pair of 20 and 41 teeth, both eccentric: lcm(20, 41) / 41 = 20 gear turns (41/20 - 2 = 1/20, order 3)
    pair = {"gear.gear.teeth": 41, "gear.gear.centre_mm": [91.5, 0.0, 0.0], "gear.pinion.eccentricity_um": 5.0}
    assert (
        modal.hunting_period(assemble(load_model(MODELS / "spur_pair.toml", pair))) == 1
    )  # the gear's turn excites nothing
    pair["gear.gear.eccentricity_um"] = 5.0
    assert modal.hunting_period(assemble(load_model(MODELS / "spur_pair.toml", pair))) == 20
    # 20 and 40 teeth: the gear's turn is two of the pinion's, every line repeats each period
    both = {"gear.pinion.eccentricity_um": 5.0, "gear.gear.eccentricity_um": 5.0}
    assert modal.hunting_period(assemble(load_model(MODELS / "spur_pair.toml", both))) == 1


def test_a_line_slower_than_the_window_shifts_its_mean_unseen_and_whole_hunting_periods_average_it_out():
    # the baseline's stage II in miniature: the quasi-periodic signal plus a line of 1/17 cycle a period (the
    # hunting line, 0.004 as in the eccentricity II 50 um case, not among the lines the fit is given)
    def signal(rng, periods):
        phase = rng.uniform(0, 2 * np.pi, (WINDOWS, 1))
        return sines(rng, periods) + 0.004 * np.cos(2 * np.pi * times(periods) / 17 + phase)

    short, short_stated, _ = errors(signal, 1.0, 8, seed=3)
    # over 8 periods the slow line shifts the mean by up to its amplitude times sinc(8/17) = 0.67 (rms 0.0019)
    # and the window's stated error does not see it: it covers well under 90 % of the windows
    assert rms(short) == pytest.approx(0.004 * np.sinc(8 / 17) / np.sqrt(2), rel=0.15)
    assert np.mean(short <= short_stated) < 0.8
    # over the hunting period the line is a whole cycle: the mean is exact up to the unknown fast lines' leakage
    # (their 0.005 / (pi f 17) at most) and the stated error covers
    whole, whole_stated, _ = errors(signal, 1.0, 17, seed=3)
    assert rms(whole) < 2e-4 and np.mean(whole <= whole_stated) >= 0.9
