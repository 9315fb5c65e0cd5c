"""Summaries of a simulation for people and programs: the JSON summary, the
load-sharing table beside the paper's values, and the coefficient plot."""

from __future__ import annotations

import math
from dataclasses import dataclass
from decimal import Decimal
from pathlib import Path

import numpy as np

from fgmbs.load_sharing import LoadSharing, dimensionless_time_scale, omega_standard_errors
from fgmbs.physics.assembly import Assembly
from fgmbs.postprocess import axial_forces
from fgmbs.results import Results
from fgmbs.units import RPM


def summary(results: Results, ls: LoadSharing, asm: Assembly) -> dict:
    """The JSON summary of one run (the `--json` file)."""
    info = results.info
    mins = {n: p.minimum_force_ratio for n, p in ls.pairs.items()}
    return {
        "model": info.model,
        "source": info.source,
        "content_hash": info.content_hash,
        "duration_s": info.duration_s,
        "step_s": info.step_s,
        "step_reason": info.step_reason,
        "steps": info.steps,
        "highest_natural_frequency_Hz": info.highest_natural_frequency_Hz,
        "wall_s": info.wall_s,
        "steps_per_s": info.steps_per_s,
        "transient_s": info.transient_s,
        "averaging_floor_periods": info.averaging_floor_periods,
        "warnings": list(info.warnings),
        # tolerance-driven averaging (fgmbs.pipeline.Precision), null without --tolerance
        "precision": info.precision,
        "dlsc": ls.as_dict(),
        "mean_torque_Nm": {n: p.mean_torque for n, p in ls.pairs.items()},
        "min_force_ratio": mins,
        "dynamic_factor": {n: p.dynamic_factor for n, p in ls.pairs.items()},
        "transmission_error_um": transmission_error_summary(results, ls, asm),
        "nominal_force_N": asm.kin.nominal_force,
        **nominal_motion(asm),
        **_axial_summary(ls, asm),
        **_pin_summary(results, ls, asm),
        "mesh_stiffness": {
            n: {"source": m.stiffness.source, "mean_N_per_mm": m.stiffness.mean / 1e3}
            for n, m in asm.transmission.meshes.items()
        },
        # phase of every mesh's stiffness curve and the misfit of every mesh that closes a loop of gears
        # (fgmbs.physics.mesh_phasing)
        "mesh_phase_cycles": dict(asm.mesh_phase),
        "mesh_phase_derived": dict(asm.phasing.derived),
        "mesh_loop_residual_cycles": dict(asm.phasing.loop_residual),
    }


def nominal_motion(asm: Assembly) -> dict:
    """Every body's nominal speed in the housing [rpm] (and, for a body taken in a carrier's frame, relative to
    that carrier), the torque it passes on [N m], the overall ratio (input over output speed) and the output
    torque [N m], from the layout alone (fgmbs.physics.kinematics): fgmbs has no losses, so the output torque
    is the input torque times the ratio."""
    kin, op = asm.kin, asm.transmission.operating
    in_carrier = {b: float(kin.speed[b] / RPM) for b, c in kin.frame.items() if c != b}
    return {
        "speeds_rpm": {b: float(abs(kin.absolute_speed[b]) / RPM) for b in asm.transmission.bodies},
        **({"speeds_in_carrier_rpm": in_carrier} if in_carrier else {}),
        "torques_Nm": {b: float(torque) for b, torque in kin.nominal_torque.items()},
        "overall_ratio": float(op.input_speed / abs(kin.absolute_speed[op.output_body])),
        "output_torque_Nm": float(kin.output_torque),
    }


def _axial_summary(ls: LoadSharing, asm: Assembly) -> dict:
    """Axial force of every helical mesh and thrust of every helical gear [N]
    (fgmbs.postprocess.axial_forces): the mean over the averaging window, from
    the mean mesh forces (the map is linear), beside the value at the nominal load."""
    mean = axial_forces(asm, {n: p.mean_force for n, p in ls.pairs.items()})
    nominal = axial_forces(asm, asm.kin.nominal_force)
    return {
        key: {name: {"mean": float(m[name]), "nominal": float(n[name])} for name in m}
        for key, m, n in zip(("mesh_axial_force_N", "gear_thrust_N"), mean, nominal)
    }


def transmission_error_summary(results: Results, ls: LoadSharing, asm: Assembly) -> dict:
    """Dynamic transmission error of every mesh over the averaging window
    (Assembly.transmission_errors) [um]: its mean, the rms of its alternating
    part (about that mean: what excites the housing) and its peak to peak;
    beside it, for a mesh whose stiffness came from the LTCA, the static TE at
    the nominal load (`static_transmission_error`)."""
    window = ls.window.inside(results.time)  # the samples the coefficients, K_v and the spectra take
    out = {}
    for name, m in asm.transmission.meshes.items():
        te = results[f"transmission_error.{name}"][window] * 1e6
        out[name] = {
            "mean": float(te.mean()),
            "rms": float(np.sqrt(np.mean((te - te.mean()) ** 2))),
            "peak_to_peak": float(np.ptp(te)),
        }
        if m.stiffness.ltca is not None:  # computed at load already
            out[name]["static"] = static_transmission_error(m.stiffness.ltca)
    return out


def static_transmission_error(r) -> dict:
    """The LTCA's static transmission error at the nominal load of a
    PairStiffness (along the transverse line of action [um]): peak to peak and
    the amplitudes of the first three mesh harmonics."""
    return {
        "peak_to_peak": float(np.ptp(r.static_transmission_error)) * 1e6,
        "harmonics": (r.transmission_error_harmonics() * 1e6).tolist(),
    }


def _pin_summary(results: Results, ls: LoadSharing, asm: Assembly) -> dict:
    """Load of every planet bearing [N] (fgmbs.elements.pin): the magnitude of
    its radial and tangential force, mean and peak over the averaging window,
    beside its nominal share of the carrier torque, T_c / (N r_c)."""
    window = ls.window.holds(results.time)
    out = {}
    for pin in asm.transmission.pins:
        load = np.hypot(*results[f"pin_force.{pin.name}"][window].T)
        c = pin.carrier
        nominal = abs(asm.kin.nominal_torque[c.name]) / (len(c.planets) * c.radius)
        out[pin.name] = {"mean": float(load.mean()), "peak": float(load.max()), "nominal": float(nominal)}
    return {"pin_force_N": out} if out else {}


def fmt_against(value: float, reference: float) -> str:
    """`value` with the decimals that tell it from `reference` (a stated error beside its tolerance): two
    beyond the reference's last significant digit, more until the two read differently when they differ, so a
    stated error of 0.000337 does not print as its tolerance 0.0003."""
    if not math.isfinite(value):
        return f"{value}"  # inf: fewer than two periods
    decimals = max(0, -Decimal(repr(reference)).normalize().as_tuple().exponent) + 2
    while value != reference and decimals < 20 and f"{value:.{decimals}f}" == f"{reference:.{decimals}f}":
        decimals += 1
    return f"{value:.{decimals}f}"


def _fmt(x: float, digits: int = 4, no_error: str = "—") -> str:
    return no_error if x is None or (isinstance(x, float) and math.isnan(x)) else f"{x:.{digits}f}"


def table(data: dict, paper: dict) -> str:
    """Load-sharing table: every coefficient and mean torque beside the paper's value."""
    d = data["dlsc"]
    pairs = d["pairs"]
    ref = paper.get("Omega", {})
    ref_torque = paper.get("mean_torque_Nm", {})
    no_error = f"none ({d['window_period']['periods']} period)"  # one period: its error is not measured to cover
    rows = [("coefficient", "fgmbs", "± error (90 %)", "paper", "fgmbs − paper", "min F/F_nom", "K_v")]
    for name in pairs:
        p = pairs[name]
        r = ref.get(name)
        rows.append(
            (
                f"Ω{name}",
                _fmt(p["mean"]),
                _fmt(p["spread"], no_error=no_error),
                _fmt(r) if r else "",
                f"{p['mean'] - r:+.4f}" if r else "",
                _fmt(p["min_force_ratio"], 3),
                _fmt(p.get("dynamic_factor"), 3, ""),  # summaries before issue 20 have none
            )
        )
    errors = omega_standard_errors(d)
    for key in sorted(k for k in d if k.startswith("Omega_")):
        r = paper.get(key)
        rows.append(
            (
                key.replace("Omega_", "Ω_"),
                _fmt(d[key]),
                _fmt(errors[key], no_error=no_error),
                _fmt(r) if r else "",
                f"{d[key] - r:+.4f}" if r else "",
                "",
            )
        )
    if d.get("K_gamma"):  # planet load-sharing factors (ISO 6336-1, AGMA 6123); summaries before issue 10 have none
        rows.append(("", "", "", "", "", ""))
        rows.append(("planet factor K_γ", "mean", "peak", "", "", ""))
        for group, f in d["K_gamma"].items():
            rows.append((f"K_γ {group}", _fmt(f["mean"]), _fmt(f["peak"]), "", "", ""))
    rows.append(("", "", "", "", "", ""))
    rows.append(("mean torque [N·m]", "fgmbs", "", "paper", "difference", ""))
    for name, value in data["mean_torque_Nm"].items():
        r = ref_torque.get(name)
        rows.append(
            (f"T{name}", f"{value:.1f}", "", f"{r:.1f}" if r else "", f"{(value - r) / r:+.2%}" if r else "", "")
        )
    if data.get("speeds_rpm"):  # the nominal motion; summaries written before issue 22 have none
        in_carrier = data.get("speeds_in_carrier_rpm", {})
        rows.append(("", "", "", "", "", ""))
        rows.append(("nominal motion", "speed [rpm]", "in carrier [rpm]" if in_carrier else "", "torque [N·m]", "", ""))
        for body, rpm in data["speeds_rpm"].items():
            torque = data["torques_Nm"].get(body)
            relative = f"{in_carrier[body]:.2f}" if body in in_carrier else ""
            rows.append((body, f"{rpm:.2f}", relative, "" if torque is None else f"{torque:.1f}", "", ""))
    if data.get("mesh_axial_force_N"):  # helical meshes; summaries written before issue 11 have none
        rows.append(("", "", "", "", "", ""))
        rows.append(("axial force [N]", "fgmbs", "", "nominal", "difference", ""))
        for name, f in data["mesh_axial_force_N"].items():
            change = f"{(f['mean'] - f['nominal']) / f['nominal']:+.2%}"
            rows.append((f"Fa{name}", f"{f['mean']:.0f}", "", f"{f['nominal']:.0f}", change, ""))
        # a thrust can be nominally zero (an idler between two meshes): its difference in N
        rows.append(("thrust along axis [N]", "fgmbs", "", "nominal", "difference", ""))
        for gear, f in data["gear_thrust_N"].items():
            rows.append((gear, f"{f['mean']:+.0f}", "", f"{f['nominal']:+.0f}", f"{f['mean'] - f['nominal']:+.0f}", ""))
    if data.get("pin_force_N"):  # planet bearings; summaries written before this have none
        rows.append(("", "", "", "", "", ""))
        rows.append(("planet bearing load [N]", "mean", "peak", "nominal", "peak / nominal", ""))
        for name, f in data["pin_force_N"].items():
            ratio = f"{f['peak'] / f['nominal']:.3f}"
            rows.append((name, f"{f['mean']:.0f}", f"{f['peak']:.0f}", f"{f['nominal']:.0f}", ratio, ""))
    rows = [row + ("",) * (len(rows[0]) - len(row)) for row in rows]  # only the pairs' rows have a K_v
    widths = [max(len(str(row[i])) for row in rows) for i in range(len(rows[0]))]
    lines = ["  ".join(str(c).ljust(w) for c, w in zip(row, widths)).rstrip() for row in rows]
    w = data["dlsc"]["window_s"]
    per = data["dlsc"]["window_period"]
    if "overall_ratio" in data:
        lines.append(
            f"\noverall ratio {data['overall_ratio']:.3f}, output torque {data['output_torque_Nm']:.1f} N·m "
            "(the input torque times the ratio: fgmbs has no losses)"
        )
    precision = data.get("precision")
    if precision:
        tolerance = precision["tolerance"]
        reached = (
            f"largest {fmt_against(precision['standard_error'], tolerance)} (Ω{precision['worst']}) after "
            f"{precision['periods']} periods"
        )
        if precision.get("step_floor"):  # summaries before the step check have none
            lines.append(
                f"\nerror ≤ {tolerance:g} is below what the step of {data['step_s']:.3g} s resolves: halving it moves a "
                f"coefficient by {precision['step_floor']:.2g}; ask for at least that or give a finer --step "
                f"({reached})"
            )
        elif precision.get("floor"):  # summaries before issue 21 have none
            lines.append(
                f"\nerror ≤ {tolerance:g} is out of reach within --max-duration {precision['max_duration']:.4g} s: "
                f"about {precision['floor']:.2g} at best ({reached}); ask for that or give a longer --max-duration"
            )
        else:
            met = "reached" if precision["met"] else f"NOT reached within {precision['max_duration']:.4g} s"
            lines.append(f"\nerror (90 %) ≤ {tolerance:g} {met}: {reached}")
    proven = per.get("proven_from_periods", 16)  # summaries before the hunting period: measured from 16
    if proven is None or 2 < per["periods"] < proven:
        # measured by scripts/error_bars.py on 13 long runs (docs/guide/running.md#error-bars): not silent
        lines.append(
            "\n± is a 90 % interval, not measured to cover: this model has no hunting period (modal.hunting_period)"
            if proven is None
            else f"\n± is a 90 % interval, measured to cover from the hunting period of {proven} periods on (and "
            f"at 2); over {per['periods']} a line slower than the window can shift the mean unseen: in 3 of 13 "
            "long runs it covered only 29–58 % of 4- and 8-period windows"
        )
    lines.append(
        f"\naveraged over {w[0]:.4f}–{w[1]:.4f} s: {per['periods']} × {per['period_s']:.4f} s "
        f"({per['excitation']}); step {data['step_s']:.3g} s ({data['step_reason']}; highest natural "
        f"frequency {data['highest_natural_frequency_Hz']:.0f} Hz), "
        f"{data['steps']} steps in {data['wall_s']:.1f} s wall ({data['steps_per_s']:.0f} steps/s)"
    )
    by_source: dict[str, list[str]] = {}
    for name, k in data["mesh_stiffness"].items():
        by_source.setdefault(k["source"], []).append(name)
    lines.append("mesh stiffness: " + "; ".join(f"{src} for {', '.join(names)}" for src, names in by_source.items()))
    if "mesh_phase_cycles" in data:
        given = [n for n, derived in data.get("mesh_phase_derived", {}).items() if not derived]
        residuals = data.get("mesh_loop_residual_cycles", {})
        lines.append(
            "mesh phases [cycles]: "
            + ", ".join(f"{n} {p:.3f}" for n, p in data["mesh_phase_cycles"].items())
            + (f" (model file: {', '.join(given)}; the others from the layout)" if given else " (from the layout)")
            + "; loop residuals: "
            + (", ".join(f"{n} {r:+.3f}" for n, r in residuals.items()) if residuals else "none")
        )
    return "\n".join(lines)


ENVELOPE_BLOCKS = 1000  # most blocks a coefficient is drawn as: about a pixel each on the 10-inch, 120 dpi figure
MARGIN = 0.05  # of the data's range, above its largest and below its least value


@dataclass(frozen=True)
class Envelope:
    """A coefficient over blocks of whole mesh cycles: each block's mean and extremes."""

    time: np.ndarray  # [s] mean sample time of each block
    mean: np.ndarray
    low: np.ndarray
    high: np.ndarray
    cycles: int  # mesh cycles a block


def envelope(time: np.ndarray, series: np.ndarray, period: float, blocks: int = ENVELOPE_BLOCKS) -> Envelope:
    """`series` over blocks of whole periods `period` [s] (a mesh cycle, or as many as keep the blocks at most
    `blocks`) from the first sample on: a long run drawn sample by sample is a solid band; its block means show
    the trend and the block extremes the range, the global extremes among them."""
    cycles = max(1, math.ceil((time[-1] - time[0]) / (period * blocks)))
    starts = np.unique(np.searchsorted(time, np.arange(time[0], time[-1], cycles * period)))
    counts = np.diff(np.append(starts, len(series)))
    return Envelope(
        np.add.reduceat(time, starts) / counts,
        np.add.reduceat(series, starts) / counts,
        np.minimum.reduceat(series, starts),
        np.maximum.reduceat(series, starts),
        cycles,
    )


def coefficient_curves(results: Results, ls: LoadSharing, asm: Assembly, tau: bool = False) -> dict:
    """What dlsc.png draws: {"scale": time -> x factor (1, or omega_n of the first mesh for tau), "groups":
    {group: {"pairs": {pair: Envelope over its mesh cycles}, "limits": (low, high), the data's extremes with
    MARGIN}}}."""
    first = asm.transmission.load_sharing[0].pairs[0]
    groups = {}
    for group in asm.transmission.load_sharing:
        period = 1.0 / asm.kin.meshes[group.pairs[0]].mesh_frequency
        pairs = {name: envelope(results.time, ls.series[name], period) for name in group.pairs}
        low = min(e.low.min() for e in pairs.values())
        high = max(e.high.max() for e in pairs.values())
        margin = MARGIN * max(high - low, 1e-3)
        groups[group.name] = {"pairs": pairs, "limits": (low - margin, high + margin)}
    return {"scale": dimensionless_time_scale(asm, first) if tau else 1.0, "first": first, "groups": groups}


def plot_coefficients(results: Results, ls: LoadSharing, asm: Assembly, path: str | Path, tau: bool = False) -> Path:
    """PNG of every load-sharing group's coefficients over time [s] (dimensionless time with `tau`): each
    pair's mean over every mesh cycle (coefficient_curves) with its range shaded, the averaging window
    shaded grey, the legend beside the curves."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    curves = coefficient_curves(results, ls, asm, tau)
    scale, groups = curves["scale"], curves["groups"]
    fig, axes = plt.subplots(len(groups), 1, figsize=(11, 2.6 * len(groups) + 0.6), sharex=True, squeeze=False)
    for ax, (group, drawn) in zip(axes[:, 0], groups.items()):
        for n, (name, e) in enumerate(drawn["pairs"].items()):
            x = e.time * scale
            ax.fill_between(x, e.low, e.high, color=f"C{n}", alpha=0.2, lw=0)
            ax.plot(x, e.mean, color=f"C{n}", lw=0.9, label=f"Ω{name} = {ls.pairs[name].mean:.4f}")
        ax.axvspan(ls.window.start * scale, ls.window.end * scale, color="0.9", zorder=-1, label="averaging window")
        ax.axhline(1.0, color="k", lw=0.5)
        ax.set_ylim(*drawn["limits"])
        ax.set_ylabel(f"stage {group}")
        ax.grid(alpha=0.3)
        cycles = next(iter(drawn["pairs"].values())).cycles
        ax.legend(
            loc="upper left",
            bbox_to_anchor=(1.01, 1.0),
            fontsize=7,
            borderaxespad=0,
            title=f"{cycles} mesh cycle{'s' * (cycles > 1)} a point",
            title_fontsize=7,
        )
    if tau:
        label = f"dimensionless time τ = ω_n t  (ω_n = {scale:.4g} rad/s of mesh {curves['first']})"
    else:
        label = "time [s]"
    axes[-1, 0].set_xlabel(label)
    fig.suptitle(
        f"{results.info.model}: dynamic load-sharing coefficients (line: mean over each block of mesh cycles, "
        "band: its least to largest value)",
        fontsize=10,
    )
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def stiffness_summary(transmission, pairs: dict) -> dict:
    """JSON-ready LTCA summary of every pair ({name: PairStiffness}): stiffness over
    the mesh cycle along the tooth normal [N/mm], the mesh stiffness c_gamma of
    ISO 6336-1 (mean transverse stiffness k cos^2(beta_b) per mm of the loaded
    face width, N/(mm um)), ISO 6336-1's c' and c_gamma_alpha from it, contact
    ratios, the fit of the loaded transmission error, the face load factor
    K_H_beta and the static transmission error at the nominal load (along the
    line of action [um]: peak to peak and the amplitudes of the first three mesh
    harmonics), the working geometry of a cylindrical pair (`pair_geometry`;
    null for a face-gear pair), the face-gear radii, the paper's range where the
    model file gives one."""
    ranges = transmission.paper_reference.get("stiffness_range_N_per_mm", {})
    out = {"model": transmission.name, "source": transmission.source, "pairs": {}}
    for name, r in pairs.items():
        k = r.stiffness / 1e3
        per_width = r.transverse_stiffness / r.face_width / 1e9  # [N/(mm um)]
        single = per_width[r.teeth_in_contact == 1]
        entry = {
            "min_N_per_mm": float(k.min()),
            "mean_N_per_mm": float(k.mean()),
            "max_N_per_mm": float(k.max()),
            "c_gamma_N_per_mm_um": r.c_gamma / 1e9,  # [N/m^2] -> [N/(mm um)]
            # ISO 6336-1's names: c_gamma_alpha the mean (c_gamma_beta, the lead's share, is not modelled: the same
            # number), c' the single-pair stiffness, the largest in single contact; where one pair never carries
            # alone (eps_gamma >= 2), c_gamma_alpha / (0.75 eps_alpha + 0.25), ISO's relation between them
            "c_gamma_alpha_N_per_mm_um": r.c_gamma / 1e9,
            "c_prime_N_per_mm_um": float(
                single.max() if single.size else r.c_gamma / 1e9 / (0.75 * r.profile_contact_ratio + 0.25)
            ),
            **_pair_geometry(transmission, name),
            "face_width_mm": r.face_width * 1e3,
            "base_helix_angle_deg": float(np.degrees(r.base_helix_angle)),
            "contact_ratio": r.contact_ratio,
            "profile_contact_ratio": r.profile_contact_ratio,
            "overlap_ratio": r.overlap_ratio,
            "nominal_torque_Nm": r.torque,
            "model_uses": transmission.meshes[name].stiffness.source,
            "positions": r.positions.tolist(),
            "stiffness_N_per_mm": k.tolist(),
            "fit": {"a_rad": r.a.tolist(), "b_rad_per_Nm": r.b.tolist(), "c_rad_per_Nm_2_3": r.c.tolist()},
            "K_H_beta": r.K_H_beta,
            "transmission_error_um": static_transmission_error(r),
        }
        if name in ranges:
            entry["paper_range_N_per_mm"] = list(ranges[name])
        if r.face_gear is not None:
            g = r.face_gear
            entry["face_gear_mm"] = {
                "undercut_limit": g.undercut_radius * 1e3,
                "pointing_limit": g.pointing_radius * 1e3,
                "inner_radius": g.inner_radius * 1e3,
                "outer_radius": g.outer_radius * 1e3,
                "contact_inner": g.contact_inner * 1e3,
                "contact_outer": g.contact_outer * 1e3,
                "torque_radius": g.pitch_radius * 1e3,
            }
        out["pairs"][name] = entry
    return out


def _pair_geometry(transmission, mesh: str) -> dict:
    """The working geometry of a cylindrical pair for the stiffness summary (ISO 21771), [driver, driven], every
    diameter positive (a ring's too); null for a face-gear pair."""
    from fgmbs.physics.involute import radii
    from fgmbs.physics.pairs import pair_kind_of

    m = transmission.meshes[mesh]
    gears = (transmission.gears[m.driver], transmission.gears[m.driven])
    keys = ("working_pressure_angle_deg", "working_centre_distance_mm", "tip_diameters_mm", "root_diameters_mm")
    keys += ("path_of_contact_mm", "single_contact_diameters_mm")
    path = pair_kind_of(*gears).path_of_contact(*gears)
    if path is None:
        return dict.fromkeys(keys)
    values = (
        float(np.degrees(path.geometry.working_pressure_angle)),
        path.geometry.working_centre_distance * 1e3,
        [2e3 * radii(g).tip for g in gears],
        [2e3 * radii(g).root for g in gears],
        path.length * 1e3,
        [d * 1e3 for d in path.single_contact_diameters],
    )
    return dict(zip(keys, values))


def _pair_of(values: list[float]) -> str:
    """[driver, driven] as "44.840 / 79.400"."""
    return " / ".join(f"{v:.3f}" for v in values)


def stiffness_table(data: dict) -> str:
    """The LTCA summary as a table (stiffness along the tooth normal, c_gamma, ISO
    6336-1's transverse mesh stiffness per mm of face, K_H_beta and the static
    transmission error); face-gear radii below it."""
    lines = [
        (
            f"{'pair':6} {'min':>10} {'mean':>10} {'max':>10} [N/mm]  {'c_gamma':>7} [N/(mm um)]  {'eps':>5} "
            f"{'eps_a':>5} {'eps_b':>5}  {'K_Hb':>5}  TE [um]: {'p-p':>5} {'1st':>5} {'2nd':>5} {'3rd':>5}"
            f"   {'paper range [N/mm]':>19}  mean/paper   model uses"
        )
    ]
    notes = []
    for name, p in data["pairs"].items():
        paper, ratio = "", ""
        if "paper_range_N_per_mm" in p:
            low, high = p["paper_range_N_per_mm"]
            paper = f"{low:.3g}–{high:.3g}"
            ratio = f"{p['mean_N_per_mm'] / (0.5 * (low + high)):.2f}"
        te = p["transmission_error_um"]
        lines.append(
            f"{name:6} {p['min_N_per_mm']:10.4g} {p['mean_N_per_mm']:10.4g} {p['max_N_per_mm']:10.4g}"
            f"         {p['c_gamma_N_per_mm_um']:7.2f}              {p['contact_ratio']:5.2f} "
            f"{p['profile_contact_ratio']:5.2f} {p['overlap_ratio']:5.2f}  {p['K_H_beta']:5.3f}           "
            f"{te['peak_to_peak']:5.2f} {' '.join(f'{h:5.2f}' for h in te['harmonics'])}"
            f"   {paper:>19}  {ratio:>10}   {p['model_uses']}"
        )
        if p["working_centre_distance_mm"] is not None:
            notes.append(
                f"pair {name}: a_w {p['working_centre_distance_mm']:.4f} mm, alpha_wt "
                f"{p['working_pressure_angle_deg']:.4f} deg, d_a {_pair_of(p['tip_diameters_mm'])} mm, d_f "
                f"{_pair_of(p['root_diameters_mm'])} mm, g_alpha {p['path_of_contact_mm']:.3f} mm; c' "
                f"{p['c_prime_N_per_mm_um']:.2f}, c_gamma_alpha {p['c_gamma_alpha_N_per_mm_um']:.2f} N/(mm um)"
            )
        if "face_gear_mm" in p:
            g = p["face_gear_mm"]
            notes.append(
                f"face gear of pair {name}: undercut limit {g['undercut_limit']:.2f} mm, pointing limit "
                f"{g['pointing_limit']:.2f} mm; face width {g['inner_radius']:.2f}–{g['outer_radius']:.2f} mm, "
                f"engaged by the pinion {g['contact_inner']:.2f}–{g['contact_outer']:.2f} mm; "
                f"torque-force radius {g['torque_radius']:.2f} mm"
            )
    return "\n".join(lines + [""] + notes if notes else lines)
