"""Are the stated errors true? Long reference runs of the baseline and study
cases, cut into windows of N = 2, 4, 8, 16 and 17 periods (17: the reference
machine's hunting period, modal.hunting_period) at up to 48 whole-period
starts: for every pair coefficient, coverage of the long-run value and
(stated error / actual rms error) of the rule before issue 21 (plain mean,
s/sqrt(n) of the per-period means) and of fgmbs.load_sharing's
(harmonic-regression mean, 90 % sandwich error), and the new mean's error at
4 periods against the plain mean's at 8.

    nice -n 10 python scripts/error_bars.py simulate [CASE ...]   # long runs, cached in results/error_bars/
    python scripts/error_bars.py analyse                          # the table, from the cached runs
"""

from __future__ import annotations

import argparse
import json
import time
import warnings
from pathlib import Path

import numpy as np

from fgmbs.load_sharing import Window, load_sharing
from fgmbs.modelfile import load_model
from fgmbs.physics import modal
from fgmbs.physics.assembly import assemble
from fgmbs.results import Results
from fgmbs.solve import RunLengthWarning, plan, simulate
from fgmbs.studies.study import STUDY_RECORD_EVERY

MODELS = Path(__file__).resolve().parents[1] / "models"
CACHE = Path("results/error_bars")  # default --cache
# name -> (model file, overrides, reference periods): the baseline, then the study cases in priority order;
# a model whose period is a mesh cycle runs more of them (they are short)
CASES = {
    "baseline": ("fgdpsts.toml", {}, 64),
    "no errors": ("fgdpsts.toml", {"installation_error_um": 0.0, "eccentricity_error_um": 0.0}, 512),
    "planetary": ("planetary.toml", {}, 512),
    "spline S2 450": ("fgdpsts.toml", {"spline_clearance_um": 450.0}, 64),
    "support x0.05": ("fgdpsts.toml", {"support_stiffness_factor": 0.05}, 64),
    "support clearance II 50": ("fgdpsts.toml", {"support_clearance_stage2_um": 50.0}, 64),
    "backlash II 0": ("fgdpsts.toml", {"backlash_stage2_um": 0.0}, 64),
    "spline S2 0": ("fgdpsts.toml", {"spline_clearance_um": 0.0}, 64),
    "eccentricity II 50 (A=0)": (
        "fgdpsts.toml",
        {"eccentricity_error_stage2_um": 50.0, "eccentricity_error_stage1_um": 0.0, "installation_error_um": 0.0},
        64,
    ),
    "support x2": ("fgdpsts.toml", {"support_stiffness_factor": 2.0}, 64),
    "support clearance I 50": ("fgdpsts.toml", {"support_clearance_stage1_um": 50.0}, 64),
    "backlash I 50": ("fgdpsts.toml", {"backlash_stage1_um": 50.0}, 64),
    "connecting shafts 0.5e6": ("fgdpsts.toml", {"connecting_shaft_torsion_Nm_per_rad": 0.5e6}, 64),
}
WINDOWS = (2, 4, 8, 16, 17)


def _model(name: str):
    model, overrides, _ = CASES[name]
    return load_model(MODELS / model, {**overrides, "solver.record_every": STUDY_RECORD_EVERY})


def _file(cache: Path, name: str) -> Path:
    return cache / f"{name.replace(' ', '_').replace('/', '_')}.npz"


def simulate_cases(names: list[str], cache: Path, periods: int | None) -> None:
    """Run each case's reference (transient + its periods) and keep its mesh forces."""
    for name in names:
        if _file(cache, name).exists():
            continue
        transmission = _model(name)
        p = plan(assemble(transmission))
        n = periods or CASES[name][2]
        started = time.perf_counter()
        r = simulate(transmission, duration=p.transient + n * p.period, progress=False)
        kept = {
            k: v for k, v in r.series.items() if k.startswith(("mesh_force.", "mesh_force_peak.", "mesh_force_least."))
        }
        Results(r.time, kept, r.info).save(_file(cache, name))
        print(f"{name}: {n} x {p.period:.4g} s ({p.period_label}) in {time.perf_counter() - started:.0f} s")


def plain_rule(results: Results, asm, window: Window) -> dict[str, tuple[float, float]]:
    """Today's rule before issue 21, for comparison: each pair's plain mean over the window (over its
    sub-group's plain mean where it has one, else its nominal share) and the standard error s/sqrt(n) of
    its per-period means."""
    t = results.time
    inside = (t >= window.start - 1e-12) & (t < window.end - 1e-12)  # as fgmbs.load_sharing
    period = np.minimum(((t[inside] - window.start) / window.period + 1e-9).astype(int), window.periods - 1)
    force = {n: results[f"mesh_force.{n}"][inside] for n in asm.transmission.meshes}
    normaliser = dict(asm.kin.nominal_force)
    for group in asm.transmission.load_sharing:
        for sub in group.sub_groups:
            normaliser.update({n: np.mean([force[m].mean() for m in sub]) for n in sub})
    out = {}
    for name, f in force.items():
        ratio = f / normaliser[name]
        means = np.bincount(period, ratio, window.periods) / np.bincount(period, minlength=window.periods)
        out[name] = (float(ratio.mean()), float(means.std(ddof=1) / np.sqrt(window.periods)))
    return out


def analyse(name: str, cache: Path, starts: int) -> dict:
    """Windows of N periods at up to `starts` whole-period starts of the reference run: for every pair
    coefficient (its group's convention) the error against the reference's (the run's whole length, the
    same average) and the stated error, today's rule and the new one."""
    results = Results.load(_file(cache, name))
    asm = assemble(_model(name))
    p = plan(asm)
    end = results.info.duration_s
    total = round((end - p.transient) / p.period)  # simulate_cases ran the plan's transient and whole periods
    first = end - total * p.period

    def window(k, n):
        return Window(first + k * p.period, first + (k + n) * p.period, p.period, p.period_label, n)

    reference = load_sharing(results, asm, window(0, total)).pairs
    reference_plain = plain_rule(results, asm, window(0, total))
    rows = {}
    for n in WINDOWS:
        new_error, new_stated, old_error, old_stated = [], [], [], []
        for k in np.unique(np.linspace(0, total - n, min(starts, total - n + 1)).round().astype(int)):
            pairs = load_sharing(results, asm, window(k, n)).pairs
            plain = plain_rule(results, asm, window(k, n))
            new_error.append([pairs[m].mean - reference[m].mean for m in reference])
            new_stated.append([pairs[m].spread for m in reference])
            old_error.append([plain[m][0] - reference_plain[m][0] for m in reference])
            old_stated.append([plain[m][1] for m in reference])
        rows[n] = {
            rule: _score(np.abs(error), np.array(stated))
            for rule, error, stated in (("old", old_error, old_stated), ("new", new_error, new_stated))
        }
    hunting = modal.hunting_period(asm)
    return {
        "case": name,
        "period": f"{p.period:.4g} s ({p.period_label})",
        "periods": total,
        "hunting": hunting,
        "rows": rows,
    }


EXACT = 1e-9  # rms error below which a pair's windows all give the long-run value (a periodic response)


def _score(error: np.ndarray, stated: np.ndarray) -> dict:
    """Windows x pairs: the least coverage of a pair, the largest rms error of a pair, the range over pairs of
    (mean stated error / rms error) and the largest mean stated error; a pair every window gets exactly
    (rms below EXACT) counts as covered and has no ratio."""
    rms = np.sqrt(np.mean(error**2, axis=0))
    inexact = rms > EXACT
    ratio = stated.mean(axis=0)[inexact] / rms[inexact] if inexact.any() else np.array([np.nan])
    return {
        "coverage": float(np.mean(error <= stated + EXACT, axis=0).min()),
        "rms": float(rms.max()),
        "ratio": (float(ratio.min()), float(ratio.max())),
        "stated": float(stated.mean(axis=0).max()),
    }


def table(analyses: list[dict]) -> str:
    """Markdown, one row a case: per N the new rule's least coverage (the old rule's beside it), its range of
    stated error / rms error over the pairs, and the largest rms error of the plain and the new mean."""
    header = " / ".join(str(n) for n in WINDOWS)
    lines = [
        f"| case | hunting period | least coverage, new (old), N = {header} | stated / rms, new | "
        + "largest rms error, plain → new |",
        "|---|---|---|---|---|",
    ]

    def ratio(r):
        low, high = r["ratio"]
        return "exact" if not np.isfinite(low) else f"{low:.1f}–{high:.1f}"

    for a in analyses:
        r = a["rows"]
        coverage = " / ".join(f"{r[n]['new']['coverage']:.0%} ({r[n]['old']['coverage']:.0%})" for n in WINDOWS)
        ratios = " / ".join(ratio(r[n]["new"]) for n in WINDOWS)
        errors = " / ".join(f"{r[n]['old']['rms']:.1e} → {r[n]['new']['rms']:.1e}" for n in WINDOWS)
        lines.append(f"| {a['case']} | {a['hunting']} | {coverage} | {ratios} | {errors} |")
    return "\n".join(lines)


def main() -> None:
    warnings.simplefilter("ignore", RunLengthWarning)
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("action", choices=("simulate", "analyse"))
    parser.add_argument("cases", nargs="*", default=list(CASES), help="case names (default: all, in order)")
    parser.add_argument("--starts", type=int, default=48, help="window starts per N (spread over the run)")
    parser.add_argument("--periods", type=int, help="reference periods of every case (default: the case's own)")
    parser.add_argument("--cache", type=Path, default=CACHE, help="folder of the reference runs and table.json")
    args = parser.parse_args()
    unknown = [n for n in args.cases if n not in CASES]
    if unknown:
        parser.error(f"unknown case '{unknown[0]}'; the cases: {', '.join(CASES)}")
    if args.action == "simulate":
        simulate_cases(args.cases, args.cache, args.periods)
        return
    analyses = [analyse(name, args.cache, args.starts) for name in args.cases if _file(args.cache, name).exists()]
    print(table(analyses))
    (args.cache / "table.json").write_text(json.dumps(analyses, indent=1))


if __name__ == "__main__":
    main()
