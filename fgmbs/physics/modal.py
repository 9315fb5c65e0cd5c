"""What the linearised system says about time integration: the fastest mode
(stability of the explicit step), the slowest decay (length of the start-up
transient) and the slowest periodic excitation (averaging window)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction

import numpy as np

from fgmbs.physics.assembly import Assembly

RK4_STABILITY = 2.78  # |h lambda| at the RK4 stability boundary on the negative real axis (2.83 on the imaginary)
STEP_SAFETY = 0.8  # margin for stiffness fluctuation and contact switching
STEPS_PER_MESH_PERIOD = 20  # resolution of the fastest mesh-stiffness cycle
TRANSIENT_DECAY = 100.0  # the start-up transient is over when the slowest mode has decayed by this factor
TRANSIENT_BOUNDS = (0.05, 0.5)  # [s]
MIN_MESH_CYCLES = 20  # an average over fewer cycles of the slowest mesh still carries its stiffness ripple
MIN_PERIODS = 2  # a standard error needs at least two period means
# highest combination order (sum of |multiples| of the excitation frequencies) of a line the hunting period must
# repeat: the slowest strong line of the baseline's 64-turn spectrum, 1/17 cycle per O10 turn (4.2e-3 of the mean
# force in the eccentricity II 50 um study case, 5e-4 at the baseline), is 4 idler - 2 pinion + 1 O10 turns: order 7
HUNTING_ORDER = 7
HUNTING_LIMIT = 10_000  # [periods] beyond it a model has no hunting period worth simulating (ratios not rational)


@dataclass(frozen=True)
class StepChoice:
    step: float  # [s]
    stable_step: float  # RK4 stability limit of the linearised model x safety [s]
    reason: str
    fastest_eigenvalue: float  # |lambda|max of the state matrix [1/s]
    highest_frequency: float  # highest undamped natural frequency [Hz]


def eigenvalues(asm: Assembly) -> np.ndarray:
    """Eigenvalues of the first-order state matrix of the linearised system [1/s]."""
    m, c, k = asm.linear_matrices()
    return state_eigenvalues(np.diag(1.0 / np.diag(m)), c, k)


def state_eigenvalues(inv_m: np.ndarray, c: np.ndarray, k: np.ndarray) -> np.ndarray:
    """Eigenvalues of [[0, I], [-M^-1 K, -M^-1 C]] [1/s], from M^-1, C and K."""
    n = len(k)
    return np.linalg.eigvals(np.block([[np.zeros((n, n)), np.eye(n)], [-inv_m @ k, -inv_m @ c]]))


def stable_step(fastest_eigenvalue: float) -> float:
    """RK4 stability limit with the margin STEP_SAFETY for |lambda|max [1/s] -> [s]."""
    return STEP_SAFETY * RK4_STABILITY / fastest_eigenvalue


def natural_frequencies(asm: Assembly) -> np.ndarray:
    """Undamped natural frequencies of the linearised system, ascending [Hz]."""
    m, _, k = asm.linear_matrices()
    scale = 1.0 / np.sqrt(np.diag(m))
    omega2 = np.linalg.eigvalsh(scale[:, None] * k * scale[None, :])
    return np.sqrt(np.clip(omega2, 0.0, None)) / (2 * np.pi)


def choose_step(asm: Assembly) -> StepChoice:
    """Largest step that is stable for the linearised model with a margin, and
    that resolves the fastest mesh cycle. The sticking spline law adds no
    stiffness of its own: its slip rate is proportional to the pinion's
    velocity (rate-independent), and its force is capped at the friction limit."""
    lam = np.abs(eigenvalues(asm)).max()
    stable = stable_step(lam)
    mesh = 1.0 / max(k.mesh_frequency for k in asm.kin.meshes.values()) / STEPS_PER_MESH_PERIOD
    f_max = natural_frequencies(asm).max()
    if stable < mesh:
        return StepChoice(stable, stable, f"RK4 stability of the fastest mode (|lambda| = {lam:.3g} 1/s)", lam, f_max)
    return StepChoice(mesh, stable, f"{STEPS_PER_MESH_PERIOD} steps per mesh period", lam, f_max)


def transient_bound(asm: Assembly) -> float:
    """Time for the slowest-decaying elastic mode to fall by TRANSIENT_DECAY
    [s], within TRANSIENT_BOUNDS; the rigid-body rotation (lambda = 0) is left
    out. A model without damping never decays: the upper bound."""
    lam = eigenvalues(asm)
    decay = -lam.real[np.abs(lam) > 1.0]
    decaying = decay[decay > 1e-9 * np.abs(lam).max()]
    if not len(decaying):
        return TRANSIENT_BOUNDS[1]
    return float(np.clip(np.log(TRANSIENT_DECAY) / decaying.min(), *TRANSIENT_BOUNDS))


def excitation_periods(asm: Assembly) -> list[tuple[float, str]]:
    """Periods of the periodic excitations, slowest first: the turn of every
    gear with an eccentricity error and every mesh cycle [s, label]."""
    out = []
    for g in asm.transmission.gears.values():
        if g.eccentricity > 0:
            out.append((2 * np.pi / asm.kin.speed[g.name], f"turn of {g.name}"))
    for name, k in asm.kin.meshes.items():
        out.append((1.0 / k.mesh_frequency, f"mesh cycle {name}"))
    return sorted(out, reverse=True)


def whole_periods(asm: Assembly, span: float) -> tuple[float, str, int] | None:
    """The slowest excitation of which at least one whole period fits in
    `span` [s]: (period [s], label, how many fit), or None."""
    for period, label in excitation_periods(asm):
        n = int(np.floor(span / period + 1e-9))
        if n >= 1:
            return period, label, n
    return None


def hunting_period(asm: Assembly) -> int | None:
    """Whole periods (of the slowest excitation) after which every line
    slower than one cycle a period, of combination order up to HUNTING_ORDER
    of the excitation frequencies, repeats: the least common multiple of
    their denominators, the tooth counts' hunting period. A mean over whole
    periods averages out every faster line to 1/(pi f N) of its amplitude,
    not a slower one: a window shorter than the hunting period can be off by
    a slow line's full amplitude, and nothing inside it shows by how much
    (its error goes like the line's cosine at the window's centre, the
    window's own drift like its sine). 1 when no such line exists; None when
    the frequencies are not ratios of small integers or the period exceeds
    HUNTING_LIMIT."""
    periods = excitation_periods(asm)
    slowest = periods[0][0]
    exact = [slowest / p for p, _ in periods]
    rates = {Fraction(x).limit_denominator(HUNTING_LIMIT) for x in exact}
    if any(min(abs(float(r) - x) for r in rates) > 1e-9 * x for x in exact):
        return None
    common = math.lcm(*(r.denominator for r in rates))
    # every line is an integer over `common`: reachable sums with their least order, built one rate at a time
    reach = {0: 0}
    for r in rates:
        n = r.numerator * (common // r.denominator)
        grown = dict(reach)
        for value, order in reach.items():
            for a in range(1, HUNTING_ORDER - order + 1):
                for v in (value + a * n, value - a * n):
                    if grown.get(v, HUNTING_ORDER + 1) > order + a:
                        grown[v] = order + a
        reach = grown
    slow = [abs(v) for v in reach if 0 < abs(v) < common]
    hunting = math.lcm(1, *(common // math.gcd(v, common) for v in slow))
    return hunting if hunting <= HUNTING_LIMIT else None


@dataclass(frozen=True)
class AveragingFloor:
    period: float  # [s] the slowest excitation period, the unit the coefficients are averaged over
    label: str  # which excitation it is
    periods: int  # fewest whole periods that make a coefficient meaningful
    reason: str


def averaging_floor(asm: Assembly) -> AveragingFloor:
    """Fewest whole periods of the slowest excitation to average over: at
    least MIN_MESH_CYCLES cycles of the slowest mesh (its stiffness ripple
    averages out to 1/MIN_MESH_CYCLES of a cycle), one turn of every gear with
    an eccentricity (the slowest period is the longest of those turns), and
    MIN_PERIODS periods for a standard error."""
    period, label = excitation_periods(asm)[0]
    slowest_mesh = max(1.0 / k.mesh_frequency for k in asm.kin.meshes.values())
    cycles = int(np.ceil(MIN_MESH_CYCLES * slowest_mesh / period - 1e-9))
    periods = max(MIN_PERIODS, cycles)
    reason = (
        f"{MIN_MESH_CYCLES} cycles of the slowest mesh"
        if cycles >= MIN_PERIODS
        else f"{MIN_PERIODS} periods for a standard error"
    )
    return AveragingFloor(period, label, periods, reason)


EPICYCLIC_TOLERANCE = 1e-8  # share of a mode's kinetic energy below which a motion counts as absent
EPICYCLIC_SHARE = 0.9  # share of a mode's kinetic energy in a stage for the mode to be one of the stage's


def epicyclic_mode_type(asm: Assembly, carrier: str, shape: np.ndarray) -> str | None:
    """The type of a mode of a planetary stage (Lin & Parker, J. Vib. Acoust.
    121, 1999), from where its kinetic energy m phi^2 sits: "planet" when the
    central members (carrier, sun, ring: the stage's bodies that are not
    planets) do not move, "rotational" when they only turn, "translational"
    when they only translate; None when the mode mixes them (a stage that is
    not cyclically symmetric) or keeps less than EPICYCLIC_SHARE of its
    kinetic energy in the stage (a mode of the stages it is joined to)."""
    transmission = asm.transmission
    planets = {p.gear for p in transmission.carriers[carrier].planets}
    members = [b for b, c in asm.kin.frame.items() if c == carrier]
    energy = asm.mass * np.abs(shape) ** 2
    central = [b for b in members if b not in planets]
    turn = sum(energy[asm.rotation(b)] for b in central)
    shift = sum(energy[asm.start[b]] + energy[asm.start[b] + 1] for b in central)
    stage = turn + shift + sum(energy[asm.start[b] : asm.start[b] + 3].sum() for b in planets)
    if stage < EPICYCLIC_SHARE * energy.sum():
        return None  # a mode of the rest of the model, which the stage only follows
    if turn + shift <= EPICYCLIC_TOLERANCE * stage:
        return "planet"
    if shift <= EPICYCLIC_TOLERANCE * (turn + shift):
        return "rotational"
    if turn <= EPICYCLIC_TOLERANCE * (turn + shift):
        return "translational"
    return None
