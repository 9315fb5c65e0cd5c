"""Torsional coupling with circumferential play (a splined or keyed joint
with backlash), the table [[backlash_coupling]]: T = k f(twist, b) + c
twist rate, f the dead zone of the half backlash b (the law of
fgmbs.physics.force_laws.bearing_force, turned about the axis)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from fgmbs import units
from fgmbs.elements import shaft
from fgmbs.elements.coupling import Coupling
from fgmbs.elements.kind import ElementKind
from fgmbs.model.schema import NONNEG, Key
from fgmbs.physics.force_laws import NumpyOps, bearing_force


@dataclass(frozen=True)
class BacklashCoupling(Coupling):
    name: str
    a: str
    b: str  # a body, or GROUND
    stiffness: float  # engaged torsional stiffness k [N m/rad]
    damping: float  # [N m s/rad]
    backlash: float  # half the circumferential play b [rad]
    table = "backlash_coupling"

    def torque(self, twist, rate, ops=NumpyOps):
        return bearing_force(twist, rate, self.stiffness, self.damping, self.backlash, ops)

    def tangent(self, twist):
        """The engaged stiffness: the coupling is linearised as it runs, loaded."""
        return self.stiffness, self.damping

    def static_offset(self, twist):
        """k b sign(twist): the play taken up on the side the coupling is loaded."""
        return self.stiffness * self.backlash * float(np.sign(twist))


KIND = ElementKind(
    table="backlash_coupling",
    doc="torsional coupling with circumferential play (a splined or keyed joint): a shaft with a dead zone",
    schema={  # a shaft's keys (its stiffness the engaged one) and the play
        **shaft.KIND.schema,
        "backlash_deg": Key("float", units.DEG, check=NONNEG, expect="a backlash >= 0", doc="half the play"),
    },
    make=lambda d: BacklashCoupling(d["name"], d["a"], d["b"], d["stiffness"], d["damping"], d["backlash"]),
)
