"""The floating-spline friction law in Exudyn, as the builder makes it
(fgmbs.elements.spline.add_spline_support), on a block: a force below the friction
limit is held without creep, a force above it slides the block with the
Coulomb force, and a stick-slip oscillator follows its analytic motion."""

import exudyn as exu
import numpy as np
import pytest
from exudyn.itemInterface import (
    LoadCoordinate,
    MarkerNodeCoordinate,
    NodePointGround,
    NodeRigidBody2D,
    ObjectConnectorCoordinateSpringDamper,
    ObjectRigidBody2D,
    SensorNode,
)

from fgmbs.elements.spline import add_spline_support
from fgmbs.physics.force_laws import SplineLaw

pytestmark = pytest.mark.validation

MASS = 13.26  # [kg] pinion O4
STIFFNESS = 2.12e11  # [N/m] k_w of O4
FRICTION = 23.8e3  # [N] tau_0 F_N of O4
STEP = 1.18e-5  # [s] the reference machine's step


def law(friction_damping=0.0, clearance=1.0):
    """O4's spline without damping (so that the analytic answers are exact), and
    a floating range far beyond the travel unless given."""
    return SplineLaw(STIFFNESS, 0.0, 0.0, FRICTION / STIFFNESS, clearance, FRICTION, friction_damping, 0.5e-6)


def block(spline: SplineLaw, load_x, load_y=None, spring=0.0, duration=0.1):
    """A block of MASS on the spline law, loaded by load_x(t), load_y(t) [N] and
    held in x by a spring to ground [N/m]; RK44 at STEP. Returns time [s],
    position (samples x 2) [m] and slip (samples x 2) [m]."""
    sc = exu.SystemContainer()
    mbs = sc.AddSystem()
    node = mbs.AddNode(NodeRigidBody2D(referenceCoordinates=[0.0, 0.0, 0.0]))
    mbs.AddObject(ObjectRigidBody2D(nodeNumber=node, mass=MASS, inertia=1.0))
    keep = []
    slip_node = add_spline_support(mbs, node, spline, (0.0, 0.0), keep)
    markers = [mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=node, coordinate=j)) for j in range(2)]
    for marker, load in zip(markers, (load_x, load_y)):
        if load is not None:
            mbs.AddLoad(LoadCoordinate(markerNumber=marker, load=0.0, loadUserFunction=lambda mbs, t, f, g=load: g(t)))
    if spring:
        ground = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=mbs.AddNode(NodePointGround()), coordinate=0))
        mbs.AddObject(ObjectConnectorCoordinateSpringDamper(markerNumbers=[ground, markers[0]], stiffness=spring))
    position = mbs.AddSensor(
        SensorNode(nodeNumber=node, storeInternal=True, outputVariableType=exu.OutputVariableType.Coordinates)
    )
    slip = mbs.AddSensor(
        SensorNode(nodeNumber=slip_node, storeInternal=True, outputVariableType=exu.OutputVariableType.Velocity)
    )
    mbs.Assemble()
    settings = exu.SimulationSettings()
    steps = round(duration / STEP)
    settings.timeIntegration.numberOfSteps = steps
    settings.timeIntegration.endTime = steps * STEP
    settings.timeIntegration.verboseMode = 0
    settings.timeIntegration.explicit.computeEndOfStepAccelerations = False
    settings.solution.file.write = False
    settings.solution.sensors.writePeriod = STEP * (1 - 1e-9)
    exu.config.printToConsole = False
    try:
        mbs.SolveDynamic(settings, solverType=exu.DynamicSolverType.RK44)
    finally:
        exu.config.printToConsole = True
    q, p = mbs.GetSensorStoredData(position), mbs.GetSensorStoredData(slip)
    return q[:, 0], q[:, 1:3], p[:, 1:3]


def ramp(level, rise=5e-3):
    return lambda t: level * min(t / rise, 1.0)


def test_a_force_below_the_friction_limit_is_held_without_creep():
    # 0.9 of the limit along a diagonal, with a 536 Hz ripple (the stage-II mesh frequency) of 0.08 of the limit
    # on top: the peak stays below tau_0 F_N, so after the elastic set-up nothing may move
    ripple = lambda t: 0.08 * FRICTION * np.sin(2 * np.pi * 536 * t)
    fx = lambda t: ramp(0.9 * FRICTION * np.cos(0.5))(t) + ripple(t)
    fy = lambda t: ramp(0.9 * FRICTION * np.sin(0.5))(t)
    t, q, p = block(law(), fx, fy, duration=1.0)
    settled = t > 0.02
    assert np.abs(p).max() == 0.0  # the slip never moved: no creep at any force below the limit
    drift = np.abs(q[settled][-1000:].mean(axis=0) - q[settled][:1000].mean(axis=0)).max()
    assert drift < 1e-9  # issue: drift under 1e-9 m over 1 s
    # and it holds elastically: k_w |x| = the mean force
    assert STIFFNESS * np.hypot(*q[-1]) == pytest.approx(0.9 * FRICTION, rel=0.1)


def test_a_force_above_the_friction_limit_slides_the_block_with_the_coulomb_force():
    pull = 1.2 * FRICTION
    t, q, p = block(law(), ramp(pull, rise=1e-3), duration=0.05)
    sliding = t > 2e-3
    # Coulomb: m x'' = pull - tau_0 F_N once sliding; the fitted acceleration within 0.5 %
    acceleration = 2 * np.polyfit(t[sliding], q[sliding, 0], 2)[0]
    assert acceleration == pytest.approx((pull - FRICTION) / MASS, rel=5e-3)
    # the shaft stays bent by S1, the block leading its slip by the elastic range (plus what one explicit step
    # overshoots while the slip catches up: the force is capped at the limit, so it changes nothing)
    assert FRICTION / STIFFNESS <= q[-1, 0] - p[-1, 0] < 1.01 * FRICTION / STIFFNESS


def test_the_stop_of_the_floating_range_holds_the_block():
    pull = 1.5 * FRICTION
    t, q, _ = block(law(friction_damping=3.19e3, clearance=50e-6), ramp(pull, rise=1e-3), duration=0.05)
    # at rest against the stop the shaft bends on what lies beyond S2 + S1 (less the ramp's w/2) and the spline
    # in parallel sticks wherever the block's bounce left it, holding anything within +-tau_0 F_N (statically
    # indeterminate): pull = held + k_w (x - S2 - S1 - w/2), |held| <= tau_0 F_N
    rest = q[t > 0.04, 0].mean()
    held = pull - STIFFNESS * (rest - 50e-6 - FRICTION / STIFFNESS - 0.25e-6)
    assert abs(held) <= FRICTION
    assert np.ptp(q[t > 0.04, 0]) < 0.2 * FRICTION / STIFFNESS  # and it has come to rest there


def test_stick_slip_oscillator_follows_its_analytic_motion():
    """A block on a spring k to a wall, on a belt moving at V, with Coulomb
    friction F. Analytically it rides with the belt, x = V t, until the spring
    reaches the friction limit at x_e = F / k (t1 = x_e / V); from there it
    slips on the harmonic arc x = x_e + (V / w) sin(w (t - t1)), w = sqrt(k / m),
    about the sliding equilibrium, touching the belt speed once a period (with
    equal static and kinetic friction it never sticks again). Simulated in the
    belt's frame (Galilean: the same law sees the relative motion), where the
    spring's end moves back at V: spring force -k (y + V t)."""
    k, speed = 1e8, 0.01  # [N/m], [m/s]
    w = np.sqrt(k / MASS)
    x_e, t1 = FRICTION / k, FRICTION / k / speed
    t, y, _ = block(law(), lambda t: -k * speed * t, spring=k, duration=t1 + 5 * 2 * np.pi / w)
    x = y[:, 0] + speed * t
    riding = t < 0.95 * t1
    np.testing.assert_allclose(x[riding], speed * t[riding], rtol=0, atol=0.01 * x_e)  # rides with the belt
    arc = t > t1 + 0.1 * 2 * np.pi / w
    amplitude = speed / w
    analytic = x_e + amplitude * np.sin(w * (t[arc] - t1))
    # issue: within 1 %; the tangential compliance of the spline shaft (S1 = 0.11 um) shifts the slip onset by
    # S1 / V = 11 us, a phase of 0.03 rad: compare after shifting by it
    shifted = x_e + amplitude * np.sin(w * (t[arc] - t1 - FRICTION / STIFFNESS / speed))
    assert np.abs(x[arc] - shifted).max() < 0.01 * amplitude
    assert np.abs(x[arc] - analytic).max() < 0.05 * amplitude
    assert (x[arc].max() - x[arc].min()) / 2 == pytest.approx(amplitude, rel=0.01)
    assert x[arc].mean() == pytest.approx(x_e, abs=0.01 * amplitude)
