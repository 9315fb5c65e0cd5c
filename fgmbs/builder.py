"""The only code that creates Exudyn items: a `Transmission` becomes an Exudyn
system of rigid bodies and connectors with compiled (symbolic) force laws.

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
    MarkerBodyPosition,
    MarkerNodeCoordinate,
    Node1D,
    NodePointGround,
    NodeRigidBody2D,
    ObjectConnectorCartesianSpringDamper,
    ObjectConnectorCoordinateSpringDamper,
    ObjectGenericODE2,
    ObjectGround,
    ObjectMass1D,
    ObjectRigidBody2D,
    SensorNode,
)
from exudyn.utilities import CreateSymbolicUserFunction

from fgmbs.physics import force_laws
from fgmbs.physics.assembly import Assembly

esym = exu.symbolic


class SymbolicOps:
    """Exudyn symbolic backend of the force laws in fgmbs.physics.force_laws."""

    minimum = staticmethod(esym.min)
    maximum = staticmethod(esym.max)
    tanh = staticmethod(esym.tanh)
    sqrt = staticmethod(esym.sqrt)
    sin = staticmethod(esym.sin)
    cos = staticmethod(esym.cos)

    @staticmethod
    def where(condition, a, b):
        return esym.IfThenElse(condition, SymbolicOps.const(a), SymbolicOps.const(b))

    @staticmethod
    def const(x):
        return x if isinstance(x, esym.Real) else esym.Real(float(x))


def symbolic_periodic_curve(values: np.ndarray, cycles):
    """Piecewise-linear periodic lookup of equally spaced samples at mesh
    position `cycles` (symbolic): a balanced IfThenElse tree, so that only
    log2(n) comparisons are evaluated per call. Same curve as
    fgmbs.physics.stiffness_curve.periodic_interp."""
    n = len(values)
    if n == 1:
        return esym.Real(float(values[0]))
    s = esym.mod(cycles, 1.0) * float(n)

    def segment(lo, hi):
        if hi - lo == 1:
            v0, v1 = float(values[lo]), float(values[(lo + 1) % n])
            return v0 + (v1 - v0) * (s - float(lo))
        mid = (lo + hi) // 2
        return esym.IfThenElse(s < float(mid), segment(lo, mid), segment(mid, hi))

    return segment(0, n)


def _mesh_law(asm: Assembly, name: str, q, q_t):
    """Symbolic force of one mesh on the coordinates (driver a, b, phi, driven
    a, b, phi); q, q_t are the symbolic coordinate vectors it reads."""
    mesh, kin = asm.transmission.meshes[name], asm.kin.meshes[name]
    i, j = asm.start[kin.driver], asm.start[kin.driven]
    coefficients = [float(c) for c in asm.mesh_matrix[asm.mesh_names.index(name)][[i, i + 1, i + 2, j, j + 1, j + 2]]]
    err = asm.mesh_error[name]
    values, frequency, phase = mesh.stiffness.values, kin.mesh_frequency, mesh.stiffness_phase

    def law(mbs, t, itemNumber, q_unsized, q_t_unsized):
        x = sum(c * q[k] for k, c in enumerate(coefficients)) + err.value(t, SymbolicOps)
        x_dot = sum(c * q_t[k] for k, c in enumerate(coefficients)) + err.rate(t, SymbolicOps)
        stiffness = symbolic_periodic_curve(values, frequency * t + phase)
        force = force_laws.mesh_force(x, x_dot, stiffness, mesh.damping, mesh.backlash, SymbolicOps)
        return (-force) * esym.Vector(coefficients)  # generalised force -F dx/dq

    return law


def _bearing_law(k: float, c: float, clearance: float):
    def law(mbs, t, itemIndex, u, v, stiffness, damping, offset):
        return force_laws.bearing_force(u, v, k, c, clearance, SymbolicOps)

    return law


def _spline_law(params: tuple):
    def law(mbs, t, itemIndex, u, v, k, d, offset):
        fx, fy = force_laws.spline_force(u[0], u[1], v[0], v[1], params, SymbolicOps)
        return [-fx, -fy, esym.Real(0.0)]  # the connector applies -returned force to the pinion (marker 1)

    return law


@dataclass
class ExudynModel:
    """An assembled Exudyn system and the handles the solver needs."""

    system_container: exu.SystemContainer
    mbs: exu.MainSystem
    assembly: Assembly
    coordinate_sensors: dict[str, int]  # body -> sensor of its node coordinates
    velocity_sensors: dict[str, int]  # body -> sensor of its node velocities
    node: dict[str, int]
    user_functions: list = field(default_factory=list)  # kept alive for Exudyn


def build(asm: Assembly, q0: np.ndarray, v0: np.ndarray) -> ExudynModel:
    """Create the Exudyn system of a transmission with initial coordinates q0
    and velocities v0 (both in Assembly order)."""
    t = asm.transmission
    sc = exu.SystemContainer()
    mbs = sc.AddSystem()
    keep = []
    ground = mbs.AddObject(ObjectGround())
    ground_node = mbs.AddNode(NodePointGround())
    ground_coordinate = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=ground_node, coordinate=0))
    ground_point = mbs.AddMarker(MarkerBodyPosition(bodyNumber=ground, localPosition=[0.0, 0.0, 0.0]))

    node, body, rotation_marker = {}, {}, {}
    for g in t.gears.values():
        i = asm.start[g.name]
        node[g.name] = mbs.AddNode(
            NodeRigidBody2D(
                referenceCoordinates=[0.0, 0.0, 0.0],
                initialCoordinates=list(q0[i : i + 3]),
                initialVelocities=list(v0[i : i + 3]),
            )
        )
        body[g.name] = mbs.AddObject(ObjectRigidBody2D(nodeNumber=node[g.name], mass=g.mass, inertia=g.inertia))
        rotation_marker[g.name] = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=node[g.name], coordinate=2))
    for r in t.rotors.values():
        i = asm.start[r.name]
        node[r.name] = mbs.AddNode(
            Node1D(referenceCoordinates=[0.0], initialCoordinates=[float(q0[i])], initialVelocities=[float(v0[i])])
        )
        mbs.AddObject(ObjectMass1D(nodeNumber=node[r.name], mass=r.inertia))
        rotation_marker[r.name] = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=node[r.name], coordinate=0))

    for name, kin in asm.kin.meshes.items():
        element = mbs.AddObject(
            ObjectGenericODE2(name=f"mesh {name}", nodeNumbers=[node[kin.driver], node[kin.driven]])
        )
        keep.append(_sized_force_function(mbs, element, lambda q, q_t, n=name: _mesh_law(asm, n, q, q_t), 6))

    for b in t.bearings:
        for j in range(2):
            marker = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=node[b.gear], coordinate=j))
            connector = mbs.AddObject(
                ObjectConnectorCoordinateSpringDamper(
                    markerNumbers=[ground_coordinate, marker], stiffness=b.stiffness[j], damping=b.damping[j]
                )
            )
            if b.clearance > 0:  # without clearance the built-in linear law is the same law, compiled
                _attach(
                    mbs,
                    connector,
                    _bearing_law(b.stiffness[j], b.damping[j], b.clearance),
                    "ObjectConnectorCoordinateSpringDamper",
                    keep,
                )

    for s in t.splines:
        marker = mbs.AddMarker(MarkerBodyPosition(bodyNumber=body[s.gear], localPosition=[0.0, 0.0, 0.0]))
        connector = mbs.AddObject(
            ObjectConnectorCartesianSpringDamper(
                name=f"spline {s.gear}", markerNumbers=[ground_point, marker], stiffness=[0.0] * 3, damping=[0.0] * 3
            )
        )
        _attach(mbs, connector, _spline_law(asm.spline_params[s.gear]), "ObjectConnectorCartesianSpringDamper", keep)

    for s in t.shafts:
        mbs.AddObject(
            ObjectConnectorCoordinateSpringDamper(
                name=f"shaft {s.name}",
                markerNumbers=[rotation_marker[s.a], rotation_marker[s.b]],
                stiffness=s.stiffness,
                damping=s.damping,
            )
        )

    mbs.AddLoad(LoadCoordinate(markerNumber=rotation_marker[t.operating.input_body], load=t.operating.input_torque))
    mbs.AddLoad(LoadCoordinate(markerNumber=rotation_marker[t.operating.output_body], load=-asm.kin.output_torque))

    sensors = {}
    for kind in (exu.OutputVariableType.Coordinates, exu.OutputVariableType.Coordinates_t):
        sensors[kind] = {
            name: mbs.AddSensor(
                SensorNode(nodeNumber=n, storeInternal=True, writeToFile=False, outputVariableType=kind)
            )
            for name, n in node.items()
        }
    coordinates, velocities = sensors[exu.OutputVariableType.Coordinates], sensors[exu.OutputVariableType.Coordinates_t]
    mbs.Assemble()
    return ExudynModel(sc, mbs, asm, coordinates, velocities, node, keep)


def _sized_force_function(mbs, item, make_law, size: int):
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


def _attach(mbs, item, law, type_name: str, keep: list) -> None:
    """Compile a force law into a symbolic user function and give it to a connector."""
    symbolic = CreateSymbolicUserFunction(mbs, law, "springForceUserFunction", itemTypeName=type_name)
    keep.append(symbolic)
    mbs.SetObjectParameter(item, "springForceUserFunction", symbolic)
