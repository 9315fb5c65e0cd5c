"""Layout geometry and kinematics: pitch points, lines of action, base-circle
levers, nominal speeds and the nominal torque flow of a transmission.

Every rotation coordinate is counted positive in the body's nominal direction
of rotation, so base-circle levers and nominal speeds are positive."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from fgmbs.model.transmission import Gear, ModelError, Transmission
from fgmbs.physics.involute import base_helix_angle, transverse_pressure_angle


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v)


def _perp(v: np.ndarray, axis: np.ndarray) -> np.ndarray:
    """Component of v perpendicular to a unit axis."""
    return v - (v @ axis) * axis


def _face_pair(a: Gear, b: Gear) -> tuple[Gear, Gear] | None:
    """(pinion, face gear) if the pair is a face-gear pair."""
    if a.kind == "face":
        return b, a
    if b.kind == "face":
        return a, b
    return None


def check_mesh_geometry(a: Gear, b: Gear, tolerance: float) -> str | None:
    """Why two gears cannot mesh at their layout positions, or None.

    Cylindrical pairs: parallel axes, equal module, pressure and helix angle,
    centre distance = r_a + r_b, overlapping face widths. Face-gear pairs:
    a spur pinion whose axis crosses the face-gear axis at right angles, its
    centre at the face-gear pitch radius and one pinion pitch radius off the
    face-gear pitch plane."""
    for key in ("module", "pressure_angle"):
        if not np.isclose(getattr(a, key), getattr(b, key)):
            return f"'{a.name}' and '{b.name}' have different {key.replace('_', ' ')}s; meshing gears need equal ones"
    face = _face_pair(a, b)
    if face:
        pinion, wheel = face
        if pinion.kind != "spur":
            return f"the face gear '{wheel.name}' must mesh a spur pinion, '{pinion.name}' is {pinion.kind}"
        if abs(pinion.axis @ wheel.axis) > 1e-9:
            return f"the axes of '{pinion.name}' and '{wheel.name}' must cross at right angles"
        d = pinion.centre - wheel.centre
        radial = np.linalg.norm(_perp(d, wheel.axis))
        axial = abs(d @ wheel.axis)
        if abs(radial - wheel.pitch_radius) > tolerance or abs(axial - pinion.pitch_radius) > tolerance:
            return (
                f"pinion '{pinion.name}' sits {radial * 1e3:.3f} mm from the axis of '{wheel.name}' and "
                f"{axial * 1e3:.3f} mm off its pitch plane; expected {wheel.pitch_radius * 1e3:.3f} mm and "
                f"{pinion.pitch_radius * 1e3:.3f} mm (the two pitch radii)"
            )
        return None
    if a.kind != b.kind or not np.isclose(a.helix_angle, b.helix_angle):
        return f"'{a.name}' ({a.kind}) and '{b.name}' ({b.kind}) need the same kind and helix angle to mesh"
    if abs(abs(a.axis @ b.axis) - 1) > 1e-9:
        return f"'{a.name}' and '{b.name}' are cylindrical gears with axes that are not parallel"
    d = b.centre - a.centre
    distance = np.linalg.norm(_perp(d, a.axis))
    expected = a.pitch_radius + b.pitch_radius
    if abs(distance - expected) > tolerance:
        return (
            f"centre distance of '{a.name}' and '{b.name}' is {distance * 1e3:.3f} mm but their pitch radii add "
            f"up to {expected * 1e3:.3f} mm; move a centre (centre_mm) or correct the gear data"
        )
    if abs(d @ a.axis) >= (a.face_width + b.face_width) / 2:
        return f"the face widths of '{a.name}' and '{b.name}' do not overlap along the axis"
    return None


def mated_centre(mate: Gear, gear: Gear, angle: float) -> np.ndarray:
    """Centre of a cylindrical `gear` in external mesh with the cylindrical
    `mate` (a model's `mates = [mate, angle_deg]`) [m]: at the centre distance
    r_mate + r_gear from the mate's centre, in the mate's transverse plane
    (same axial position), along cos(angle) l1 + sin(angle) l2, where l1, l2
    are the mate's lateral axes (a cylindrical gear's are both perpendicular to
    its axis): angle 0 along the first, 90 degrees along the second."""
    l1, l2 = mate.lateral_axes
    return mate.centre + (mate.pitch_radius + gear.pitch_radius) * (np.cos(angle) * l1 + np.sin(angle) * l2)


HAND = {"right": 1.0, "left": -1.0}  # helix hand -> sign: a right-hand tooth line turns like a right-hand screw


def check_helix_hands(a: Gear, b: Gear) -> str | None:
    """Why the helix hands of a meshing pair are wrong, or None. A helical gear
    states its hand, a spur or face gear has none, and the two gears of an
    external helical pair (every cylindrical pair of fgmbs is external) have
    opposite hands: only then are their tooth lines parallel where they touch
    (ISO 21771). The hand sets the direction of a gear's thrust."""
    for g in (a, b):
        if g.kind == "helical" and g.helix_hand is None:
            return f'the helical gear \'{g.name}\' has no helix_hand; give it helix_hand = "left" or "right"'
        if g.kind != "helical" and g.helix_hand is not None:
            return f"'{g.name}' is a {g.kind} gear and has no helix; remove its helix_hand"
    if a.kind == "helical" and a.helix_hand == b.helix_hand:
        other = "left" if a.helix_hand == "right" else "right"
        return (
            f"'{a.name}' and '{b.name}' are both {a.helix_hand}-hand, but the gears of an external pair need "
            f'opposite hands; set helix_hand = "{other}" on one of them'
        )
    return None


def pitch_point(a: Gear, b: Gear) -> np.ndarray:
    """World position of the pitch point of a pair [m]."""
    face = _face_pair(a, b)
    if face:
        pinion, wheel = face
        toward = _unit(((wheel.centre - pinion.centre) @ wheel.axis) * wheel.axis)
        return pinion.centre + pinion.pitch_radius * toward
    return a.centre + a.pitch_radius * _unit(_perp(b.centre - a.centre, a.axis))


def line_of_action(driver: Gear, driven: Gear, driver_spin: np.ndarray, p: np.ndarray, alpha: float) -> np.ndarray:
    """Unit normal of the loaded flanks at the pitch point p, the direction of
    the force on the driven gear: the driver's pitch-point velocity tilted by
    the transverse pressure angle so that it pushes the driven gear away from
    the driver (along the driver's radius at p, or against the pinion's radius
    where a face gear drives)."""
    tangent = _unit(np.cross(driver_spin, p - driver.centre))
    if driver.kind == "face":
        radial = -_unit(_perp(p - driven.centre, driven.axis))
    else:
        radial = _unit(_perp(p - driver.centre, driver.axis))
    return np.cos(alpha) * tangent + np.sin(alpha) * radial


@dataclass(frozen=True)
class MeshKinematics:
    """Kinematics of one mesh at the layout position."""

    name: str
    driver: str
    driven: str
    contact_point: np.ndarray  # pitch point [m]
    normal: np.ndarray  # world unit vector of the transverse line of action; force on the driven gear is +F n
    plane_direction: np.ndarray  # the same direction in the gears' lateral coordinates (2,)
    lever_driver: float  # transverse base radius of the driver [m]
    lever_driven: float  # transverse base radius of the driven gear [m]
    base_helix_angle: float  # beta_b [rad]; 0 for spur and face-gear pairs
    pressure_angle: float  # transverse [rad]
    mesh_frequency: float  # [Hz]
    # world unit vector along the gears' axes: the direction of the axial part of the tooth-normal force on the
    # driven gear (on the driver: the opposite); zero without a helix
    axial: np.ndarray

    @property
    def cos_beta_b(self) -> float:
        """cos(beta_b), the projection between the transverse plane of action and
        the tooth normal, which leans beta_b out of it (ISO 6336-1, ISO 21771):
        normal displacement = cos(beta_b) x transverse displacement along the
        line of action, transverse force F_bt = cos(beta_b) x normal force F_bn."""
        return float(np.cos(self.base_helix_angle))

    @property
    def direction_angle(self) -> float:
        """Angle of the line of action in the lateral coordinates, alpha_ij [rad]."""
        return float(np.arctan2(self.plane_direction[1], self.plane_direction[0]))


@dataclass(frozen=True)
class Kinematics:
    """Nominal motion of a transmission."""

    spin: dict[str, np.ndarray]  # gear -> unit vector of its nominal angular velocity
    speed: dict[str, float]  # body -> nominal speed [rad/s] (positive)
    meshes: dict[str, MeshKinematics]
    nominal_torque: dict[str, float]  # body -> torque it passes on [N m]
    nominal_force: dict[str, float]  # mesh -> nominal tooth-normal mesh force F_bn [N]
    output_torque: float  # torque that balances the input at the output body [N m]


def gear_frame(gear: Gear, spin: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Orthonormal frame (e1, e2) of the plane perpendicular to a gear's axis,
    with e1 x e2 = spin (the unit vector of its nominal angular velocity), so
    that angles counted from e1 towards e2 grow in the gear's sense of
    rotation. e1 is the gear's first lateral axis projected onto that plane,
    or its second lateral axis if the first lies along the gear axis (a face
    gear whose lateral coordinates hold its own axis)."""
    first, second = gear.lateral_axes  # two different world axes: at most one lies along the gear axis
    e1 = _perp(first, gear.axis)
    e1 = _unit(e1 if np.linalg.norm(e1) > 1e-9 else _perp(second, gear.axis))
    return e1, np.cross(spin, e1)


def kinematics(t: Transmission) -> Kinematics:
    """Spin directions, speeds, lines of action and the nominal torque flow,
    derived from the layout alone."""
    spin: dict[str, np.ndarray] = {}
    speed = {t.operating.input_body: t.operating.input_speed}
    # rotation directions and speeds spread from the input through shafts and meshes
    pending = True
    while pending:
        pending = False
        for s in t.shafts:
            for x, y in ((s.a, s.b), (s.b, s.a)):
                if x in speed and y not in speed:
                    speed[y] = speed[x]
                    pending = True
                if x in spin and y in t.gears and y not in spin:
                    spin[y] = spin[x]  # coaxial: a shaft turns both ends alike
                    pending = True
        for m in t.meshes.values():
            gi, gj = t.gears[m.driver], t.gears[m.driven]
            for g in (gi, gj):
                if g.name in speed and g.name not in spin:
                    spin[g.name] = g.axis.copy()  # the first gear of a chain sets the sense
                    pending = True
            p = pitch_point(gi, gj)
            for x, y in ((gi, gj), (gj, gi)):
                if x.name in spin and y.name not in spin:
                    v = np.cross(spin[x.name], p - x.centre)
                    sense = np.sign(np.cross(y.axis, p - y.centre) @ v)
                    spin[y.name] = sense * y.axis
                    pending = True
                if x.name in speed and y.name not in speed:
                    speed[y.name] = speed[x.name] * x.pitch_radius / y.pitch_radius
                    pending = True
    meshes = {}
    for m in t.meshes.values():
        gi, gj = t.gears[m.driver], t.gears[m.driven]
        p = pitch_point(gi, gj)
        alpha = transverse_pressure_angle(gi if gi.kind != "face" else gj)
        n = line_of_action(gi, gj, spin[gi.name], p, alpha)
        w_i, w_j = gi.lateral_axes @ n, gj.lateral_axes @ n
        if not (np.isclose(np.linalg.norm(w_i), 1.0) and np.allclose(w_i, w_j)):
            raise ModelError(
                f"{t.source}: [[mesh]] '{m.name}': its line of action {np.round(n, 4).tolist()} does not lie "
                f"in the lateral coordinates of both '{gi.name}' {list(gi.lateral_dofs)} and '{gj.name}' "
                f"{list(gj.lateral_dofs)}; choose lateral_dofs that span it"
            )
        lever_i = float(n @ np.cross(spin[gi.name], p - gi.centre))
        lever_j = float(n @ np.cross(spin[gj.name], p - gj.centre))
        beta_b = base_helix_angle(gi if gi.kind != "face" else gj)
        # the force turns the driven gear forwards, along t = spin x radius; a right-hand tooth line runs along
        # sin(beta_b) t + cos(beta_b) spin, so the flank normal with a forward transverse part, cos(beta_b) t -
        # sin(beta_b) spin, pushes the gear against its spin (a left-hand one: along it)
        axial = -HAND[gj.helix_hand] * spin[gj.name] if gj.kind == "helical" else np.zeros(3)
        meshes[m.name] = MeshKinematics(
            m.name,
            m.driver,
            m.driven,
            p,
            n,
            w_i,
            lever_i,
            lever_j,
            beta_b,
            alpha,
            speed[gi.name] * gi.teeth / (2 * np.pi),
            axial,
        )
    torque, force = _torque_flow(t, meshes)
    if t.operating.output_body not in torque:
        raise ModelError(
            f"{t.source}: [operating] key 'output_body': no power reaches '{t.operating.output_body}' "
            f"from '{t.operating.input_body}'; check driver and driven of the [[mesh]] tables along the path"
        )
    return Kinematics(spin, speed, meshes, torque, force, torque[t.operating.output_body])


def _torque_flow(t: Transmission, meshes: dict[str, MeshKinematics]) -> tuple[dict, dict]:
    """Nominal torques [N m] and normal mesh forces [N] when every split divides
    power equally: a torque passes through a shaft whole and divides equally
    among the meshes its body drives; a body driven by several meshes adds up
    their torques. A mesh's share T of its driver's torque is the transverse
    force F_bt = T / r_b1 along the line of action and the tooth-normal force
    F_bn = F_bt / cos(beta_b) (ISO 6336-1 with ISO 21771's base helix angle)."""
    feeders = {b: [m for m in t.meshes.values() if m.driven == b] for b in t.bodies}
    torque = {t.operating.input_body: t.operating.input_torque}
    force: dict[str, float] = {}
    finished: set[str] = set()
    progress = True
    while progress:
        progress = False
        for body in [b for b in torque if b not in finished]:
            finished.add(body)
            progress = True
            driven = [m for m in t.meshes.values() if m.driver == body]
            for m in driven:
                k = meshes[m.name]
                force[m.name] = torque[body] / (len(driven) * k.lever_driver * k.cos_beta_b)
            for s in t.shafts:
                other = s.b if s.a == body else s.a if s.b == body else None
                if other is not None and other not in torque:
                    torque[other] = torque[body]
        for body in t.bodies:
            if body not in torque and feeders[body] and all(m.name in force for m in feeders[body]):
                torque[body] = sum(
                    force[m.name] * meshes[m.name].cos_beta_b * meshes[m.name].lever_driven for m in feeders[body]
                )
                progress = True
    return torque, force
