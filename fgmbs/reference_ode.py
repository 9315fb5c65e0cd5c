"""An independent integration of the same equations with scipy's solve_ivp:
the lumped equations M q'' = Q(t, q, q') assembled from the coefficient
vectors of fgmbs.physics.assembly (not from Exudyn's markers and Jacobians),
integrated with an adaptive Runge-Kutta method. Used to cross-check the
Exudyn model and as the speed reference of scripts/bench.py."""

from __future__ import annotations

import time as clock

import numpy as np
from scipy.integrate import solve_ivp

from fgmbs.model.transmission import Transmission
from fgmbs.physics.assembly import assemble
from fgmbs.postprocess import element_series
from fgmbs.results import Results
from fgmbs.solve import plan


def simulate_reference(
    t: Transmission, duration: float | None = None, rtol: float = 1e-8, atol: float = 1e-13, method: str = "RK45"
) -> Results:
    """Same start (static state at rest), same sampling times as fgmbs.solve.simulate."""
    asm = assemble(t)
    run = plan(asm, duration)
    n = asm.n
    inv_mass = 1.0 / asm.mass

    def rhs(time, y):
        q, v, slip = y[:n], y[n : 2 * n], y[2 * n :]
        force, slip_rate = asm.generalised_force(time, q, v, slip)
        return np.concatenate([v, force * inv_mass, slip_rate])

    samples = np.arange(0, run.steps + 1, asm.transmission.solver.record_every) * run.step
    q0 = asm.static_state()
    y0 = np.concatenate([q0, np.zeros(n), asm.initial_slip(q0)])
    started = clock.perf_counter()
    sol = solve_ivp(rhs, (0.0, samples[-1]), y0, method=method, t_eval=samples, rtol=rtol, atol=atol)
    wall = clock.perf_counter() - started
    if not sol.success:
        raise RuntimeError(f"solve_ivp failed: {sol.message}")
    q, v, slip = sol.y[:n].T, sol.y[n : 2 * n].T, sol.y[2 * n :].T
    info = {
        "model": t.name,
        "source": t.source,
        "content_hash": t.content_hash,
        "solver": f"solve_ivp {method}",
        "duration_s": float(samples[-1]),
        "step_s": run.step,
        "steps": int(sol.nfev),
        "wall_s": wall,
        "transient_s": run.transient,
        "dof_names": asm.dof_names,
        "rhs_evaluations": int(sol.nfev),
    }
    return Results(sol.t, {"q": q, "v": v, "slip": slip, **element_series(asm, sol.t, q, v, slip)}, info)
