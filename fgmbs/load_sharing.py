"""Dynamic load-sharing coefficients (DLSC, spec sections 4 and 10) from the
mesh forces of a simulation. Pure: Results + the model's kinematics in,
coefficients out."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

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


@dataclass(frozen=True)
class PairCoefficient:
    mean: float  # mean force / normaliser of its group convention
    peak: float  # max over the window of force / normaliser
    spread: float  # standard error of the per-period means (nan with one period)
    minimum_force_ratio: float  # min instantaneous force / nominal share: < 0 coast flank, 0 contact lost
    mean_global: float  # mean force / global nominal share
    mean_force: float  # [N]
    mean_torque: float  # mean torque about the driver axis [N m]


@dataclass(frozen=True)
class LoadSharing:
    window: Window
    pairs: dict[str, PairCoefficient]
    omega: dict[str, float]  # group -> max of the pair means (its own convention)
    omega_global: dict[str, float]  # group -> max of the globally normalised means
    series: dict[str, np.ndarray]  # pair -> coefficient over time (its group's normaliser)

    def as_dict(self) -> dict:
        """JSON form: Omega_<group>, Omega_<group>_global, pairs, window."""
        out = {f"Omega_{g}": v for g, v in self.omega.items()}
        out.update({f"Omega_{g}_global": v for g, v in self.omega_global.items()})
        out["pairs"] = {
            n: {
                "mean": p.mean,
                "peak": p.peak,
                "spread": p.spread,
                "mean_global": p.mean_global,
                "min_force_ratio": p.minimum_force_ratio,
            }
            for n, p in self.pairs.items()
        }
        out["window_s"] = [self.window.start, self.window.end]
        out["window_period"] = {
            "period_s": self.window.period,
            "excitation": self.window.label,
            "periods": self.window.periods,
        }
        return out


def averaging_window(asm: Assembly, end: float, transient: float) -> Window:
    """The slowest excitation period of which at least one whole period fits
    between the transient and the end; the window ends at `end`."""
    available = end - transient
    for period, label in modal.excitation_periods(asm):
        n = int(np.floor(available / period + 1e-9))
        if n >= 1:
            return Window(end - n * period, end, period, label, n)
    raise ValueError(
        f"the run ends at {end:.4g} s, before one mesh cycle after the transient of {transient:.4g} s; "
        "simulate longer (--duration)"
    )


def load_sharing(results: Results, asm: Assembly, window: Window | None = None) -> LoadSharing:
    """Coefficients of every mesh: mean force over the window divided by the
    nominal share (equal split at every branching); for load-sharing groups
    with sub-groups (the paper's stage II) divided by the mean of the pair's
    own sub-group instead, the global value reported beside it."""
    t = results.time
    window = window or averaging_window(asm, float(t[-1]), results.info["transient_s"])
    inside = (t >= window.start - 1e-12) & (t < window.end - 1e-12)
    period_index = np.minimum(((t[inside] - window.start) / window.period).astype(int), window.periods - 1)
    nominal = asm.kin.nominal_force
    mean_force = {n: float(results[f"mesh_force.{n}"][inside].mean()) for n in asm.transmission.meshes}
    normaliser = dict(nominal)
    for group in asm.transmission.load_sharing:
        for sub in group.sub_groups:
            share = np.mean([mean_force[n] for n in sub])
            normaliser.update({n: share for n in sub})
    pairs, series = {}, {}
    for name in asm.transmission.meshes:
        force = results[f"mesh_force.{name}"]
        ratio = force / normaliser[name]
        inside_ratio = ratio[inside]
        per_period = np.array([inside_ratio[period_index == k].mean() for k in range(window.periods)])
        spread = float(per_period.std(ddof=1) / np.sqrt(window.periods)) if window.periods > 1 else float("nan")
        k = asm.kin.meshes[name]
        pairs[name] = PairCoefficient(
            mean=float(inside_ratio.mean()),
            peak=float(inside_ratio.max()),
            spread=spread,
            minimum_force_ratio=float(force[inside].min() / nominal[name]),
            mean_global=mean_force[name] / nominal[name],
            mean_force=mean_force[name],
            mean_torque=mean_force[name] * k.lever_driver * k.cos_beta,
        )
        series[name] = ratio
    omega = {g.name: max(pairs[n].mean for n in g.pairs) for g in asm.transmission.load_sharing}
    omega_global = {
        g.name: max(pairs[n].mean_global for n in g.pairs) for g in asm.transmission.load_sharing if g.sub_groups
    }
    return LoadSharing(window, pairs, omega, omega_global, series)


def dimensionless_time_scale(asm: Assembly, pair: str) -> float:
    """omega_n = sqrt(k (I_i r_j^2 + I_j r_i^2) / (I_i I_j)) of a mesh [rad/s]
    (spec section 4), with its mean stiffness and base radii: tau = omega_n t."""
    k = asm.kin.meshes[pair]
    gi, gj = asm.transmission.gears[k.driver], asm.transmission.gears[k.driven]
    stiffness = asm.transmission.meshes[pair].stiffness.mean
    ri, rj = k.lever_driver, k.lever_driven
    return float(np.sqrt(stiffness * (gi.inertia * rj**2 + gj.inertia * ri**2) / (gi.inertia * gj.inertia)))
