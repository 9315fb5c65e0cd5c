"""Run the named studies of the catalogue: cases -> store -> tables ->
figure -> a short reading of each trend -> one report page."""

from __future__ import annotations

import time
import tomllib
from pathlib import Path

import numpy as np

from fgmbs.load_sharing import ESTIMATOR, coefficient_keys, omega_standard_errors
from fgmbs.studies.cases import Case
from fgmbs.studies.catalogue import REDUCED_DURATION, REDUCED_FIXED, STUDIES, Study, reduced, select
from fgmbs.studies.execute import run_sweep
from fgmbs.studies.store import Store
from fgmbs.studies.table import write_tables

ERROR_BARS = f"means and error bars: {ESTIMATOR}"

# a case outside the time-history study keeps every 8th state and the mesh forces' block means (fgmbs.solve):
# its coefficients agree with every-step recording to 1e-5 and its memory is an eighth
STUDY_RECORD_EVERY = 8


def run_study(
    study: Study,
    model: str | Path,
    out: str | Path,
    grid: str = "paper",
    turns: int = 2,
    scheduler=None,
    workers: int | None = None,
    progress: bool = True,
    tolerance: float | None = None,
    max_duration: float | None = None,
) -> dict:
    """Run one study; return {"name", "title", "figure" (None when every case failed: nothing to draw),
    "reading", "wall_s", "rows"}."""
    from fgmbs.modelfile import load_model
    from fgmbs.viz.study_figures import plot_histories, plot_stiffness, plot_sweeps

    folder = Path(out) / study.name
    folder.mkdir(parents=True, exist_ok=True)
    figure = folder / f"{study.name}.png"
    if study.form == "stiffness":
        transmission = load_model(model)
        curves = {name: mesh.stiffness.values for name, mesh in transmission.meshes.items()}
        plot_stiffness(curves, figure, transmission.paper_reference.get("stiffness_range_N_per_mm"))
        return {
            "name": study.name,
            "title": study.title,
            "figure": figure,
            "wall_s": 0.0,
            "reading": _stiffness_reading(transmission),
            "rows": [],
        }
    if grid == "reduced":
        study, fixed, duration = reduced(study), dict(REDUCED_FIXED), REDUCED_DURATION
    else:
        fixed, duration = {"solver.averaging_turns": turns}, None
        if study.form != "histories":  # the table needs the coefficients only: states at an eighth of the step rate
            fixed["solver.record_every"] = STUDY_RECORD_EVERY
    histories = str(folder / "histories") if study.form == "histories" else None
    per_sweep = [
        (
            s,
            [
                Case(
                    str(model),
                    s.params(v),
                    {**fixed, **s.fixed},
                    duration,
                    None,
                    histories,
                    tolerance,
                    max_duration,
                )
                for v in s.values
            ],
        )
        for s in study.sweeps
    ]
    all_cases = [c for _, cases in per_sweep for c in cases]
    rows = run_sweep(all_cases, Store(folder), scheduler=scheduler, workers=workers, progress=progress)
    write_tables(rows, folder)
    by_key = {r["key"]: r for r in rows}
    sweeps = [(s, [by_key[c.key] for c in cases]) for s, cases in per_sweep]
    if not any(r["status"] == "ok" for r in rows):
        figure = None
    elif study.form == "histories":
        plot_histories(study, _histories(sweeps, model, histories), figure)
    else:
        plot_sweeps(study, sweeps, figure)
    return {
        "name": study.name,
        "title": study.title,
        "figure": figure,
        "reading": _reading(study, sweeps),
        "wall_s": float(sum(r["wall_s"] for r in rows)),
        "rows": rows,
    }


def _histories(sweeps, model, folder) -> list[tuple]:
    from fgmbs.load_sharing import dimensionless_time_scale, load_sharing
    from fgmbs.modelfile import load_model
    from fgmbs.physics.assembly import assemble
    from fgmbs.results import Results

    items = []
    for sweep, rows in sweeps:
        row = rows[0]
        if row["status"] != "ok":
            continue
        case = row["case"]
        asm = assemble(load_model(model, {**case["fixed"], **case["params"]}))
        results = Results.load(Path(folder) / f"{row['key']}.npz")
        # every group's pairs and its first mesh's period (the curves are drawn over blocks of its cycles);
        # every mesh in one where the model has no group
        groups = {g.name: g.pairs for g in asm.transmission.load_sharing} or {"": tuple(asm.transmission.meshes)}
        groups = {name: (pairs, 1.0 / asm.kin.meshes[pairs[0]].mesh_frequency) for name, pairs in groups.items()}
        first_mesh = next(iter(asm.transmission.meshes))  # the reference machine's: 12, as the paper scales τ
        omega_n = dimensionless_time_scale(asm, first_mesh)
        items.append((sweep.label, results, load_sharing(results, asm), omega_n, groups))
    return items


def _reading(study: Study, sweeps) -> str:
    """A sentence per sweep: where each group's coefficient starts, ends and peaks."""
    lines = []
    for sweep, rows in sweeps:
        ok = [r for r in rows if r["status"] == "ok"]
        failed = len(rows) - len(ok)
        if not ok:
            lines.append(f"{sweep.label}: every case failed ({rows[0]['error']}).")
            continue
        parts = []
        for key in coefficient_keys(ok):
            values = np.array([r["dlsc"].get(key, np.nan) for r in ok])
            errors = np.array([omega_standard_errors(r["dlsc"]).get(key, np.nan) for r in ok])
            name = key.replace("Omega_", "Ω_")
            if len(ok) == 1:
                parts.append(f"{name} = {_with_error(values[0], errors[0])}")
                continue
            x = [r["params"][sweep.knob] for r in ok]
            parts.append(f"{name} {_trend(values, errors, x)}")
        if study.name == "spline_clearance":
            for gear in ok[-1]["spline_radius"]:
                r = [row["spline_radius"][gear]["max_um"] for row in ok]
                parts.append(f"max R of {gear} {r[0]:.1f} → {r[-1]:.1f} µm")
        minimum = min(min(p["min_force_ratio"] for p in r["dlsc"]["pairs"].values()) for r in ok)
        parts.append(
            "some mesh loses contact" if minimum <= 0 else f"every mesh stays in contact (min F/F_nom {minimum:.2f})"
        )
        lines.append(f"{sweep.label}: " + "; ".join(parts) + (f"; {failed} case(s) failed" if failed else "") + ".")
    return "\n".join(f"- {line}" for line in lines)


def _trend(values: np.ndarray, errors: np.ndarray, x: list) -> str:
    """How a coefficient goes from the first case to the last (and where it peaks): "unchanged within ±B" where
    the change is within B, the 90 % error of the difference of the end points (their stated 90 % errors in
    quadrature: no trend to name), else rises or falls, with the digits that show the change (one period's cases
    have no error to judge it by)."""
    change = values[-1] - values[0]
    bound = np.hypot(errors[0], errors[-1])
    finite = errors[np.isfinite(errors) & (errors > 0)]
    decimals = max([3, *(-np.floor(np.log10(finite))).astype(int)])  # an error's first significant digit
    within = abs(change) <= bound
    if not within and change:
        decimals = max(decimals, -int(np.floor(np.log10(abs(change)))))  # and the change's
    ends = f"{_with_error(values[0], errors[0], decimals, '')} to {_with_error(values[-1], errors[-1], decimals, '')}"
    ends += f" (max {values.max():.{decimals}f} at {x[int(values.argmax())]:g})"
    if within:
        return f"unchanged within ±{bound:.{decimals}f} (the 90 % error of the change {change:+.{decimals}f}): {ends}"
    note = "" if np.isfinite(bound) else " (one period: no error to judge the change by)"
    if not change:
        return f"unchanged: {ends}{note}"
    return f"{'rises' if change > 0 else 'falls'} by {change:+.{decimals}f} from {ends}{note}"


def _with_error(value: float, error: float, decimals: int = 3, none: str = " (one period: no stated error)") -> str:
    """A coefficient with its stated 90 % error, or with `none` where it has none."""
    return f"{value:.{decimals}f} ± {error:.{decimals}f}" if np.isfinite(error) else f"{value:.{decimals}f}{none}"


def _stiffness_reading(transmission) -> str:
    lines = []
    for name, mesh in transmission.meshes.items():
        v = mesh.stiffness.values / 1e3
        lines.append(f"- {name}: {v.min():.4g}–{v.max():.4g} N/mm, mean {v.mean():.4g} N/mm ({mesh.stiffness.source})")
    return "\n".join(lines)


def run_studies(names: list[str], model: str | Path, out: str | Path, **options) -> tuple[Path, list[dict]]:
    """Run the named studies ("all" for every one), write out/report.md; return
    its path and every study's part (see run_study)."""
    from fgmbs.modelfile import ModelError, load_model

    selected = select(names)
    load_model(model)  # the model's own first problem, before any case
    declared = tomllib.loads(Path(model).read_text()).get("knobs", {})
    missing = list(dict.fromkeys(k for n in selected for k in STUDIES[n].knobs if k not in declared))
    if missing:  # every case would fail on its first knob; say all of them at once instead
        lacking = [n for n in selected if set(STUDIES[n].knobs) & set(missing)]
        raise ModelError(
            f"{model}: [knobs]: this model lacks the knob{'s' * (len(missing) > 1)} {', '.join(missing)} that "
            f"{'studies' if len(lacking) > 1 else 'study'} {', '.join(lacking)} "
            f"{'set' if len(lacking) > 1 else 'sets'}; declare each as a [knobs.NAME] table (as "
            "models/fgdpsts.toml does) or give --model a model that has them"
        )
    out = Path(out)
    started = time.perf_counter()
    parts = [run_study(STUDIES[n], model, out, **options) for n in selected]
    wall = time.perf_counter() - started
    cpu = sum(p["wall_s"] for p in parts)
    averaging = (
        f"each case averaged until every coefficient's stated error is below {options['tolerance']:g}, from "
        f"{options.get('turns', 2)} turns of the slowest excitation on, met only from the case's hunting period on "
        f"(whole turns; {ERROR_BARS})"
        if options.get("tolerance")
        else f"turns of the slowest excitation averaged per case: {options.get('turns', 2)} (in the reference "
        "machine O10's: at 2 turns stage-II means err by about ±0.0025 rms but state 0.02-0.04, and the stated "
        f"errors are measured to cover from the hunting period on, 17 turns, see the docs' Error bars; {ERROR_BARS})"
    )
    header = (
        f"Grid: {options.get('grid', 'paper')}; {averaging}. This run: {wall / 60:.1f} min wall for {cpu / 60:.1f} "
        "min of case time (cases run in parallel; cases already in the store are not run again)."
    )
    lines = [f"# Studies of {Path(model).name}", "", header, ""]
    for p in parts:
        lines += [
            f"## {p['title']}",
            "",
            f"![{p['name']}]({p['figure'].relative_to(out)})" if p["figure"] else "(no figure: every case failed)",
            "",
            p["reading"],
            "",
            f"Table: `{p['name']}/table.csv`" if p["name"] != "mesh_stiffness" else "",
            "",
        ]
    report = out / "report.md"
    report.write_text("\n".join(lines))
    return report, parts
