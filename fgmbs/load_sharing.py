"""Dynamic load-sharing coefficients (DLSC, spec sections 4 and 10) from the
mesh forces of a simulation. Pure: Results + the model's kinematics in,
coefficients out.

A coefficient's mean is the intercept of a harmonic regression over the
window (least-squares spectral estimation at known frequencies): every
excitation is a gear's turn or a mesh cycle, so the response is (close to)
quasi-periodic with its lines at integer combinations of the gears' rotation
frequencies, which the kinematics gives exactly. Fitting those lines beside
the mean removes their leakage into it, the error of a plain mean over whole
periods (which only falls like 1/T: issue 21, measured on the baseline's
64-turn run: at 4 O10 turns the largest error falls from 2.5e-3 to 1.2e-3,
below the plain 8-turn mean's 2.3e-3). Its stated error is the
cluster-robust (sandwich) standard error of that intercept over blocks of a
quarter period (Liang & Zeger 1986; batch means of the residual), times
Student's 90 % quantile: the half-width of a 90 % interval. scripts/error_bars.py
measures it on long runs: it covers >= 90 % of windows of 2 periods and of
the hunting period (modal.hunting_period: 17 O10 turns on the reference
machine) in every case, not of 4-8 where a line slower than the window (1/17
cycle a turn, the tooth counts' hunting line) shifts the mean unseen: no
estimate from inside a window can see it (LoadSharing.proven_from). It
overstates the machine's error 3-16x: right for noise, its 1/sqrt(T) is
slower than the 1/T of a quasi-periodic residual's leakage."""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np
from scipy import stats

from fgmbs.model.transmission import RunError
from fgmbs.physics import modal
from fgmbs.physics.assembly import Assembly
from fgmbs.results import Results


@dataclass(frozen=True)
class Window:
    """Steady-state averaging window: whole periods of the slowest excitation
    that fits after the transient."""

    start: float  # [s]
    end: float  # [s]
    period: float  # [s]
    label: str  # which excitation sets the period
    periods: int

    def holds(self, time: np.ndarray) -> np.ndarray:
        """Which of the sample times lie in the window (both ends included)."""
        return (time >= self.start) & (time <= self.end)

    def inside(self, time: np.ndarray) -> np.ndarray:
        """Which of the sample times the averages take: [start, end), whatever the rounding of a time on an end."""
        return (time >= self.start - 1e-12) & (time < self.end - 1e-12)


@dataclass(frozen=True)
class PairCoefficient:
    mean: float  # mean force / normaliser of its group convention
    peak: float  # max over the window of force / normaliser
    spread: float  # stated 90 % error of the mean (harmonic regression's sandwich error; nan with one period)
    minimum_force_ratio: float  # min instantaneous force / nominal share: < 0 coast flank, 0 contact lost
    mean_global: float  # mean force / global nominal share
    spread_global: float  # the same for mean_global (nan with one period)
    mean_force: float  # [N]
    mean_torque: float  # mean torque about the driver axis [N m]
    # K_v: the largest force over the mean force in the window, ISO 6336-1's internal dynamic factor (the dynamic
    # increment of the tooth load, its load sharing apart)
    dynamic_factor: float


@dataclass(frozen=True)
class PlanetFactor:
    """Planet load-sharing factor K_gamma of a group of planet meshes (ISO
    6336-1, AGMA 6123: the most loaded planet's force over the mean planet
    force)."""

    mean: float  # of the window's mean forces: max_n mean(F_n) / mean_n mean(F_n)
    peak: float  # the largest instantaneous max_n F_n(t) / mean_n F_n(t) in the window


@dataclass(frozen=True)
class LoadSharing:
    window: Window
    pairs: dict[str, PairCoefficient]
    omega: dict[str, float]  # group -> max of the pair means (its own convention)
    omega_global: dict[str, float]  # group -> max of the globally normalised means
    series: dict[str, np.ndarray]  # pair -> coefficient over time (its group's normaliser)
    omega_pair: dict[str, str]  # group -> the pair whose mean is its Omega (Omega's stated error is that pair's)
    omega_global_pair: dict[str, str]  # the same for omega_global
    planet_factor: dict[str, PlanetFactor]  # group of planet meshes -> its K_gamma
    # whole periods from which the stated errors cover: the hunting period (modal.hunting_period), at least 2;
    # None for a model without one
    proven_from: int | None

    def standard_errors(self) -> dict[str, float]:
        """Stated 90 % error (`spread`) of every reported coefficient: each pair's mean in its
        group's convention and, where groups have sub-groups, its global mean
        (Omega_GROUP is one of them); inf where one period cannot give one."""
        out = {n: p.spread for n, p in self.pairs.items()}
        if self.omega_global_pair:
            out.update({f"{n} global": p.spread_global for n, p in self.pairs.items()})
        return {n: (e if np.isfinite(e) else np.inf) for n, e in out.items()}

    def as_dict(self) -> dict:
        """JSON form: Omega_<group>, Omega_<group>_global, pairs, window."""
        out = {f"Omega_{g}": v for g, v in self.omega.items()}
        out["omega_spread"] = {g: self.pairs[n].spread for g, n in self.omega_pair.items()}
        out["omega_global_spread"] = {g: self.pairs[n].spread_global for g, n in self.omega_global_pair.items()}
        out.update({f"Omega_{g}_global": v for g, v in self.omega_global.items()})
        out["pairs"] = {
            n: {
                "mean": p.mean,
                "peak": p.peak,
                "spread": p.spread,
                "mean_global": p.mean_global,
                "spread_global": p.spread_global,
                "min_force_ratio": p.minimum_force_ratio,
                "dynamic_factor": p.dynamic_factor,
            }
            for n, p in self.pairs.items()
        }
        out["K_gamma"] = {g: {"mean": f.mean, "peak": f.peak} for g, f in self.planet_factor.items()}
        out["estimator"] = ESTIMATOR  # what the means and their `spread` are
        out["window_s"] = [self.window.start, self.window.end]
        out["window_period"] = {
            "period_s": self.window.period,
            "excitation": self.window.label,
            "periods": self.window.periods,
            "proven_from_periods": self.proven_from,
        }
        return out


def omega_standard_errors(dlsc: dict) -> dict[str, float]:
    """Omega_<group>[_global] -> its stated 90 % error, from the JSON form
    (LoadSharing.as_dict): that of the pair that sets it."""
    out = {f"Omega_{g}": e for g, e in dlsc.get("omega_spread", {}).items()}
    out.update({f"Omega_{g}_global": e for g, e in dlsc.get("omega_global_spread", {}).items()})
    return out


def coefficient_keys(rows: list[dict]) -> list[str]:
    """The Omega_<group> (and Omega_<group>_global) keys of the model's load-sharing groups in a study's
    rows (each finished one with its JSON form, LoadSharing.as_dict, as `dlsc`), in the order the rows
    give them: every model names its own groups."""
    return list(dict.fromkeys(k for r in rows if r["status"] == "ok" for k in r["dlsc"] if k.startswith("Omega_")))


def averaging_window(asm: Assembly, end: float, transient: float) -> Window:
    """The slowest excitation period of which at least one whole period fits
    between the transient and the end; the window ends at `end`."""
    fits = modal.whole_periods(asm, end - transient)
    if fits is not None:
        period, label, n = fits
        return Window(max(end - n * period, 0.0), end, period, label, n)
    raise RunError(
        f"{asm.transmission.source}: the run ends at {end:.4g} s, before one mesh cycle after the transient of "
        f"{transient:.4g} s; simulate longer (--duration)"
    )


def load_sharing(results: Results, asm: Assembly, window: Window | None = None) -> LoadSharing:
    """Coefficients of every mesh: mean force over the window divided by the
    nominal share (equal split at every branching); for load-sharing groups
    with sub-groups (the paper's stage II) divided by the mean of the pair's
    own sub-group instead, the global value reported beside it. The means are
    harmonic-regression intercepts (module docstring), the peaks and least
    forces the max and min over the window."""
    t = results.time
    unloaded = [n for n, f in asm.kin.nominal_force.items() if not f > 0]
    if unloaded:
        raise RunError(
            f"{asm.transmission.source}: mesh '{unloaded[0]}' carries no nominal load (input_power_W = "
            f"{asm.transmission.operating.input_power:g}), so it has no load-sharing coefficient; give the "
            "operating point a positive power"
        )
    # the run's end, not its last sample: recorded every n-th step, the last block ends after its first sample
    end = float(results.info.duration_s)
    window = window or averaging_window(asm, end, results.info.transient_s)
    inside = window.inside(t)
    fit = HarmonicRegression((t[inside] - window.start) / window.period, window.periods, line_candidates(asm, window))
    nominal = asm.kin.nominal_force
    # each mesh's mean force and the quarter-period block sums of its intercept's weighted residual
    fitted = {n: fit.mean(results[f"mesh_force.{n}"][inside]) for n in asm.transmission.meshes}
    mean_force = {n: m for n, (m, _) in fitted.items()}
    normaliser = {n: (nominal[n], None) for n in asm.transmission.meshes}
    for group in asm.transmission.load_sharing:
        for sub in group.sub_groups:
            share = (np.mean([mean_force[n] for n in sub]), np.mean([fitted[n][1] for n in sub], axis=0))
            normaliser.update({n: share for n in sub})
    pairs, series = {}, {}
    for name in asm.transmission.meshes:
        force = results[f"mesh_force.{name}"]
        # recorded below the step rate, each sample is a block mean with its extremes beside it (fgmbs.solve)
        peak = results.series.get(f"mesh_force_peak.{name}", force)
        least = results.series.get(f"mesh_force_least.{name}", force)
        share, share_blocks = normaliser[name]
        mean, blocks = fitted[name]
        coefficient = mean / share
        # the ratio of two means, linearised: its error is that of (F - coefficient F_sub) / mean F_sub
        ratio_blocks = blocks if share_blocks is None else blocks - coefficient * share_blocks
        k = asm.kin.meshes[name]
        pairs[name] = PairCoefficient(
            mean=float(coefficient),
            peak=float(peak[inside].max() / share),
            spread=float(fit.error(ratio_blocks) / share),
            minimum_force_ratio=float(least[inside].min() / nominal[name]),
            mean_global=mean / nominal[name],
            spread_global=float(fit.error(blocks) / nominal[name]),
            mean_force=mean,
            mean_torque=mean * k.lever_driver * k.cos_beta_b,
            dynamic_factor=float(peak[inside].max() / mean),
        )
        series[name] = force / share
    omega_pair = {g.name: max(g.pairs, key=lambda n: pairs[n].mean) for g in asm.transmission.load_sharing}
    omega = {g: pairs[n].mean for g, n in omega_pair.items()}
    omega_global_pair = {
        g.name: max(g.pairs, key=lambda n: pairs[n].mean_global) for g in asm.transmission.load_sharing if g.sub_groups
    }
    omega_global = {g: pairs[n].mean_global for g, n in omega_global_pair.items()}
    planets = {p.gear for c in asm.transmission.carriers.values() for p in c.planets}
    factor = {}
    for g in asm.transmission.load_sharing:
        meshes = [asm.transmission.meshes[n] for n in g.pairs]
        if all({m.driver, m.driven} & planets for m in meshes):
            forces = np.array([results[f"mesh_force.{n}"][inside] for n in g.pairs])
            means = np.array([mean_force[n] for n in g.pairs])
            factor[g.name] = PlanetFactor(
                float(means.max() / means.mean()), float((forces.max(axis=0) / forces.mean(axis=0)).max())
            )
    hunting = modal.hunting_period(asm)
    proven = None if hunting is None else max(modal.MIN_PERIODS, hunting)
    return LoadSharing(window, pairs, omega, omega_global, series, omega_pair, omega_global_pair, factor, proven)


def line_candidates(asm: Assembly, window: Window) -> list[float]:
    """The response's likely lines [cycles per period]: every |sum a_g f_g| of
    the gears' distinct rotation frequencies f_g with |a_g| <= COMBINATION_ORDER,
    up to HIGHEST_LINE, lowest combination order first (the strongest lines of
    the baseline's 64-turn spectrum are of order 1 and 2: 4.2344 = the idler,
    0.5313 = pinion - 2 idler per O10 turn)."""
    rates = sorted({round(abs(w) * window.period / (2 * np.pi), 9) for w in asm.kin.absolute_speed.values()} - {0.0})
    order: dict[float, int] = {}
    span = range(-COMBINATION_ORDER, COMBINATION_ORDER + 1)
    for a in itertools.product(span, repeat=len(rates)):
        f = round(abs(float(np.dot(a, rates))), 9)
        if 0 < f <= HIGHEST_LINE:
            order[f] = min(order.get(f, len(rates) * COMBINATION_ORDER), int(np.abs(a).sum()))
    return sorted(order, key=lambda f: (order[f], f))


COMBINATION_ORDER = 2  # largest multiple of each gear's rotation frequency in a fitted line
# [cycles per period] the highest fitted line: a line above it leaks less than 1 / (pi HIGHEST_LINE N) of its
# amplitude into a mean over N whole periods
HIGHEST_LINE = 12.0
BINS_PER_PERIOD = 64  # the regression runs on bin means (the mean of a bin's samples), the lines well below the bins
ERROR_BLOCK = 0.25  # [periods] blocks whose weighted residual sums the sandwich error takes as independent
COVERAGE = 0.9  # the stated error is the half-width of an interval of this coverage
ESTIMATOR = "harmonic-regression mean, 90 % sandwich error over quarter periods"


class HarmonicRegression:
    """Least squares of a window's samples on 1 and cos/sin of the lines the
    window resolves: greedily from `candidates`, a line at least 1/N cycles per
    period (the resolution of N periods) from 0 and from every line kept; the
    intercept is the mean. Time in periods from the window's start."""

    def __init__(self, time: np.ndarray, periods: int, candidates: list[float]):
        self.periods = periods
        self.bin = np.minimum((time * BINS_PER_PERIOD + 1e-9).astype(int), periods * BINS_PER_PERIOD - 1)
        counts = np.bincount(self.bin, minlength=periods * BINS_PER_PERIOD)
        rows = np.flatnonzero(counts)
        self.counts, self.rows = counts[rows], rows
        centre = (rows + 0.5) / BINS_PER_PERIOD
        # a recorded rate below four samples per cycle of a line cannot resolve it
        highest = len(rows) / periods / 4
        kept: list[float] = []
        for f in candidates:
            if f <= highest and f * periods >= 1 and all(abs(f - g) * periods >= 1 for g in kept):
                kept.append(f)
        self.lines = kept
        phase = 2 * np.pi * np.outer(centre, kept)
        self.design = np.column_stack([np.ones_like(centre), np.cos(phase), np.sin(phase)])
        root = np.sqrt(self.counts)
        # weighted by the bin counts: with no line the intercept is the plain mean of the samples
        self.pseudo_inverse = np.linalg.pinv(self.design * root[:, None]) * root
        self.block = np.minimum((centre / ERROR_BLOCK).astype(int), int(np.ceil(periods / ERROR_BLOCK)) - 1)
        # the residual is shorter than the noise by what the fit takes out: scaled so that on white noise of the
        # samples the sandwich's expectation is the intercept's variance (Bell & McCaffrey 2002, bias-reduced
        # linearisation, for the one coefficient): the sum over blocks b and bins j of S[b, j]^2 / n_j for the
        # block sums S = G - (G X) P of u (1 - X P) y, G[b, j] = u_j where bin j lies in block b; written out so
        # that nothing of blocks x bins is formed (a spur pair's 4 s: 160 000 blocks x 800 001 bins, 954 GiB)
        u, p = self.pseudo_inverse[0], self.pseudo_inverse
        blocks = int(self.block.max()) + 1
        gx = np.stack([np.bincount(self.block, u * column, blocks) for column in self.design.T], axis=1)
        cross = np.einsum("jk,kj->j", gx[self.block], p)  # (G X)[block of j] . P[:, j]
        gram = (p / self.counts) @ p.T
        noise = np.sum(u**2 / self.counts)
        total = noise - 2 * np.sum(u * cross / self.counts) + np.einsum("bk,kl,bl->", gx, gram, gx)
        self.bias = float(np.sqrt(noise / total))

    def mean(self, values: np.ndarray) -> tuple[float, np.ndarray]:
        """The intercept and the block sums of its weight times the residual
        (the terms of its sandwich error, linear in `values`)."""
        binned = np.bincount(self.bin, values, self.periods * BINS_PER_PERIOD)[self.rows] / self.counts
        beta = self.pseudo_inverse @ binned
        residual = binned - self.design @ beta
        return float(beta[0]), np.bincount(self.block, self.pseudo_inverse[0] * residual)

    def error(self, blocks: np.ndarray) -> float:
        """Stated 90 % error from the block sums (nan with one period: not measured to cover): the sandwich
        standard error times Student's t quantile at blocks - 1 degrees of freedom, as cluster-robust errors
        take it with few clusters (the estimate of the variance is itself uncertain)."""
        if self.periods < 2:
            return float("nan")
        quantile = stats.t.ppf(0.5 + COVERAGE / 2, len(blocks) - 1)
        return float(quantile * self.bias * np.sqrt(np.sum(blocks**2)))


def dimensionless_time_scale(asm: Assembly, pair: str) -> float:
    """omega_n = sqrt(k (I_i r_j^2 + I_j r_i^2) / (I_i I_j)) of a mesh [rad/s]
    (spec section 4), with its mean stiffness and base radii: tau = omega_n t."""
    k = asm.kin.meshes[pair]
    gi, gj = asm.transmission.gears[k.driver], asm.transmission.gears[k.driven]
    stiffness = asm.transmission.meshes[pair].stiffness.mean
    ri, rj = k.lever_driver, k.lever_driven
    return float(np.sqrt(stiffness * (gi.inertia * rj**2 + gj.inertia * ri**2) / (gi.inertia * gj.inertia)))
