"""Speed of the reference machine's baseline model (run on demand: `make bench`).

Prints steps per second and simulated seconds per wall second of the Exudyn
model (median of repeated runs), the cost of each phase of a run, and the
ratio to the scipy solve_ivp integration of the same equations
(fgmbs.reference_ode, RK45, rtol 1e-8, atol 1e-12), timed on a shorter span
and scaled per simulated second."""

from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path

from fgmbs.builder import build
from fgmbs.model import load_model
from fgmbs.physics.assembly import assemble
from fgmbs.postprocess import element_series
from fgmbs.reference_ode import simulate_reference
from fgmbs.solve import simulate

MODEL = Path(__file__).resolve().parents[1] / "models" / "fgdpsts.toml"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=0.5, help="simulated time of the Exudyn runs [s]")
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--scipy-duration", type=float, default=0.01, help="simulated time of the scipy run [s]")
    args = parser.parse_args()

    t = load_model(MODEL)
    walls, rates, integrations = [], [], []
    for _ in range(args.repeat):
        started = time.perf_counter()
        r = simulate(t, duration=args.duration, progress=False)
        walls.append(time.perf_counter() - started)
        rates.append(r.info["steps_per_s"])
        integrations.append(r.info["wall_s"])
    solve_wall = statistics.median(integrations)
    asm = assemble(t)
    started = time.perf_counter()
    q0 = asm.static_state()
    build(asm, q0, 0 * q0, asm.initial_slip(q0))
    build_wall = time.perf_counter() - started
    started = time.perf_counter()
    element_series(asm, r.time, r["q"], r["v"], r["slip"])
    post_wall = time.perf_counter() - started
    exudyn_per_sim_s = statistics.median(walls) / args.duration

    ref = simulate_reference(t, duration=args.scipy_duration, rtol=1e-8, atol=1e-12)
    scipy_per_sim_s = ref.info["wall_s"] / args.scipy_duration

    print(
        f"model {t.name}: {len(asm.dof_names)} coordinates, {len(t.meshes)} meshes, step {r.info['step_s']:.4g} s "
        f"({r.info['step_reason']})"
    )
    print(f"Exudyn RK44, {args.duration} s simulated, median of {args.repeat}:")
    print(f"  steps per second (integration only): {statistics.median(rates):,.0f}")
    print(
        f"  wall per run (build + integrate + forces): {statistics.median(walls):.2f} s "
        f"[build {build_wall:.2f} s, integrate {solve_wall:.2f} s, element forces {post_wall:.2f} s]"
    )
    print(f"  simulated seconds per wall second: {1 / exudyn_per_sim_s:.4f}")
    print(
        f"scipy solve_ivp RK45 (rtol 1e-8, atol 1e-12), {args.scipy_duration} s simulated: "
        f"{ref.info['wall_s']:.2f} s wall, {ref.info['rhs_evaluations']:,} right-hand sides"
    )
    print(f"  simulated seconds per wall second: {1 / scipy_per_sim_s:.5f}")
    print(f"ratio Exudyn / scipy speed: {scipy_per_sim_s / exudyn_per_sim_s:.1f}x")


if __name__ == "__main__":
    main()
