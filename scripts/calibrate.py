"""Calibrate the installation-error phases of the reference machine on its
baseline case (spec section 8), and print the values to write into
models/fgdpsts.toml with the record of how they were found.

The phases of the installation errors are unknowns of the paper (spec
section 5). They are fitted in steps, each a phase (or a pair of phases set
alike) against the coefficient it mainly steers: O1 for the stage-I split
12/13, then the face gears O2 and O3 together (O1's reach alone may end short
of the paper's value), O6 for pinion O4's split 610/710 and
O8 for pinion O5's split 810/910. Each step scans its phase over a full turn
with the phases found before it in place, fits the scan with a two-harmonic
Fourier series (the coefficients are periodic in the phase) and takes the
phase where the fit meets the paper's value, or comes closest. The
steps are swept twice, as they interact, and the combination is checked in
one long run. Everything else stays as the model
file has it. Runs go two at a time (the machine's two cores)."""

from __future__ import annotations

import argparse
import json
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

MODEL = Path(__file__).resolve().parents[1] / "models" / "fgdpsts.toml"
STEPS = [  # (phase keys set alike, coefficient they steer, paper value)
    (["gear.O1.installation_phase_deg"], "12", 1.0383),
    (["gear.O2.installation_phase_deg", "gear.O3.installation_phase_deg"], "12", 1.0383),
    (["gear.O6.installation_phase_deg"], "610", 0.914),
    (["gear.O8.installation_phase_deg"], "810", 0.948),
]


def evaluate(overrides: dict) -> dict:
    """Paper-convention coefficients of one baseline run with `overrides`."""
    from fgmbs.modelfile import load_model
    from fgmbs.pipeline import simulate_and_share

    ls = simulate_and_share(load_model(MODEL, overrides), progress=False).load_sharing
    return {n: (p.mean, p.spread) for n, p in ls.pairs.items()}


def fit_phase(phases: np.ndarray, values: np.ndarray, target: float, previous: float | None) -> float:
    """Phase [deg] where a two-harmonic fit of values(phase) meets the target
    (of its crossings the one nearest `previous`), or comes closest."""
    rad = np.radians(phases)
    basis = lambda p: np.stack([np.ones_like(p), np.cos(p), np.sin(p), np.cos(2 * p), np.sin(2 * p)], -1)
    coef = np.linalg.lstsq(basis(rad), values, rcond=None)[0]
    fine = np.radians(np.arange(0.0, 360.0, 0.25))
    miss = np.abs(basis(fine) @ coef - target)
    crossings = fine[miss < 1e-3]
    if previous is None or not len(crossings):
        return float(np.degrees(fine[np.argmin(miss)]))
    distance = np.abs(np.angle(np.exp(1j * (crossings - np.radians(previous)))))
    return float(np.degrees(crossings[np.argmin(distance)]))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--turns", type=int, default=4, help="O10 turns averaged per scan run")
    parser.add_argument(
        "--check-turns",
        type=int,
        default=17,
        help="O10 turns averaged in the final check (17: one hunting period, from which its stated error is proven)",
    )
    parser.add_argument("--points", type=int, default=8, help="scan points per phase")
    parser.add_argument("--passes", type=int, default=2, help="sweeps over all steps (the steps interact)")
    parser.add_argument(
        "--duration",
        type=float,
        help="simulated time per run [s] instead of transient + turns "
        "(with a 10 %% transient: a quick check of the procedure, not a calibration)",
    )
    args = parser.parse_args()
    scan = np.arange(args.points) * 360.0 / args.points
    found = {}
    run_options = {"solver.averaging_turns": args.turns}
    check_options = {"solver.averaging_turns": args.check_turns}
    if args.duration:
        short = {"solver.duration_s": args.duration, "solver.transient_s": 0.1 * args.duration}
        run_options, check_options = {**run_options, **short}, {**check_options, **short}
    with ProcessPoolExecutor(max_workers=2) as pool:
        for keys, pair, target in STEPS * args.passes:
            cases = [{**run_options, **found, **{k: float(p) for k in keys}} for p in scan]
            results = list(pool.map(evaluate, cases))
            values = np.array([r[pair][0] for r in results])
            phase = fit_phase(scan, values, target, found.get(keys[0]))
            found.update({k: phase for k in keys})
            print(
                f"{', '.join(keys)}: Omega{pair} over the scan {dict(zip(scan.tolist(), np.round(values, 4).tolist()))}"
                f" -> {phase:.2f} deg",
                flush=True,
            )
        check = pool.submit(evaluate, {**check_options, **found}).result()
    print(
        json.dumps(
            {"phases_deg": found, "check": {n: [round(m, 4), round(s, 4)] for n, (m, s) in check.items()}}, indent=1
        )
    )


if __name__ == "__main__":
    main()
