"""Command line: argument parsing and printing only."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from fgmbs.model import ModelError, load_model
from fgmbs.model.loader import parse_value


def _overrides(pairs: list[str]) -> dict:
    out = {}
    for item in pairs:
        if "=" not in item:
            raise ModelError(f"--set {item}: expected NAME=VALUE, e.g. --set backlash_stage1_um=0")
        name, value = item.split("=", 1)
        out[name.strip()] = parse_value(value.strip())
    return out


def run(args) -> int:
    from fgmbs.load_sharing import load_sharing
    from fgmbs.physics.assembly import assemble
    from fgmbs.report import plot_coefficients, summary, table
    from fgmbs.solve import simulate

    model = load_model(args.model, _overrides(args.set))
    results = simulate(model, duration=args.duration, step=args.step, progress=not args.quiet)
    asm = assemble(model)
    ls = load_sharing(results, asm)
    results.series.update({f"dlsc.{name}": series for name, series in ls.series.items()})
    data = summary(results, ls, asm)
    out = Path(args.out) if args.out else Path("results") / model.name
    out.mkdir(parents=True, exist_ok=True)
    results.save(out / "results.npz")
    (out / "summary.json").write_text(json.dumps(data, indent=2, default=float))
    plot_coefficients(results, ls, asm, out / "dlsc.png")
    if args.json:
        Path(args.json).parent.mkdir(parents=True, exist_ok=True)
        Path(args.json).write_text(json.dumps(data, indent=2, default=float))
    print(table(data, model.paper_reference))
    print(f"\nwrote {out}/summary.json, {out}/results.npz (time histories), {out}/dlsc.png")
    return 0


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="fgmbs", description="Gear-transmission multibody simulation on Exudyn.")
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
    p.add_argument("--duration", type=float, help="simulated time [s] (default: transient + averaging turns)")
    p.add_argument("--step", type=float, help="time step [s] (default: chosen from the linearised model)")
    p.add_argument("--out", help="results folder (default: results/MODEL_NAME)")
    p.add_argument("--json", help="also write the JSON summary here")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=run)
    args = parser.parse_args(argv)
    from fgmbs.solve import SimulationDiverged

    try:
        return args.func(args)
    except ModelError as exc:
        print(f"fgmbs: model error: {exc}", file=sys.stderr)
        return 2
    except SimulationDiverged as exc:
        print(f"fgmbs: {exc}", file=sys.stderr)
        return 3
    except KeyboardInterrupt:
        print("fgmbs: interrupted; nothing was written for this run", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
