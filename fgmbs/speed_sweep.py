"""Speed sweeps (`fgmbs speeds`): every mesh's dynamic factor K_v and dynamic
force, and the load-sharing coefficients, against input speed at the model's
torque, with the resonance speeds the sweep shows, beside the Campbell
diagram's crossings over the same speeds and every pair's ISO 6336-1
resonance speed n_E1.

A method computes a SpeedResponse: per mesh its mean force and dynamic force
amplitude at each speed. `time_domain` runs one simulation per speed as a
sweep does (fgmbs.studies: a process pool or a Dask scheduler, each finished
case stored, a rerun resumes); a frequency-domain method fills the same
SpeedResponse. `assess` adds what the model itself says beside it."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from fgmbs.load_sharing import ESTIMATOR, omega_standard_errors
from fgmbs.physics.iso6336 import reduced_mass, resonance_speed
from fgmbs.units import RPM
from fgmbs.viz.campbell import HEADROOM, Campbell, campbell, excitations

# fgmbs speeds --method: auto takes the harmonic analysis where it holds (contact_doubts) and the time domain else
METHODS = ("auto", "time", "harmonic")
# a local maximum of a mesh's dynamic increment K_v - 1 is a resonance where it stands out of its surroundings
# (scipy's prominence) by this share of the sweep's largest increment: smaller bumps are off-resonant harmonics
# adding up with some phase, or a short run's scatter, not a mode
PROMINENCE = 0.1


@dataclass(frozen=True)
class SpeedResponse:
    """What a method computes at each input speed; nan where a speed's case failed."""

    method: str
    speeds_rpm: np.ndarray  # input speeds [rpm]
    mean_force_N: dict[str, np.ndarray]  # mesh -> mean mesh force at each speed [N]
    # mesh -> dynamic force amplitude [N]: how far the largest force rises above the mean (a harmonic response's
    # amplitude), so that K_v = 1 + amplitude / mean whatever the method
    force_amplitude_N: dict[str, np.ndarray]
    coefficients: dict[str, np.ndarray] = field(default_factory=dict)  # Omega_GROUP[_global] -> at each speed
    # Omega_GROUP[_global] -> its stated 90 % error at each speed (fgmbs.load_sharing.ESTIMATOR)
    coefficient_errors: dict[str, np.ndarray] = field(default_factory=dict)
    failed: dict[float, str] = field(default_factory=dict)  # speed [rpm] -> why its case failed

    @property
    def dynamic_factor(self) -> dict[str, np.ndarray]:
        """mesh -> K_v at each speed: largest over mean mesh force."""
        return {n: 1.0 + self.force_amplitude_N[n] / self.mean_force_N[n] for n in self.mean_force_N}

    def resonances_rpm(self) -> dict[str, list[float]]:
        """mesh -> the speeds of its K_v peaks (find_resonances)."""
        k_v = self.dynamic_factor
        return {n: find_resonances(self.speeds_rpm, k_v[n]) for n in k_v}


@dataclass(frozen=True)
class PairResonance:
    """ISO 6336-1's resonance speed of one pair, from fgmbs's mean mesh stiffness and the two bodies' inertias."""

    n_E1_rpm: float  # of the pinion (the gear with fewer teeth; in its carrier's frame where it has one)
    input_rpm: float  # the input speed at which the pinion turns at n_E1
    mesh_stiffness: float  # c_gamma_alpha b [N/m]: the mean mesh stiffness in the transverse plane
    reduced_mass: float  # m_red b [kg]
    pinion: str


@dataclass(frozen=True)
class SpeedSweep:
    response: SpeedResponse
    resonances_rpm: dict[str, list[float]]  # mesh -> the speeds of its K_v peaks (find_resonances)
    pairs: dict[str, PairResonance]
    campbell: Campbell  # over the sweep's speeds

    @property
    def all_resonances_rpm(self) -> list[float]:
        """Every mesh's resonance speeds, those of several meshes within one speed step of each other (one
        resonance the sampling cannot tell apart) as their mean."""
        speeds = sorted(s for peaks in self.resonances_rpm.values() for s in peaks)
        step = float(np.min(np.diff(self.response.speeds_rpm)))
        groups: list[list[float]] = []
        for s in speeds:
            if groups and s - groups[-1][-1] <= step:
                groups[-1].append(s)
            else:
                groups.append([s])
        return [float(np.mean(g)) for g in groups]

    def as_dict(self) -> dict:
        """The --json form; null where a speed's case failed."""
        r = self.response
        k_v = r.dynamic_factor
        return {
            "method": r.method,
            "speeds_rpm": r.speeds_rpm.tolist(),
            "meshes": {
                n: {
                    "dynamic_factor": _listed(k_v[n]),
                    "force_amplitude_N": _listed(r.force_amplitude_N[n]),
                    "mean_force_N": _listed(r.mean_force_N[n]),
                    "resonances_rpm": self.resonances_rpm[n],
                }
                for n in r.mean_force_N
            },
            "coefficients": {k: _listed(v) for k, v in r.coefficients.items()},
            "coefficient_errors": {k: _listed(v) for k, v in r.coefficient_errors.items()},
            "estimator": ESTIMATOR if r.coefficients else None,
            "n_E1_rpm": {n: p.n_E1_rpm for n, p in self.pairs.items()},
            "n_E1_input_rpm": {n: p.input_rpm for n, p in self.pairs.items()},
            "resonances_rpm": self.all_resonances_rpm,
            "crossings": self.campbell.as_dict()["crossings"],
            "failed": {f"{s:g}": error for s, error in r.failed.items()},
        }


def _listed(values: np.ndarray) -> list:
    return [float(v) if np.isfinite(v) else None for v in values]


def time_domain(
    model: str | Path,
    speeds_rpm: np.ndarray,
    fixed: dict,
    folder: str | Path,
    duration: float | None = None,
    step: float | None = None,
    scheduler=None,
    workers: int | None = None,
    progress: bool = True,
    retry_failed: bool = False,
) -> SpeedResponse:
    """One simulation per speed, at the model's input torque (the input power scaled with the speed), as the
    cases of a sweep (fgmbs.studies.execute.run_sweep: its executors, its store in `folder`, its resume and
    Ctrl-C); `fixed`: overrides of every case."""
    from fgmbs.modelfile import load_model
    from fgmbs.studies.cases import Case
    from fgmbs.studies.execute import run_sweep
    from fgmbs.studies.store import Store

    operating = load_model(model, fixed).operating  # the model's own first problem, before any case
    torque = operating.input_power / operating.input_speed
    cases = [
        Case(
            str(model),
            {"operating.input_speed_rpm": float(s), "operating.input_power_W": float(torque * s * RPM)},
            dict(fixed),
            duration,
            step,
        )
        for s in speeds_rpm
    ]
    rows = run_sweep(
        cases, Store(folder), scheduler=scheduler, workers=workers, progress=progress, retry_failed=retry_failed
    )
    ok = [r for r in rows if r["status"] == "ok"]
    meshes = list(ok[0]["mean_force_N"]) if ok else []

    def column(value) -> np.ndarray:
        return np.array([value(r) if r["status"] == "ok" else np.nan for r in rows])

    mean = {n: column(lambda r, n=n: r["mean_force_N"][n]) for n in meshes}
    amplitude = {
        n: column(lambda r, n=n: (r["dlsc"]["pairs"][n]["dynamic_factor"] - 1.0) * r["mean_force_N"][n]) for n in meshes
    }
    keys = list(dict.fromkeys(k for r in ok for k in r["dlsc"] if k.startswith("Omega_")))
    coefficients = {k: column(lambda r, k=k: r["dlsc"].get(k, math.nan)) for k in keys}
    errors = {k: column(lambda r, k=k: omega_standard_errors(r["dlsc"]).get(k, math.nan)) for k in keys}
    failed = {float(s): r["error"] for s, r in zip(speeds_rpm, rows) if r["status"] != "ok"}
    return SpeedResponse("time", np.asarray(speeds_rpm, float), mean, amplitude, coefficients, errors, failed)


def harmonic(transmission, speeds_rpm) -> tuple[SpeedResponse, dict[str, float]]:
    """The frequency response of the linearised model (fgmbs.frequency_response) as a SpeedResponse, and
    `contact_doubts` of it. It has no load-sharing coefficients: the linear model's mean forces are the static
    state's, the same at every speed."""
    from fgmbs.frequency_response import harmonic_response

    r = harmonic_response(transmission, speeds_rpm)
    mean = {n: m.mean_force for n, m in r.meshes.items()}
    amplitude = {n: m.force_amplitude for n, m in r.meshes.items()}
    return SpeedResponse("harmonic", np.asarray(speeds_rpm, float), mean, amplitude), contact_doubts(transmission, r)


def contact_doubts(transmission, response) -> dict[str, float]:
    """mesh -> the first speed [rpm] where the linear response comes closer to contact loss than the term it
    leaves out: its least force below (the curve's largest relative stiffness deviation from its mean) x (its
    force amplitude). The linearisation drops the product of the stiffness variation and the dynamic deflection,
    a force of about that size (a spur pair's LTCA curve, 0.66-1.20 of its mean: the simulation's teeth come apart
    near half the resonance speed where the linear response keeps 34 N of contact, tests/validation/
    test_frequency_response.py), so there only the time domain can say whether the teeth stay in contact."""
    out = {}
    for name, m in response.meshes.items():
        curve = transmission.meshes[name].stiffness
        ripple = float(np.max(np.abs(curve.values - curve.mean)) / curve.mean)
        doubtful = m.least_force <= ripple * m.force_amplitude
        if doubtful.any():
            out[name] = float(response.speeds_rpm[np.argmax(doubtful)])
    return out


def find_resonances(speeds_rpm: np.ndarray, dynamic_factor: np.ndarray) -> list[float]:
    """The speeds of the peaks of a K_v curve [rpm]: local maxima of K_v - 1 with a prominence of at least
    PROMINENCE x its largest value (none at the ends of the range: a curve still rising there has its peak
    outside), each at the vertex of the parabola through it and its neighbours (the sampled maximum is up to half
    a step off the peak)."""
    from scipy.signal import find_peaks

    finite = np.isfinite(dynamic_factor)
    x, y = speeds_rpm[finite], dynamic_factor[finite] - 1.0
    if len(y) < 3 or not y.max() > 0:
        return []
    peaks, _ = find_peaks(y, prominence=PROMINENCE * y.max())
    out = []
    for i in peaks:
        a, b, _ = np.polyfit(x[i - 1 : i + 2], y[i - 1 : i + 2], 2)
        out.append(float(-b / (2 * a)))
    return out


def pair_resonances(asm) -> dict[str, PairResonance]:
    """ISO 6336-1's n_E1 of every mesh (fgmbs.physics.iso6336.resonance_speed), from the mesh's mean stiffness
    in the transverse plane, k cos^2(beta_b) (fgmbs's k acts along the normal line of action; the gears' torsional
    stiffness is k (r_b cos beta_b)^2, that of c_gamma_alpha b on the transverse base radius r_b), and the two
    gears' own inertias on their base radii, as ISO takes the pair alone on rigid supports. A face-gear pair
    (which ISO 6336 does not rate) gets the same formula on its levers. The input speed at which the pinion
    turns at n_E1 is where the mesh frequency meets n_E1's, z1 n_E1 / 60."""
    transmission, out = asm.transmission, {}
    nominal = transmission.operating.input_speed / RPM
    for name, mesh in transmission.meshes.items():
        k = asm.kin.meshes[name]
        driver, driven = transmission.gears[mesh.driver], transmission.gears[mesh.driven]
        pinion = min(driver, driven, key=lambda g: g.teeth)
        stiffness = mesh.stiffness.mean * k.cos_beta_b**2
        mass = reduced_mass(driver.inertia, k.lever_driver, driven.inertia, k.lever_driven)
        n_e1 = resonance_speed(stiffness, mass, pinion.teeth)
        input_rpm = nominal * (pinion.teeth * n_e1 / 60.0) / k.mesh_frequency
        out[name] = PairResonance(n_e1, float(input_rpm), float(stiffness), mass, pinion.name)
    return out


def assess(asm, response: SpeedResponse) -> SpeedSweep:
    """What the model `asm` says beside a response: every mesh's K_v peaks, every pair's n_E1 and the Campbell
    diagram over the response's speeds, linearised at the model's operating point (fgmbs.modes), its frequencies
    up to HEADROOM above the highest excitation line at the top speed (a crossing lies on a line: all are drawn)."""
    from fgmbs.modes import modes

    found = modes(asm)
    span = (float(response.speeds_rpm[0]), float(response.speeds_rpm[-1]))
    top = (
        HEADROOM
        * max(e.frequency_Hz for e in excitations(asm))
        * span[1]
        / (asm.transmission.operating.input_speed / RPM)
    )
    return SpeedSweep(response, response.resonances_rpm(), pair_resonances(asm), campbell(asm, found, span, (0.0, top)))


def plot_speed_sweep(asm, sweep: SpeedSweep, path: str | Path) -> Path:
    """PNG: every mesh's K_v against speed (the resonances found: black dashed lines; each pair's n_E1 within the
    range: a dotted line in its colour), the load-sharing coefficients below, and the Campbell diagram over the same speeds at the
    bottom (fgmbs.viz.campbell.draw_campbell: crossings sized by their weight)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from fgmbs.viz.campbell import draw_campbell

    r = sweep.response
    fig, (ax_kv, ax_omega, ax_campbell) = plt.subplots(
        3, 1, figsize=(11, 12), sharex=True, gridspec_kw={"height_ratios": (1.0, 0.7, 1.3)}
    )
    for j, (name, k_v) in enumerate(r.dynamic_factor.items()):
        colour = f"C{j % 10}"
        ax_kv.plot(r.speeds_rpm, k_v, ".-", color=colour, lw=1.0, ms=3, label=f"K_v {name}")
        pair = sweep.pairs[name]
        if r.speeds_rpm[0] <= pair.input_rpm <= r.speeds_rpm[-1]:
            ax_kv.axvline(pair.input_rpm, color=colour, ls=":", lw=1.0, label=f"n_E1 {name} (ISO 6336-1)")
    for s in sweep.all_resonances_rpm:
        ax_kv.axvline(s, color="black", ls="--", lw=0.8)
        ax_kv.text(s, 1.0, f" {s:.0f}", rotation=90, fontsize=7, va="top", transform=ax_kv.get_xaxis_transform())
    low, high = ax_kv.get_ylim()
    ax_kv.set_ylim(min(low, 0.995), max(high, 1.005))  # a flat K_v = 1 (perfect gears) reads as 1, not 1e-12 ticks
    ax_kv.set_ylabel("dynamic factor K_v [-]")
    ax_kv.set_title(
        f"{asm.transmission.name}: speed sweep ({r.method}, {len(r.speeds_rpm)} speeds); dashed: resonances "
        "found, dotted: ISO 6336-1 n_E1",
        fontsize=10,
    )
    for key, values in r.coefficients.items():
        (line,) = ax_omega.plot(r.speeds_rpm, values, ".-", lw=1.0, ms=3, label=key.replace("Omega_", "Ω_"))
        error = r.coefficient_errors[key]
        ax_omega.fill_between(r.speeds_rpm, values - error, values + error, color=line.get_color(), alpha=0.2, lw=0)
    ax_omega.set_ylabel("load-sharing coefficient [-]\n(band: stated 90 % error)")
    for ax in (ax_kv, ax_omega):
        ax.grid(alpha=0.3)
        if ax.get_legend_handles_labels()[0]:  # a model without load-sharing groups has no coefficient
            ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=7, borderaxespad=0)
    draw_campbell(ax_campbell, asm, sweep.campbell)
    ax_campbell.legend(loc="upper center", bbox_to_anchor=(0.5, -0.12), ncol=3, fontsize=7)
    fig.tight_layout()
    fig.subplots_adjust(right=0.75)  # room for the legends and the mode labels at the right
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
