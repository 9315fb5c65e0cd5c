"""The force laws of spec section 3 as pure functions, and their two backends."""

import exudyn as exu
import numpy as np
import pytest

from fgmbs.builder import SymbolicOps, symbolic_periodic_curve
from fgmbs.physics import force_laws
from fgmbs.physics.stiffness_curve import periodic_interp, rectangular_curve

esym = exu.symbolic


def test_dead_zone_is_zero_inside_the_gap_and_shifted_outside():
    b = 10e-6
    x = np.array([-30e-6, -10e-6, -3e-6, 0.0, 10e-6, 25e-6])
    # spec section 3: f = x - b (x > b); 0 (|x| <= b); x + b (x < -b)
    np.testing.assert_allclose(force_laws.dead_zone(x, b), [-20e-6, 0.0, 0.0, 0.0, 0.0, 15e-6], rtol=0, atol=1e-18)


def test_open_gap_transmits_exactly_zero_force_even_with_damping():
    x = np.linspace(-9.99e-6, 9.99e-6, 101)
    f = force_laws.mesh_force(x, v=np.full_like(x, 0.5), k=1e9, c=1e5, b=10e-6)
    assert np.all(f == 0.0)  # exactly zero: the damper acts only in contact (spec section 10 decision)


def test_mesh_force_is_continuous_where_the_gap_closes():
    k, b = 8.5e8, 10e-6
    eps = 1e-12
    for edge in (b, -b):
        inside = force_laws.mesh_force(edge - np.sign(edge) * eps, 0.0, k, 0.0, b)
        outside = force_laws.mesh_force(edge + np.sign(edge) * eps, 0.0, k, 0.0, b)
        assert abs(outside - inside) <= k * 2 * eps  # Lipschitz with constant k: no jump at the edge


def test_mesh_force_never_pulls():
    # drive flank compressed but separating fast: k f + c v < 0 would be tensile, the law clips it to 0
    assert force_laws.mesh_force(12e-6, -10.0, 1e9, 1e5, 10e-6) == 0.0
    assert force_laws.mesh_force(-12e-6, 10.0, 1e9, 1e5, 10e-6) == 0.0


def test_bearing_force_is_linear_beyond_clearance():
    # k (q - b) + c v beyond the clearance
    assert force_laws.bearing_force(15e-6, 0.2, 2e8, 1e4, 10e-6) == pytest.approx(2e8 * 5e-6 + 1e4 * 0.2)


SPLINE = force_laws.SplineLaw(2e11, 3e4, 2e4, 0.1e-6, 50e-6, 2e4, 0.01, 3e3, 0.1e-6, 0.5e-6)


def test_spline_force_opposes_displacement_in_every_zone():
    for r in (0.05e-6, 20e-6, 80e-6):
        for angle in np.linspace(0, 2 * np.pi, 7):
            x, y = r * np.cos(angle), r * np.sin(angle)
            # moving outward: elastic part and friction both push back toward the centre
            fx, fy = force_laws.spline_force(x, y, 0.01 * np.cos(angle), 0.01 * np.sin(angle), SPLINE)
            assert fx * x + fy * y < 0


def test_spline_law_is_continuous_across_its_zones():
    # along a ray leaving the centre (at R = 0 itself the radial direction, and so friction's, is undefined)
    r = np.linspace(1e-9, 100e-6, 200001)
    fx, _ = force_laws.spline_force(r, 0 * r, 0.02 + 0 * r, 0 * r, SPLINE)
    # largest jump between neighbouring samples, against the elastic slope k_w dr:
    # the smoothed switches keep the law Lipschitz (no step an explicit integrator would chatter on)
    dr = r[1] - r[0]
    assert np.abs(np.diff(fx)).max() < 10 * SPLINE.stiffness * dr


def test_spline_beyond_s2_is_elastic_on_the_excess():
    law = SPLINE
    fx, _ = force_laws.spline_force(70e-6, 0.0, 1.0, 0.0, law)  # fast outward sliding: friction saturated
    expected = (
        -(
            law.stiffness * (70e-6 - law.clearance)
            + law.friction * np.tanh(1.0 / law.friction_velocity)
            + law.friction_damping * 1.0
        )
        - law.damping_x * 1.0
    )
    assert fx == pytest.approx(expected, rel=1e-9)


def test_rectangular_curve_has_the_requested_mean_and_range():
    k = rectangular_curve(7.46e8, 9.27e8, 8.5e8, 64, 0.05)
    assert k.mean() == pytest.approx(8.5e8, rel=1e-12)
    assert k.min() == pytest.approx(7.46e8) and k.max() <= 9.3e8


def test_symbolic_lookup_equals_numpy_interpolation():
    values = rectangular_curve(3.77e9, 4.78e9, 4.6e9, 16, 0.1)
    for cycles in (0.0, 0.013, 0.31, 0.5, 0.77, 0.9999, 3.25):
        expr = symbolic_periodic_curve(values, esym.Real(cycles))
        assert expr.Evaluate() == pytest.approx(periodic_interp(values, np.array(cycles)), rel=1e-12)


def test_symbolic_mesh_law_equals_numpy_law():
    for x, v in ((-20e-6, 0.1), (-5e-6, 0.3), (12e-6, -0.05), (30e-6, 0.2)):
        expected = force_laws.mesh_force(x, v, 8e8, 3e4, 10e-6)
        expr = force_laws.mesh_force(esym.Real(x), esym.Real(v), 8e8, 3e4, 10e-6, SymbolicOps)
        assert expr.Evaluate() == pytest.approx(expected, rel=1e-12, abs=1e-9)
