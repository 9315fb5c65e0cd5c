"""Summaries of a simulation for people and programs: the JSON summary, the
load-sharing table beside the paper's values, and the coefficient plot."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from fgmbs.load_sharing import LoadSharing, dimensionless_time_scale
from fgmbs.physics.assembly import Assembly
from fgmbs.results import Results


def summary(results: Results, ls: LoadSharing, asm: Assembly) -> dict:
    """The JSON summary of one run (the `--json` file)."""
    info = results.info
    mins = {n: p.minimum_force_ratio for n, p in ls.pairs.items()}
    return {
        "model": info["model"],
        "source": info["source"],
        "content_hash": info["content_hash"],
        "duration_s": info["duration_s"],
        "step_s": info["step_s"],
        "step_reason": info["step_reason"],
        "steps": info["steps"],
        "highest_natural_frequency_Hz": info["highest_natural_frequency_Hz"],
        "wall_s": info["wall_s"],
        "steps_per_s": info["steps_per_s"],
        "transient_s": info["transient_s"],
        "dlsc": ls.as_dict(),
        "mean_torque_Nm": {n: p.mean_torque for n, p in ls.pairs.items()},
        "min_force_ratio": mins,
        "nominal_force_N": asm.kin.nominal_force,
    }


def _fmt(x: float, digits: int = 4) -> str:
    return "—" if x is None or (isinstance(x, float) and math.isnan(x)) else f"{x:.{digits}f}"


def table(data: dict, paper: dict) -> str:
    """Load-sharing table: every coefficient and mean torque beside the paper's value."""
    d = data["dlsc"]
    pairs = d["pairs"]
    ref = paper.get("Omega", {})
    ref_torque = paper.get("mean_torque_Nm", {})
    rows = [("coefficient", "fgmbs", "± spread", "paper", "fgmbs − paper", "min F/F_nom")]
    for name in pairs:
        p = pairs[name]
        r = ref.get(name)
        rows.append(
            (
                f"Ω{name}",
                _fmt(p["mean"]),
                _fmt(p["spread"]),
                _fmt(r) if r else "",
                f"{p['mean'] - r:+.4f}" if r else "",
                _fmt(p["min_force_ratio"], 3),
            )
        )
    for key in sorted(k for k in d if k.startswith("Omega_")):
        r = paper.get(key)
        rows.append(
            (key.replace("Omega_", "Ω_"), _fmt(d[key]), "", _fmt(r) if r else "", f"{d[key] - r:+.4f}" if r else "", "")
        )
    rows.append(("", "", "", "", "", ""))
    rows.append(("mean torque [N·m]", "fgmbs", "", "paper", "difference", ""))
    for name, value in data["mean_torque_Nm"].items():
        r = ref_torque.get(name)
        rows.append(
            (f"T{name}", f"{value:.1f}", "", f"{r:.1f}" if r else "", f"{(value - r) / r:+.2%}" if r else "", "")
        )
    widths = [max(len(str(row[i])) for row in rows) for i in range(len(rows[0]))]
    lines = ["  ".join(str(c).ljust(w) for c, w in zip(row, widths)).rstrip() for row in rows]
    w = data["dlsc"]["window_s"]
    per = data["dlsc"]["window_period"]
    lines.append(
        f"\naveraged over {w[0]:.4f}–{w[1]:.4f} s: {per['periods']} × {per['period_s']:.4f} s "
        f"({per['excitation']}); step {data['step_s']:.3g} s ({data['step_reason']}; highest natural "
        f"frequency {data['highest_natural_frequency_Hz']:.0f} Hz), "
        f"{data['steps']} steps in {data['wall_s']:.1f} s wall ({data['steps_per_s']:.0f} steps/s)"
    )
    return "\n".join(lines)


def plot_coefficients(results: Results, ls: LoadSharing, asm: Assembly, path: str | Path) -> Path:
    """PNG of every load-sharing group's coefficients over dimensionless time,
    with the averaging window shaded."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    groups = asm.transmission.load_sharing
    first = groups[0].pairs[0]
    scale = dimensionless_time_scale(asm, first)
    tau = results.time * scale
    fig, axes = plt.subplots(len(groups), 1, figsize=(10, 2.6 * len(groups)), sharex=True, squeeze=False)
    for ax, group in zip(axes[:, 0], groups):
        for name in group.pairs:
            ax.plot(tau, ls.series[name], lw=0.5, label=f"Ω{name} = {ls.pairs[name].mean:.4f}")
        ax.axvspan(ls.window.start * scale, ls.window.end * scale, color="0.9", zorder=-1, label="averaging window")
        ax.axhline(1.0, color="k", lw=0.5)
        ax.set_ylabel(f"stage {group.name}")
        lo, hi = np.percentile(np.concatenate([ls.series[n] for n in group.pairs]), [0.5, 99.5])
        ax.set_ylim(min(lo, 0.8), max(hi, 1.2))
        ax.legend(loc="upper right", fontsize=7, ncol=3)
    axes[-1, 0].set_xlabel(f"dimensionless time τ = ω_n t  (ω_n = {scale:.4g} rad/s of mesh {first})")
    fig.suptitle(f"{results.info['model']}: dynamic load-sharing coefficients")
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path
