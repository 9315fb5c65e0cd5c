"""Force laws of meshes, bearings and spline supports (spec sections 3 and 10).

Each law is written once against a small `ops` namespace, so that the same
formula runs on numpy arrays (post-processing, the scipy reference) and on
Exudyn symbolic expressions (compiled user functions of the connectors)."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np


class NumpyOps:
    """numpy backend of the force laws."""

    minimum = staticmethod(np.minimum)
    maximum = staticmethod(np.maximum)
    tanh = staticmethod(np.tanh)
    sqrt = staticmethod(np.sqrt)
    sin = staticmethod(np.sin)
    cos = staticmethod(np.cos)
    mod = staticmethod(np.mod)

    @staticmethod
    def where(condition, a, b):
        return np.where(condition, a, b)

    @staticmethod
    def const(x):
        return x


def dead_zone(x, b, ops=NumpyOps):
    """f(x, b) = x - b (x > b); 0 (|x| <= b); x + b (x < -b): the backlash and
    clearance function of spec section 3 [m]."""
    return x - ops.maximum(ops.minimum(x, b), -b)


def mesh_force(x, v, k, c, b, ops=NumpyOps):
    """Normal mesh force [N] from the mesh deflection x [m], its rate v [m/s],
    stiffness k [N/m], damping c [N s/m] and half backlash b [m].

    F = k f(x, b) + c v while the teeth touch. Decision (spec section 10): the
    damper acts only in contact and the teeth can only push, so the force keeps
    the sign of the flank in contact (drive flank x > b: F >= 0, coast flank
    x < -b: F <= 0) and is zero across the gap."""
    force = k * dead_zone(x, b, ops) + c * v
    drive = ops.maximum(force, 0.0)
    coast = ops.minimum(force, 0.0)
    return ops.where(x > b, drive, ops.where(x < -b, coast, ops.const(0.0)))


def bearing_force(q, v, k, c, b, ops=NumpyOps):
    """Bearing reaction along one lateral coordinate [N]: k f(q, b_d) + c q'
    (spec section 3), acting against the displacement q [m]."""
    return k * dead_zone(q, b, ops) + c * v


def smooth_step(s, ops=NumpyOps):
    """C1 step from 0 (s <= -1/2) to 1 (s >= 1/2): 3u^2 - 2u^3, u = s + 1/2."""
    u = ops.minimum(ops.maximum(s + 0.5, 0.0), 1.0)
    return u * u * (3.0 - 2.0 * u)


class SplineLaw(NamedTuple):
    """Parameters of the floating-spline support law."""

    stiffness: float  # k_w [N/m]
    damping_x: float  # c_wx [N s/m]
    damping_y: float  # c_wy [N s/m]
    stick_limit: float  # S1 [m]
    clearance: float  # S2 [m]
    friction: float  # tau_0 F_N [N]
    friction_velocity: float  # v_eps of tanh(v / v_eps) [m/s]
    friction_damping: float  # c_m [N s/m]
    width_stick: float  # width of the switch at S1 [m]
    width_clearance: float  # width of the switch at S2 [m]


def spline_force(x, y, vx, vy, law: SplineLaw, ops=NumpyOps):
    """Support force on a floating pinion (Fx, Fy) [N] from its lateral
    displacement (x, y) [m] and velocity [m/s] (spec section 3):
    - R < S1: the spline shaft bends elastically, k_w R with damping c_w;
    - S1 <= R <= S2: the spline teeth slide: friction tau_0 F_N tanh(R'/v_eps)
      (regularised sgn) plus friction damping c_m R';
    - R > S2: the shaft bends again on the excess, k_w (R - S2) + c_w, plus friction.
    The region switches are C1 smooth steps, so that an explicit integrator sees
    a continuous force."""
    r = ops.sqrt(x * x + y * y + 1e-24)
    r_dot = (x * vx + y * vy) / r
    sliding = smooth_step((r - law.stick_limit) / law.width_stick, ops)
    beyond = smooth_step((r - law.clearance) / law.width_clearance, ops)
    friction = law.friction * ops.tanh(r_dot / law.friction_velocity) + law.friction_damping * r_dot
    radial = (1.0 - sliding) * law.stiffness * r + sliding * friction + beyond * law.stiffness * (r - law.clearance)
    elastic_share = 1.0 - sliding + beyond
    fx = -radial * x / r - elastic_share * law.damping_x * vx
    fy = -radial * y / r - elastic_share * law.damping_y * vy
    return fx, fy
