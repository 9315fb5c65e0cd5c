"""Command line: argument parsing and printing only."""

from __future__ import annotations

import argparse
import json
import math
import sys
import warnings
from pathlib import Path

from fgmbs.modelfile import ModelError, RunError, load_model
from fgmbs.modelfile.loader import parse_value


class _Parser(argparse.ArgumentParser):
    """Usage errors as one sentence, like every other error of fgmbs (argparse
    prints its whole usage block before the message)."""

    def error(self, message: str):
        self.exit(2, f"{self.prog}: {message}; see {self.prog} --help\n")


def _positive(what: str, example: str, number=float, zero: bool = False):
    """argparse type of a finite `number` (float or int) > 0 (with `zero`: >= 0): a zero or negative duration or step
    would reach Exudyn as a range error with a traceback."""

    def parse(text: str):
        try:
            value = number(text)
        except ValueError:
            value = math.nan
        if not (math.isfinite(value) and (value > 0 or zero and value == 0)):
            raise argparse.ArgumentTypeError(f"expected {what} {'>=' if zero else '>'} 0, e.g. {example}, got {text!r}")
        return value

    return parse


def _span(what: str, example: str, positive: bool = False):
    """argparse type of a range A:B of numbers with 0 <= A < B (with `positive`: 0 < A < B)."""

    def parse(text: str) -> tuple[float, float]:
        try:
            low, high = (float(part) for part in text.split(":"))
        except ValueError:
            low = high = math.nan
        if not (math.isfinite(low) and math.isfinite(high) and 0 <= low < high and (low > 0 or not positive)):
            bounds = "0 < A < B" if positive else "0 <= A < B"
            raise argparse.ArgumentTypeError(f"expected {what} A:B with {bounds}, e.g. {example}, got {text!r}")
        return low, high

    return parse


def _speed_points(text: str) -> int:
    """argparse type of --points: a sweep needs its two ends at least."""
    try:
        value = int(text)
    except ValueError:
        value = 0
    if value < 2:
        raise argparse.ArgumentTypeError(
            f"expected a number of speeds >= 2 (the range's two ends), e.g. --points 20, got {text!r}"
        )
    return value


DURATION = _positive("a simulated time [s]", "--duration 0.5")
TOLERANCE = _positive("a 90 % error of the coefficients", "--tolerance 0.01")
MAX_DURATION = _positive("a simulated time [s]", "--max-duration 20")
STEP = _positive("a time step [s]", "--step 5e-6")
SPEED = _positive("an input speed [rpm]", "--speed 0", zero=True)
WORKERS = _positive("a number of processes", "--workers 2", int)


def _add_precision_options(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--tolerance",
        type=TOLERANCE,
        metavar="ERR",
        help="average on, whole periods at a time, until every coefficient's stated 90 %% error is below ERR",
    )
    p.add_argument(
        "--max-duration",
        type=MAX_DURATION,
        metavar="S",
        help="longest simulated time with --tolerance [s] (default: ten planned averaging windows, at least two hunting "
        "periods)",
    )


def _show_warning(message, category, filename, lineno, file=None, line=None) -> None:
    """A warning of fgmbs (a plausibility note, a short run) as one line, without Python's source line."""
    print(f"fgmbs: warning: {message}", file=sys.stderr)


def _write_json(path: str, data: dict, announce: bool = True) -> None:
    """A command's --json file (its folder made); numpy numbers written as floats."""
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    Path(path).write_text(json.dumps(data, indent=2, default=float))
    if announce:
        print(f"wrote {path}")


def _overrides(pairs: list[str]) -> dict:
    out = {}
    for item in pairs:
        if "=" not in item:
            raise ModelError(f"--set {item}: expected NAME=VALUE, e.g. --set backlash_stage1_um=0")
        name, value = item.split("=", 1)
        out[name.strip()] = parse_value(value.strip())
    return out


def run(args) -> int:
    from fgmbs.pipeline import simulate_and_share
    from fgmbs.report import plot_coefficients, summary, table

    if args.ramp:
        return _run_up(args)
    model = load_model(args.model, _overrides(args.set))
    done = simulate_and_share(
        model,
        duration=args.duration,
        step=args.step,
        progress=not args.quiet,
        tolerance=args.tolerance,
        max_duration=args.max_duration,
    )
    results, asm, ls = done.results, done.assembly, done.load_sharing
    data = summary(results, ls, asm)
    out = Path(args.out) if args.out else Path("results") / model.name
    out.mkdir(parents=True, exist_ok=True)
    histories = results.save(out / "results.npz", full=args.full_results)
    (out / "summary.json").write_text(json.dumps(data, indent=2, default=float))
    # a model without [[load_sharing]] groups (one power path) has no coefficients to draw
    figure = " (no [[load_sharing]] group: no dlsc.png)"
    if asm.transmission.load_sharing:
        figure = f", {plot_coefficients(results, ls, asm, out / 'dlsc.png', tau=args.tau)}"
    if args.json:
        _write_json(args.json, data, announce=False)
    print(table(data, model.paper_reference))
    size = f"{histories.stat().st_size / 1e6:.3g} MB" + (", every series in float64" if args.full_results else "")
    print(f"\nwrote {out}/summary.json, {histories} (time histories, {size}){figure}")
    if args.spectra:
        from fgmbs.spectra import order_spectra, plot_spectra

        figure = plot_spectra(results, ls.window, asm, args.spectra)
        spectra = order_spectra(results, ls.window, asm)
        _write_json(figure.with_suffix(".json"), spectra, announce=False)
        print(f"wrote {figure} and {figure.with_suffix('.json')} (order spectra over the averaging window)")
        if spectra["left_out"]:
            why = next(iter(spectra["left_out"].values()))
            print(
                f"{len(spectra['left_out'])} named lines left out of the spectra (left_out in the JSON), the first: {why}"
            )
    if args.rerun or args.rerun_spawn:
        from fgmbs.viz.playback import record, spawn_viewer

        port = None
        if args.rerun_spawn:
            port = args.rerun_port
            try:
                spawn_viewer(port)
            except RuntimeError as exc:  # results are written already; only the live view failed
                print(f"fgmbs: {exc}", file=sys.stderr)
                return 4
        logged = record(results, asm, args.rerun, port, args.amplification, args.rerun_rate)
        where = args.rerun or f"the viewer on 127.0.0.1:{port}"
        print(
            f"logged {logged['samples']} samples (every {logged['decimation']}. step) to {where} "
            f"in {logged['log_s']:.1f} s"
        )
    return 0


STEADY_ONLY = ("tolerance", "max_duration", "spectra", "tau", "rerun", "rerun_spawn")  # a run-up has no steady window


def _run_up(args) -> int:
    """fgmbs run --ramp: the run-up, its order tracking and waterfall (fgmbs.runup)."""
    import time

    from fgmbs.runup import order_tracking, plot_waterfall, run_up, steady_resonances
    from fgmbs.units import RPM

    (low, high), ramp = args.ramp, f"--ramp {args.ramp[0]:g}:{args.ramp[1]:g}"
    if args.duration is None:
        raise RunError(f"{args.model}: {ramp} needs --duration S, the time the ramp takes, e.g. --duration 2")
    steady = next((name for name in STEADY_ONLY if getattr(args, name)), None)
    if steady:
        option = "--" + steady.replace("_", "-")
        raise RunError(
            f"{args.model}: {option} needs a steady run's averaging window, which {ramp} has not; leave it out"
        )
    started = time.perf_counter()
    model = load_model(args.model, _overrides(args.set))
    results, asm = run_up(model, low * RPM, high * RPM, args.duration, args.step, not args.quiet)
    tracking = order_tracking(results, asm)
    tracking["steady"] = steady_resonances(model, low, high)
    out = Path(args.out) if args.out else Path("results") / f"{model.name}-runup"
    out.mkdir(parents=True, exist_ok=True)
    histories = results.save(out / "results.npz", full=args.full_results)
    _write_json(out / "runup.json", tracking, announce=False)
    figure = plot_waterfall(tracking, asm, out / "waterfall.png")
    if args.json:
        _write_json(args.json, tracking, announce=False)
    info = results.info
    print(
        f"run-up of {model.name} {low:g}–{high:g} rpm in {args.duration:g} s ({tracking['acceleration_rpm_per_s']:.4g} "
        f"rpm/s): {info.steps} steps of {info.step_s:.3g} s, {tracking['window']['count']} windows of "
        f"{tracking['window']['label']}, {time.perf_counter() - started:.1f} s"
    )
    for name, mesh in tracking["meshes"].items():
        print(f"mesh force {name}: its orders' peaks (beside the Campbell diagram's crossings)")
        for order, track in mesh["orders"].items():
            if order.startswith(f"{name} ×"):
                peak = track["peak"]
                where = (
                    f"{peak['speed_rpm']:.0f} rpm"
                    if peak["inside"]
                    else f"an end of the ramp ({peak['speed_rpm']:.0f} rpm)"
                )
                crossings = ", ".join(f"{c:.0f} rpm" for c in tracking["crossings_rpm"].get(order, [])) or "none"
                print(
                    f"  {order} (order {tracking['orders'][order]:g}): {peak['amplitude_N']:.4g} N at {where}; "
                    f"crossings: {crossings}"
                )
    steady = tracking["steady"]
    found = "; ".join(
        f"{n} {', '.join(f'{v:.0f}' for v in peaks)}" for n, peaks in steady["resonances_rpm"].items() if peaks
    )
    doubt = (
        f" (the linear response may lose contact: {', '.join(steady['contact_doubts'])})"
        if steady["contact_doubts"]
        else ""
    )
    print(f"steady resonances (the frequency response's K_v peaks) [rpm]: {found or 'none in the ramp'}{doubt}")
    print(f"wrote {out}/runup.json, {histories}, {figure}")
    return 0


def sweep(args) -> int:
    from fgmbs.load_sharing import omega_standard_errors
    from fgmbs.modelfile.loader import check_override_names
    from fgmbs.report import fmt_against
    from fgmbs.studies.cases import cartesian, invalid_cases
    from fgmbs.studies.execute import run_sweep
    from fgmbs.studies.store import Store
    from fgmbs.studies.table import write_tables

    if len(args.param) != len(args.values):
        raise ModelError(
            "sweep: give one --values list after every --param, e.g. --param backlash_stage1_um --values 0,10,20"
        )
    grid = {name: [parse_value(v) for v in values.split(",")] for name, values in zip(args.param, args.values)}
    fixed = _overrides(args.set)
    check_override_names(args.model, list(grid) + list(fixed))
    cases = cartesian(args.model, grid, fixed, args.duration, args.step, args.tolerance, args.max_duration)
    # every case's values are checked before anything runs: a sweep in which no case can load is refused
    # with its first sentence; where only some can (a combination of a cartesian grid may be invalid while
    # its values alone are not, and cannot be left out), the others run and the invalid ones are recorded
    # as failed, listed here first so that nobody waits for the sweep to learn it
    invalid = invalid_cases(cases)
    if len(invalid) == len(cases):
        raise ModelError(invalid[0][1])
    if invalid:
        print(
            f"fgmbs: {len(invalid)} of {len(cases)} cases have invalid values; they are recorded as failed "
            "and the others run:",
            file=sys.stderr,
        )
        for case, error in invalid:
            print(f"  {_values(case.params)}: {error}", file=sys.stderr)
    out = Path(args.out) if args.out else Path("results") / "sweeps" / f"{Path(args.model).stem}-{'-'.join(grid)}"
    rows = run_sweep(
        cases,
        Store(out),
        scheduler=args.scheduler,
        workers=args.workers,
        progress=not args.quiet,
        retry_failed=args.retry_failed,
    )
    csv_path, json_path = write_tables(rows, out, args.json)
    figure = ""
    if any(r["status"] == "ok" for r in rows):
        from fgmbs.viz.study_figures import plot_sweep

        plot_sweep(rows, list(grid), out / "sweep.png", f"{Path(args.model).name}: {len(rows)} cases")
        figure = f", {out / 'sweep.png'}"
    for row in rows:
        if row["status"] == "ok":
            errors = omega_standard_errors(row["dlsc"])
            precision = row.get("precision")
            omega = "  ".join(
                # beside a tolerance, the digits that compare with it
                f"{k} {v:.4f} ± "
                + (fmt_against(errors[k], precision["tolerance"]) if precision else f"{errors[k]:.4f}")
                for k, v in row["dlsc"].items()
                if k.startswith("Omega_")
            )
            met = precision and ("" if precision["met"] else " (tolerance not met)")
            print(f"{_values(row['params'])}: {omega}{met or ''}")
        else:
            print(f"{_values(row['params'])}: failed: {row['error']}")
    failed = sum(r["status"] != "ok" for r in rows)
    print(
        f"\n{len(rows)} cases, {failed} failed; wrote {csv_path}, {json_path}{figure} (cases kept in {out / 'cases'})"
    )
    return _failure_status(rows)


def speeds(args) -> int:
    import numpy as np

    from fgmbs.modelfile.loader import check_override_names
    from fgmbs.physics.assembly import assemble
    from fgmbs.speed_sweep import assess, harmonic, plot_speed_sweep, time_domain

    fixed = _overrides(args.set)
    check_override_names(args.model, list(fixed))
    model = load_model(args.model, fixed)
    speeds_rpm = np.linspace(*args.rpm, args.points)
    out = Path(args.out) if args.out else Path("results") / "speeds" / Path(args.model).stem
    response = None
    if args.method in ("auto", "harmonic"):
        response, doubts = harmonic(model, speeds_rpm)
        where = "; ".join(f"mesh {n} from {s:.0f} rpm" for n, s in doubts.items())
        if doubts and args.method == "auto":
            print(
                f"the linearised model may lose contact ({where}), where the time domain takes its nonlinear branch: "
                "one simulation per speed instead (--method harmonic keeps the linear answer)",
                file=sys.stderr,
            )
            response = None
        elif doubts:
            print(
                f"fgmbs: warning: the linear response may lose contact ({where}); --method time there", file=sys.stderr
            )
    if response is None:
        response = time_domain(
            args.model,
            speeds_rpm,
            fixed,
            out,
            duration=args.duration,
            step=args.step,
            scheduler=args.scheduler,
            workers=args.workers,
            progress=not args.quiet,
            retry_failed=args.retry_failed,
        )
    if len(response.failed) == len(speeds_rpm):
        first = next(iter(response.failed.values()))
        print(f"fgmbs: every one of the {len(speeds_rpm)} speeds failed; the first: {first}", file=sys.stderr)
        return 1
    asm = assemble(model)
    sweep = assess(asm, response)
    data = {"model": model.name, **sweep.as_dict()}
    _write_json(out / "speeds.json", data, announce=False)
    if args.json:
        _write_json(args.json, data, announce=False)
    figure = plot_speed_sweep(asm, sweep, args.figure or out / "speeds.png")
    k_v = response.dynamic_factor
    for j, s in enumerate(speeds_rpm):
        if float(s) in response.failed:
            print(f"{s:9.1f} rpm: failed: {response.failed[float(s)]}")
            continue
        worst = max(k_v, key=lambda n: k_v[n][j])
        omega = "  ".join(f"{k.replace('Omega_', 'Ω_')} {v[j]:.4f}" for k, v in response.coefficients.items())
        print(f"{s:9.1f} rpm: K_v max {k_v[worst][j]:.4f} (mesh {worst})  {omega}")
    found = ", ".join(f"{s:.0f}" for s in sweep.all_resonances_rpm)
    print(f"\nresonances (K_v peaks) at {found} rpm" if found else "\nno resonance (K_v peak) within the range")
    print(
        "ISO 6336-1 n_E1 (pinion rpm -> input rpm): "
        + "; ".join(f"{n} {p.n_E1_rpm:.0f} -> {p.input_rpm:.0f}" for n, p in sweep.pairs.items())
    )
    strongest = sorted(sweep.campbell.crossings, key=lambda c: -c.weight)[:3]
    print(
        "strongest Campbell crossings in the range: "
        + (
            "; ".join(
                f"{c.excitation.label} on mode {c.mode} at {c.speed_rpm:.0f} rpm (weight {c.weight:.2f})"
                for c in strongest
            )
            or "none"
        )
    )
    kept = f" (cases kept in {out / 'cases'})" if response.method == "time" else ""
    print(f"\nwrote {out / 'speeds.json'}{', ' + args.json if args.json else ''}, {figure}{kept}")
    if response.failed:
        print(f"fgmbs: {len(response.failed)} of {len(speeds_rpm)} speeds failed (listed above)", file=sys.stderr)
    return 0


def _values(params: dict) -> str:
    return ", ".join(f"{k}={v}" for k, v in params.items()) or "baseline"


def _failure_status(rows: list[dict], what: str = "") -> int:
    """Exit status of a sweep or study: 1 when every case failed (nothing useful was computed), else 0;
    a partial failure is said on stderr, its cases are in the table with their errors."""
    failed, total = sum(r["status"] != "ok" for r in rows), len(rows)
    if failed == total:
        first = next(r["error"] for r in rows if r["status"] != "ok")
        print(f"fgmbs: {what}every one of the {total} cases failed; the first: {first}", file=sys.stderr)
        return 1
    if failed:
        print(f"fgmbs: {what}{failed} of {total} cases failed (their errors are in the table)", file=sys.stderr)
    return 0


def _study_name(text: str) -> str:
    """argparse type of a study name: a typo is a usage error naming the known studies, before any model is read."""
    from fgmbs.studies.catalogue import select

    try:
        select([text])
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None
    return text


def study(args) -> int:
    from fgmbs.studies.study import run_studies

    report, parts = run_studies(
        args.names,
        args.model,
        args.out,
        grid=args.grid,
        turns=args.turns,
        tolerance=args.tolerance,
        max_duration=args.max_duration,
        scheduler=args.scheduler,
        workers=args.workers,
        progress=not args.quiet,
    )
    print(f"wrote {report} and the figures and tables beside it")
    # each named study must give something: one whose cases all failed (every run diverged, say) fails the
    # command, while a study with some failed cases still has its figure
    return max((_failure_status(p["rows"], f"study '{p['name']}': ") for p in parts if p["rows"]), default=0)


def stiffness(args) -> int:
    import time

    from fgmbs.modelfile.ltca_cache import transmission_stiffness
    from fgmbs.report import stiffness_summary, stiffness_table

    started = time.perf_counter()
    model = load_model(args.model, _overrides(args.set))
    pairs = transmission_stiffness(model)
    data = stiffness_summary(model, pairs)
    data["wall_s"] = time.perf_counter() - started
    print(stiffness_table(data))
    if args.json:
        _write_json(args.json, data)
    if args.plot:
        from fgmbs.viz.study_figures import plot_stiffness

        Path(args.plot).parent.mkdir(parents=True, exist_ok=True)
        curves = {n: p.stiffness for n, p in pairs.items()}
        plot_stiffness(curves, args.plot, model.paper_reference.get("stiffness_range_N_per_mm"), f"{model.name}: LTCA")
        print(f"wrote {args.plot}")
    return 0


def modes(args) -> int:
    import time

    from fgmbs import modes as modal_analysis
    from fgmbs.physics.assembly import assemble
    from fgmbs.units import RPM

    if args.campbell and args.speed == 0:
        raise RunError(
            f"{args.model}: --campbell draws the modes of the loaded model against its input speed, which --speed 0 "
            "leaves at rest and unloaded; give --speed a turning speed, or leave out --campbell"
        )
    started = time.perf_counter()
    model = load_model(args.model, _overrides(args.set), None if args.speed is None else args.speed * RPM)
    asm = assemble(model)
    found = modal_analysis.modes(asm)
    print(modal_analysis.table(found[: args.count]))
    turning = model.operating.input_speed > 0
    state = f"at {model.operating.input_speed / RPM:g} rpm" if turning else "at rest"
    print(f"\n{len(found)} modes of {model.name} {state} in {time.perf_counter() - started:.2f} s")
    diagram = None
    if turning and (args.json or args.campbell):  # a model at rest has no speeds to draw its modes against
        from fgmbs.viz.campbell import campbell

        diagram = campbell(asm, found, args.speed_range, args.frequency_range)
    if args.json:
        campbell_curves = {"campbell": diagram.as_dict()} if diagram else {}
        _write_json(args.json, {**modal_analysis.summary(asm, found), **campbell_curves})
    if args.campbell:
        from fgmbs.viz.campbell import plot_campbell

        Path(args.campbell).parent.mkdir(parents=True, exist_ok=True)
        plot_campbell(asm, diagram, args.campbell)
        nominal = diagram.operating_speed_rpm
        near = sorted(diagram.crossings, key=lambda c: abs(c.speed_rpm - nominal))[:3]
        closest = "; ".join(
            f"{c.excitation.label} on mode {c.mode} at {c.speed_rpm:.0f} rpm (weight {c.weight:.2f})" for c in near
        )
        (s0, s1), (f0, f1) = diagram.speed_range, diagram.frequency_range
        print(
            f"wrote {args.campbell} ({s0:.0f}–{s1:.0f} rpm, {f0:.0f}–{f1:.0f} Hz): {len(diagram.crossings)} crossings, "
            f"nearest the operating speed: {closest or 'none'}"
        )
    if args.rerun:
        from fgmbs.viz.mode_playback import record_modes

        Path(args.rerun).parent.mkdir(parents=True, exist_ok=True)
        logged = record_modes(asm, found, args.rerun, count=args.count or 12)
        print(f"wrote {args.rerun}: {logged['modes']} modes animated in {logged['log_s']:.1f} s")
    return 0


def view(args) -> int:
    from fgmbs.viz.playback import view as open_viewer

    if not Path(args.recording).is_file():
        print(
            f"fgmbs: {args.recording}: no such recording; write one with fgmbs run MODEL --rerun FILE.rrd",
            file=sys.stderr,
        )
        return 2
    return open_viewer(args.recording)


def main(argv: list[str] | None = None) -> int:
    parser = _Parser(prog="fgmbs", description="Gear-transmission multibody simulation on Exudyn.")
    sub = parser.add_subparsers(dest="command", required=True)
    p = sub.add_parser("run", help="simulate one model and report its load-sharing coefficients")
    p.add_argument("model", help="model file, e.g. models/fgdpsts.toml")
    p.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="NAME=VALUE",
        help="a named study knob or a dotted model key (repeatable)",
    )
    p.add_argument("--duration", type=DURATION, help="simulated time [s] (default: transient + averaging turns)")
    p.add_argument(
        "--ramp",
        type=_span("input speeds [rpm]", "--ramp 1000:8000"),
        metavar="RPM0:RPM1",
        help="a run-up: the input follows a speed ramp from RPM0 to RPM1 over --duration, the output keeps its torque; "
        "writes the order tracking of the mesh forces (runup.json) and a waterfall figure",
    )
    _add_precision_options(p)
    p.add_argument("--step", type=STEP, help="time step [s] (default: chosen from the linearised model)")
    p.add_argument("--out", help="results folder (default: results/MODEL_NAME)")
    p.add_argument("--json", help="also write the JSON summary here")
    p.add_argument(
        "--full-results",
        action="store_true",
        help="keep every series in results.npz in float64, the velocities and the series that follow from the "
        "mesh forces too (about 3.4 x the size)",
    )
    p.add_argument("--tau", action="store_true", help="dlsc.png against dimensionless time τ = ω_n t, not seconds")
    p.add_argument(
        "--spectra",
        metavar="FILE.png",
        help="order spectra of the mesh forces, transmission errors and bearing forces over the averaging window "
        "(Hann, every mesh harmonic, gear turn and sideband named): a figure here, the named lines in FILE.json",
    )
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.add_argument("--rerun", metavar="FILE.rrd", help="write a 3D playback recording for the rerun viewer")
    p.add_argument("--rerun-spawn", action="store_true", help="stream the playback to a new rerun viewer")
    p.add_argument("--rerun-port", type=int, default=9876, help="port of the spawned viewer (on 127.0.0.1)")
    p.add_argument(
        "--rerun-rate",
        type=_positive("a sample rate [Hz]", "--rerun-rate 2000"),
        metavar="HZ",
        help="decimate the playback to this sample rate",
    )
    p.add_argument(
        "--amplification",
        type=float,
        default=300.0,
        help="scale of the vibration (motion about the static state) in the playback",
    )
    p.set_defaults(func=run)

    p = sub.add_parser("stiffness", help="mesh stiffness of every pair by loaded tooth contact analysis")
    p.add_argument("model", help="model file, e.g. models/fgdpsts.toml")
    p.add_argument("--set", action="append", default=[], metavar="NAME=VALUE", help="a knob or dotted model key")
    p.add_argument("--json", metavar="FILE", help="write the curves and their summary as JSON")
    p.add_argument("--plot", metavar="FILE.png", help="plot every curve over one mesh cycle")
    p.set_defaults(func=stiffness)

    p = sub.add_parser("modes", help="natural modes of the linearised model: table, Campbell diagram, mode shapes")
    p.add_argument("model", help="model file, e.g. models/fgdpsts.toml")
    p.add_argument("--set", action="append", default=[], metavar="NAME=VALUE", help="a knob or dotted model key")
    p.add_argument("--json", metavar="FILE", help="write every mode's frequencies, kind and energy shares as JSON")
    p.add_argument(
        "--speed",
        type=SPEED,
        metavar="RPM",
        help="input speed to linearise at, the model's input torque kept (default: the model's); 0: at rest and "
        'unloaded, where any member may have a torsional spring to ground (a [[shaft]] with b = "ground")',
    )
    p.add_argument("--campbell", metavar="FILE.png", help="draw the Campbell diagram")
    p.add_argument(
        "--speed-range",
        type=_span("input speeds [rpm]", "--speed-range 0:12000"),
        metavar="A:B",
        help="input speeds of the Campbell diagram [rpm] (default: to where the fastest mesh frequency meets the "
        "highest mode an excitation meets up to 1.2 x the operating speed)",
    )
    p.add_argument(
        "--frequency-range",
        type=_span("frequencies [Hz]", "--frequency-range 0:3000"),
        metavar="F0:F1",
        help="frequencies of the Campbell diagram [Hz] (default: to 1.1 x that mode's)",
    )
    p.add_argument("--rerun", metavar="FILE.rrd", help="write the mode shapes as animations for the rerun viewer")
    p.add_argument(
        "--count",
        type=_positive("a number of modes", "--count 12", int),
        metavar="N",
        help="show the first N modes in the table (default: all) and animate them (default: 12)",
    )
    p.set_defaults(func=modes)

    p = sub.add_parser("view", help="open a recording in the rerun viewer")
    p.add_argument("recording", help="a .rrd file written by fgmbs run --rerun")
    p.set_defaults(func=view)

    p = sub.add_parser("sweep", help="run the cartesian product of knob values, one simulation per case")
    p.add_argument("model", help="model file, e.g. models/fgdpsts.toml")
    p.add_argument("--param", action="append", required=True, metavar="NAME", help="a knob or dotted model key")
    p.add_argument(
        "--values",
        action="append",
        required=True,
        metavar="V1,V2,...",
        help="values of the --param before (--values=-1,0 when the first is negative)",
    )
    p.add_argument("--set", action="append", default=[], metavar="NAME=VALUE", help="fixed override for every case")
    p.add_argument("--duration", type=DURATION, help="simulated time per case [s]")
    _add_precision_options(p)
    p.add_argument("--step", type=STEP, help="time step [s]")
    p.add_argument("--out", help="results folder (default: results/sweeps/MODEL-PARAMS)")
    p.add_argument("--json", help="also write the JSON table here")
    p.add_argument(
        "--scheduler", help="Dask scheduler address (tcp://host:8786), or 'serial'; default: local processes"
    )
    p.add_argument("--workers", type=WORKERS, help="local worker processes (default: one per core)")
    p.add_argument("--retry-failed", action="store_true", help="run again the cases that failed before")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=sweep)

    from fgmbs.speed_sweep import METHODS

    p = sub.add_parser(
        "speeds",
        help="K_v, dynamic mesh forces and load-sharing coefficients against input speed at the model's torque",
    )
    p.add_argument("model", help="model file, e.g. models/spur_pair.toml")
    p.add_argument(
        "--rpm",
        required=True,
        type=_span("input speeds [rpm]", "--rpm 1000:12000", positive=True),
        metavar="A:B",
        help="input speeds from A to B [rpm]",
    )
    p.add_argument("--points", required=True, type=_speed_points, metavar="N", help="equally spaced speeds, >= 2")
    p.add_argument(
        "--method",
        choices=METHODS,
        default="auto",
        help="time: one simulation per speed; harmonic: the linearised model's frequency response (milliseconds a "
        "speed, no load-sharing coefficients); auto: harmonic unless it may lose contact (default: %(default)s)",
    )
    p.add_argument("--set", action="append", default=[], metavar="NAME=VALUE", help="fixed override for every speed")
    p.add_argument("--duration", type=DURATION, help="simulated time per speed [s]")
    p.add_argument("--step", type=STEP, help="time step [s]")
    p.add_argument("--out", help="results folder (default: results/speeds/MODEL)")
    p.add_argument("--json", help="also write the JSON here")
    p.add_argument("--figure", metavar="FILE.png", help="the figure (default: OUT/speeds.png)")
    p.add_argument("--scheduler", help="Dask scheduler address, or 'serial'; default: local processes")
    p.add_argument("--workers", type=WORKERS, help="local worker processes (default: one per core)")
    p.add_argument("--retry-failed", action="store_true", help="run again the speeds that failed before")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=speeds)

    from fgmbs.studies.catalogue import STUDIES

    p = sub.add_parser("study", help="run named studies of the paper (spec section 9) and write a report page")
    p.add_argument(
        "names", nargs="+", type=_study_name, metavar="NAME", help=f"study names, or all: {', '.join(STUDIES)}"
    )
    p.add_argument(
        "--model",
        default="models/fgdpsts.toml",
        help="model file that declares the studies' [knobs] (default: %(default)s, the reference machine)",
    )
    p.add_argument("--out", default="results/studies", help="folder of the report and figures (default: %(default)s)")
    p.add_argument(
        "--grid",
        choices=("paper", "reduced"),
        default="paper",
        help="paper: the paper's ranges; reduced: end points and short runs (a smoke test)",
    )
    p.add_argument(
        "--turns",
        type=_positive("a number of turns", "--turns 2", int),
        default=2,
        help="turns of the slowest excitation (O10 in the reference machine) averaged per case (paper grid); "
        "with --tolerance the first of them",
    )
    _add_precision_options(p)
    p.add_argument("--scheduler", help="Dask scheduler address, or 'serial'; default: local processes")
    p.add_argument("--workers", type=WORKERS, help="local worker processes (default: one per core)")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=study)
    args = parser.parse_args(argv)
    from fgmbs.solve import SimulationDiverged
    from fgmbs.studies.execute import SweepInterrupted

    try:
        with warnings.catch_warnings():
            warnings.showwarning = _show_warning
            return args.func(args)
    except ModelError as exc:
        print(f"fgmbs: model error: {exc}", file=sys.stderr)
        return 2
    except RunError as exc:
        print(f"fgmbs: {exc}", file=sys.stderr)
        return 2
    except SimulationDiverged as exc:
        print(f"fgmbs: {exc}", file=sys.stderr)
        return 3
    except SweepInterrupted as exc:
        print(f"fgmbs: {exc}", file=sys.stderr)
        return 130
    except KeyboardInterrupt:
        print("fgmbs: interrupted; run the same command again (it starts the run over)", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
