"""A purely torsional inertia (a prime mover, a load), the table [[rotor]]:
a body with one coordinate, its rotation [rad], positive in its nominal sense
of rotation. It takes part in the linearised system through its inertia only
(the mass matrix); its coordinate is in the results' `q`."""

from __future__ import annotations

from dataclasses import dataclass

from fgmbs.elements.kind import ElementKind
from fgmbs.model.schema import POSITIVE, Key


@dataclass(frozen=True)
class Rotor:
    name: str
    inertia: float  # [kg m^2]
    table = "rotor"

    def build(self, mbs, q0: float, v0: float) -> int:
        """Its Exudyn node (a 1D coordinate with the inertia as its mass) at rotation q0 [rad] and speed v0 [rad/s]."""
        from exudyn.itemInterface import Node1D, ObjectMass1D

        node = mbs.AddNode(Node1D(referenceCoordinates=[0.0], initialCoordinates=[q0], initialVelocities=[v0]))
        mbs.AddObject(ObjectMass1D(nodeNumber=node, mass=self.inertia))
        return node


KIND = ElementKind(
    table="rotor",
    doc="a purely torsional inertia (prime mover, load)",
    schema={
        "name": Key("str", doc="body name, unique among gears and rotors"),
        "inertia_kg_m2": Key(
            "float", 1.0, check=POSITIVE, expect="a positive moment of inertia", doc="torsional inertia"
        ),
    },
    make=lambda d: Rotor(d["name"], d["inertia"]),
)
