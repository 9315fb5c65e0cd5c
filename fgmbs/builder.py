"""A `Transmission` becomes an Exudyn system of rigid bodies and connectors
with compiled (symbolic) force laws: the bodies, loads and sensors are made
here, each element's items by its kind (`build` in fgmbs.elements), with the
symbolic helpers below.

Each gear is an Exudyn 2D rigid body whose three coordinates are the gear's
lateral coordinates (a, b) and its rotation phi (positive in its nominal
sense of rotation); each rotor is a 1D mass. A mesh is a force element
(`ObjectGenericODE2` without mass) on the six coordinates of its two gears:
its deflection is the linear combination of spec section 3 and its force acts
back along the same coefficients. A marker-based connector would not do: a
marker on a body sees the rotation through sin(phi) and cos(phi), and the
drive train's free rigid-body rotation may wander arbitrarily far, which turns
the lever arms and feeds the wandering (measured: a run-away after 1.5 s).
The linear element keeps the rigid-body momentum exactly conserved, as RK4
conserves every linear invariant."""

from __future__ import annotations

from dataclasses import dataclass, field

import exudyn as exu
import numpy as np
from exudyn.advancedUtilities import ConvertFunctionToSymbolic
from exudyn.itemInterface import (
    LoadCoordinate,
    MarkerNodeCoordinate,
    NodePointGround,
    NodeRigidBody2D,
    ObjectGenericODE2,
    ObjectRigidBody2D,
    SensorNode,
)
from exudyn.utilities import CreateSymbolicUserFunction

from fgmbs.physics.assembly import Assembly

esym = exu.symbolic


class SymbolicOps:
    """Exudyn symbolic backend of the force laws in fgmbs.physics.force_laws."""

    minimum = staticmethod(esym.min)
    maximum = staticmethod(esym.max)
    sqrt = staticmethod(esym.sqrt)
    sin = staticmethod(esym.sin)
    cos = staticmethod(esym.cos)

    @staticmethod
    def where(condition, a, b):
        return esym.IfThenElse(condition, SymbolicOps.const(a), SymbolicOps.const(b))

    @staticmethod
    def const(x):
        return x if isinstance(x, esym.Real) else esym.Real(float(x))

    @staticmethod
    def vector(*entries):
        return symbolic_vector(list(entries))


def symbolic_periodic_curve(values: np.ndarray, cycles):
    """Piecewise-linear periodic lookup of equally spaced samples at mesh
    position `cycles` (symbolic): a balanced IfThenElse tree, so that only
    log2(n) comparisons are evaluated per call. Same curve as
    fgmbs.physics.stiffness_curve.periodic_interp. A compiled expression is
    evaluated again at every reference, so the comparisons read the position
    in cycles, and only the chosen segment scales it to samples."""
    n = len(values)
    if n == 1:
        return esym.Real(float(values[0]))
    position = esym.mod(cycles, 1.0)

    def segment(lo, hi):
        if hi - lo == 1:
            v0, v1 = float(values[lo]), float(values[(lo + 1) % n])
            return v0 + (v1 - v0) * (position * float(n) - float(lo))
        mid = (lo + hi) // 2
        return esym.IfThenElse(position < mid / n, segment(lo, mid), segment(mid, hi))

    return segment(0, n)


@dataclass
class ExudynModel:
    """An assembled Exudyn system and the handles the solver needs."""

    system_container: exu.SystemContainer
    mbs: exu.MainSystem
    assembly: Assembly
    coordinate_sensors: dict[str, int]  # body -> sensor of its node coordinates
    velocity_sensors: dict[str, int]  # body -> sensor of its node velocities
    slip_sensors: dict[str, int]  # supported body -> sensor of its support's first-order state (its node's velocities)
    node: dict[str, int]  # body -> its Exudyn node
    slip_nodes: dict[str, int]  # supported body -> the node whose velocity is its support's first-order state
    user_functions: list = field(default_factory=list)  # kept alive for Exudyn


def build(asm: Assembly, q0: np.ndarray, v0: np.ndarray, slip0: np.ndarray) -> ExudynModel:
    """Create the Exudyn system of a transmission with initial coordinates q0
    and velocities v0 (both in Assembly order) and the first-order state of
    its supports (Assembly.initial_slip)."""
    t = asm.transmission
    sc = exu.SystemContainer()
    mbs = sc.AddSystem()
    keep = []
    ground_node = mbs.AddNode(NodePointGround())
    ground_coordinate = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=ground_node, coordinate=0))

    node = {}
    for g in t.lateral_bodies.values():
        i = asm.start[g.name]
        node[g.name] = mbs.AddNode(
            NodeRigidBody2D(
                referenceCoordinates=[0.0, 0.0, 0.0],
                initialCoordinates=list(q0[i : i + 3]),
                initialVelocities=list(v0[i : i + 3]),
            )
        )
        mbs.AddObject(ObjectRigidBody2D(nodeNumber=node[g.name], mass=g.mass, inertia=g.inertia))
    for r in t.rotors.values():
        node[r.name] = r.build(mbs, float(q0[asm.start[r.name]]), float(v0[asm.start[r.name]]))

    for mesh in t.meshes.values():  # every element makes its own items (fgmbs.elements)
        mesh.build(mbs, asm, node, keep)

    slip_node = {}  # supported body -> the node that carries its support's first-order state
    for b in asm.supports:
        k = asm.state_start.get(b.gear, 0)
        state_node = b.build(mbs, node[b.gear], ground_coordinate, keep, slip0[k : k + b.state_size])
        if b.state_size:
            slip_node[b.gear] = state_node

    for s in t.shafts:  # every torsional coupling makes its own items (fgmbs.elements)
        s.build(mbs, asm, node, ground_node, keep)

    _add_linear_elements(mbs, asm, node)
    # the constant loads: input and output torque, and in a planetary stage the pins' errors and centrifugal loads
    owner = {i: (b, i - asm.start[b]) for b in node for i in range(asm.start[b], asm.start[b] + asm.width(b))}
    for i in np.flatnonzero(asm.load):
        body, coordinate = owner[i]
        marker = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=node[body], coordinate=coordinate))
        mbs.AddLoad(LoadCoordinate(markerNumber=marker, load=float(asm.load[i])))

    sensors = {}
    for kind in (exu.OutputVariableType.Coordinates, exu.OutputVariableType.Coordinates_t):
        sensors[kind] = {
            name: mbs.AddSensor(
                SensorNode(nodeNumber=n, storeInternal=True, writeToFile=False, outputVariableType=kind)
            )
            for name, n in node.items()
        }
    coordinates, velocities = sensors[exu.OutputVariableType.Coordinates], sensors[exu.OutputVariableType.Coordinates_t]
    slips = {
        gear: mbs.AddSensor(
            SensorNode(
                nodeNumber=n, storeInternal=True, writeToFile=False, outputVariableType=exu.OutputVariableType.Velocity
            )
        )
        for gear, n in slip_node.items()
    }
    mbs.Assemble()
    return ExudynModel(sc, mbs, asm, coordinates, velocities, slips, node, slip_node, keep)


def _add_linear_elements(mbs, asm: Assembly, node: dict[str, int]) -> None:
    """A planetary stage's planet pins and the turning frame's Coriolis and
    centripetal terms, each a constant-matrix element (add_linear_element)."""
    for e in asm.linear_law_elements():
        if e.kind in ("pin", "frame"):
            add_linear_element(mbs, asm, node, e)


def add_linear_element(mbs, asm: Assembly, node: dict[str, int], e) -> None:
    """An element whose law is linear in the coordinates (an Assembly
    LinearElement) as an Exudyn ObjectGenericODE2 with constant matrices on
    the nodes it joins: compiled, no user function."""
    touched = np.flatnonzero(np.any(e.stiffness != 0, axis=0) | np.any(e.damping != 0, axis=0))
    if not len(touched):
        return  # a frame at rest: no terms
    bodies = [b for b in node if any(asm.start[b] <= i < asm.start[b] + asm.width(b) for i in touched)]
    index = [asm.start[b] + j for b in bodies for j in range(asm.width(b))]
    mbs.AddObject(
        ObjectGenericODE2(
            name=f"{e.kind} {e.name}",
            nodeNumbers=[node[b] for b in bodies],
            stiffnessMatrix=e.stiffness[np.ix_(index, index)],
            dampingMatrix=e.damping[np.ix_(index, index)],
        )
    )


def sized_force_function(mbs, item, make_law, size: int):
    """Compile the force user function of an ObjectGenericODE2 with `size`
    coordinates. Exudyn records such a function with empty coordinate vectors,
    which cannot be indexed; the law is recorded on vectors of the right size
    instead, which then take the arguments' place."""
    q, q_t = esym.Vector("q", [0.0] * size), esym.Vector("q_t", [0.0] * size)
    recorded = ConvertFunctionToSymbolic(mbs, make_law(q, q_t), "forceUserFunction", item)
    recorded["argList"][3:5] = [q, q_t]
    function = esym.UserFunction()
    function.SetUserFunctionFromDict(mbs, recorded, "forceUserFunction", item, "None")
    mbs.SetObjectParameter(item, "forceUserFunction", function)
    return function, q, q_t


def symbolic_vector(entries: list):
    """A symbolic vector of expressions and numbers (the value a force user function returns)."""
    return esym.Vector([SymbolicOps.const(e) for e in entries])


def attach(mbs, item, law, type_name: str, keep: list) -> None:
    """Compile a force law into a symbolic user function and give it to a connector."""
    symbolic = CreateSymbolicUserFunction(mbs, law, "springForceUserFunction", itemTypeName=type_name)
    keep.append(symbolic)
    mbs.SetObjectParameter(item, "springForceUserFunction", symbolic)
