"""Loaded tooth contact analysis (LTCA): the mesh stiffness of a gear pair
over one mesh cycle, following spec section 7 (Dong et al. 2021).

At each mesh position the potential contact lines of every tooth pair are cut
into slices across the face width, one contact point per slice and tooth
pair. For each point: the initial gap w (profile modification), the
compliance of both teeth (potential-energy bending, shear and compression,
Sainsot's gear-body term, `tooth_compliance`) and of the contact (Hertz).
Slices of one tooth are coupled by shear springs so that a load spreads over
about one tooth height across the face width (a uniform load is unaffected).
The contact problem

    F p + w = Z + d,   p >= 0, d >= 0, p . d = 0,   sum p = P

is solved exactly by an active-set method (F is symmetric positive definite,
so this LCP is the optimality condition of a strictly convex quadratic
program and its solution is unique). The approach Z gives the loaded
transmission error dphi = Z / r_b1 at 0.1, 0.5 and 0.9 of the nominal torque T,
fitted by dphi(T) = a + b T + c T^(2/3); the stiffness is the one the
multibody mesh law needs, which multiplies the tooth-normal deflection
(cos(beta_b) x transverse, beta_b the base helix angle, as ISO 6336-1
projects the transverse plane of action on the tooth normal):
k = T / (r_b1^2 cos^2(beta_b) dphi(T)). Its transverse counterpart, the
torsional stiffness over r_b1^2, is k cos^2(beta_b) = T / (r_b1^2 dphi(T)).

Loads, approaches and compliances are transverse (the axial component of a
helical tooth load is not followed into the tooth)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from fgmbs.model.transmission import Gear
from fgmbs.physics import involute as inv
from fgmbs.physics.face_gear import FaceGearGeometry, face_gear_geometry
from fgmbs.physics.tooth_compliance import beam_compliance, foundation_compliance, hertz_compliance

VERSION = 7  # bump when the results of this module change (invalidates cached curves)


@dataclass(frozen=True)
class LtcaSettings:
    positions: int = 64  # mesh positions over one cycle
    slices: int = 20  # across the face width
    tip_relief: float = 0.0  # linear tip relief at the tip of both teeth (face-gear pairs: the pinion) [m]
    tip_relief_length: float = 0.0  # along the line of action, from the tip inward [m]
    load_fractions: tuple[float, ...] = (0.1, 0.5, 0.9)  # of the nominal torque, spec section 7 step 3


@dataclass(frozen=True)
class PairStiffness:
    """LTCA result of one pair over one mesh cycle."""

    positions: np.ndarray  # mesh position [cycles], equally spaced in [0, 1)
    stiffness: np.ndarray  # k at the nominal torque, multiplying the normal deflection [N/m]
    a: np.ndarray  # fit of the loaded transmission error per position [rad]
    b: np.ndarray  # [rad / (N m)]
    c: np.ndarray  # [rad / (N m)^(2/3)]
    loads: np.ndarray  # driver torques of the load cases [N m]
    transmission_error: np.ndarray  # (positions, loads) loaded TE of the driver [rad]
    teeth_in_contact: np.ndarray  # tooth pairs carrying load at the largest load case, per position
    torque: float  # nominal driver torque [N m]
    contact_ratio: float  # mean number of tooth pairs in contact (eps_gamma of a cylindrical pair)
    profile_contact_ratio: float  # eps_alpha (face-gear pairs: mean over the face width)
    overlap_ratio: float  # eps_beta (face-gear pairs: the contact line's spread across the face in base pitches)
    settings: LtcaSettings
    # mesh position at which a driver flank passes the pitch point in the layout's reference plane: mid-face of a
    # cylindrical pair, the slice at the face-gear pitch radius m z / 2 (alpha_L = alpha_n) of a face-gear pair;
    # the multibody model adds it to the layout's mesh phase (fgmbs.physics.mesh_phasing) [cycles, in [0, 1)]
    pitch_position: float
    base_helix_angle: float  # beta_b [rad]; 0 for a face-gear pair
    face_width: float  # loaded face width b: common face of a cylindrical pair, engaged face of a face-gear pair [m]
    face_gear: FaceGearGeometry | None = None

    @property
    def transverse_stiffness(self) -> np.ndarray:
        """c_t = F_bt / delta_t = k cos^2(beta_b) per position [N/m]: the stiffness in
        the transverse plane of action, from F_bt = F_bn cos(beta_b) and
        delta_t = delta_n / cos(beta_b) (ISO 6336-1's plane for c' and c_gamma)."""
        return self.stiffness * np.cos(self.base_helix_angle) ** 2

    @property
    def c_gamma(self) -> float:
        """Mesh stiffness c_gamma = mean c_t / b [N/m^2] (ISO 6336-1: the cycle mean of
        the transverse stiffness per unit face width; 1 N/(mm um) = 1e9 N/m^2)."""
        return float(self.transverse_stiffness.mean() / self.face_width)

    def dphi(self, torque):
        """Fitted loaded transmission error at `torque` [N m] per position [rad]."""
        t = np.asarray(torque, float)
        return np.sign(t) * (self.a + self.b * np.abs(t) + self.c * np.abs(t) ** (2.0 / 3.0))


# ---------------------------------------------------------------- tooth models


class _InvoluteTooth:
    """Transverse tooth of a cylindrical gear, generated by the ISO 53 rack: flank table from the root
    circle to the tip."""

    def __init__(self, gear: Gear, youngs_modulus: float, poisson_ratio: float):
        self.gear = gear
        self.r = inv.radii(gear)
        flank = inv.generated_flank(gear)
        self.form_radius = flank.form_radius
        radius = np.linspace(self.r.root, self.r.tip, 400)
        psi = flank.half_angle_at(radius)
        x, y = radius * np.cos(psi), radius * np.sin(psi)
        self.s_table = x - x[0]
        self.y_table = y
        self.radius_table = radius
        dx, dy = np.gradient(x, radius), np.gradient(y, radius)
        self.alpha_table = np.arctan2(-dy, dx)  # load into the flank vs the normal to the centreline
        self.material = (youngs_modulus, poisson_ratio)

    def half_thickness(self, s):
        return np.interp(s, self.s_table, self.y_table)

    def compliance(self, radius, width):
        """Tooth compliance [m/N] for a transverse load at flank radius `radius` [m]."""
        s = np.interp(radius, self.radius_table, self.s_table)
        y = np.interp(radius, self.radius_table, self.y_table)
        alpha = np.interp(radius, self.radius_table, self.alpha_table)
        e, nu = self.material
        beam = beam_compliance(s, y, alpha, self.half_thickness, width, e, nu)
        body = foundation_compliance(s, y, alpha, 2 * self.y_table[0], self.r.root, self.r.bore, width, e, nu)
        return beam + body


def _face_tooth_compliance(geo: FaceGearGeometry, L, height, width, youngs_modulus, poisson_ratio):
    """Compliance [m/N] of the face-gear tooth at radius L [m] for a load at `height` [m] from the
    pinion axis: a straight-sided tooth of pressure angle alpha_L standing on the root plane. Its body term
    uses Sainsot's fit with the tooth's angular root half width seen from the face-gear axis."""
    L, height = np.broadcast_arrays(np.asarray(L, float), np.asarray(height, float))
    alpha = geo.pressure_angle(L)

    def half_thickness(s):
        return 0.5 * geo.thickness(L[..., None], geo.root_height - s)

    s_load = geo.root_height - height
    y_load = 0.5 * geo.thickness(L, height)
    beam = beam_compliance(s_load, y_load, alpha, half_thickness, width, youngs_modulus, poisson_ratio)
    root_thickness = geo.thickness(L, geo.root_height)
    body = foundation_compliance(
        s_load, y_load, alpha, root_thickness, L, L * inv.BORE, width, youngs_modulus, poisson_ratio
    )
    return beam + body


# ---------------------------------------------------------------- contact problem


def solve_contact(F: np.ndarray, w: np.ndarray, load: float) -> tuple[np.ndarray, float]:
    """Loads p >= 0 [N] and approach Z [m] of F p + w = Z + d, d >= 0, p d = 0,
    sum p = load, by an active-set method (exact for symmetric positive definite F)."""
    n = len(w)
    active = w <= w.min() + 1e-15  # start from the points that touch first
    for _ in range(4 * n + 10):
        idx = np.flatnonzero(active)
        m = len(idx)
        A = np.zeros((m + 1, m + 1))
        A[:m, :m] = F[np.ix_(idx, idx)]
        A[:m, m] = -1.0
        A[m, :m] = 1.0
        rhs = np.concatenate([-w[idx], [load]])
        sol = np.linalg.solve(A, rhs)
        p_a, Z = sol[:m], sol[m]
        if p_a.min() < 0:
            active[idx[np.argmin(p_a)]] = False
            continue
        p = np.zeros(n)
        p[idx] = p_a
        d = F @ p + w - Z
        d[idx] = 0.0
        worst = np.argmin(d)
        if d[worst] < -1e-12 * max(1.0, abs(Z)):
            active[worst] = True
            continue
        return p, float(Z)
    raise RuntimeError("the contact problem did not converge")


def _coupled_compliance(compliance: np.ndarray, slices: np.ndarray, coupling: float) -> np.ndarray:
    """Compliance matrix [m/N] of one tooth's loaded slices: each slice a spring
    1/c, neighbouring slices tied by springs coupling^2 times their mean."""
    k = 1.0 / compliance
    K = np.diag(k)
    for i in range(len(slices) - 1):
        if slices[i + 1] == slices[i] + 1:
            kc = coupling**2 * 0.5 * (k[i] + k[i + 1])
            K[i, i] += kc
            K[i + 1, i + 1] += kc
            K[i, i + 1] -= kc
            K[i + 1, i] -= kc
    return np.linalg.inv(K)


@dataclass(frozen=True)
class _Points:
    """The potential contact points of one mesh position."""

    tooth: np.ndarray  # tooth-pair index
    slice: np.ndarray  # slice index across the face width
    c1: np.ndarray  # driver tooth compliance [m/N]
    c2: np.ndarray  # driven tooth compliance [m/N]
    gap: np.ndarray  # initial gap [m]
    share: np.ndarray  # part of the slice's contact-line segment inside the zone of contact (0, 1]


def _matrix(points: _Points, hertz: float, coupling: float) -> np.ndarray:
    """Compliance matrix [m/N]: per tooth pair both teeth's coupled slices and
    the contact, each slice as wide as its share of the contact line."""
    n = len(points.tooth)
    F = np.zeros((n, n))
    for k in np.unique(points.tooth):
        idx = np.flatnonzero(points.tooth == k)
        share = points.share[idx]
        block = _coupled_compliance(points.c1[idx] / share, points.slice[idx], coupling)
        block += _coupled_compliance(points.c2[idx] / share, points.slice[idx], coupling)
        F[np.ix_(idx, idx)] = block + np.diag(hertz / share)
    return F


def _share(centre, half_spread, low, high):
    """Part of the segment centre +- half_spread inside [low, high] (a point: 0 or 1)."""
    if np.all(half_spread == 0):
        return ((centre >= low) & (centre <= high)).astype(float)
    inside = np.minimum(centre + half_spread, high) - np.maximum(centre - half_spread, low)
    return np.clip(inside / (2 * half_spread), 0.0, 1.0)


def _relief(u, u_tip, amount, length):
    """Linear tip relief [m] at roll distance u from the base tangency point."""
    if amount <= 0 or length <= 0:
        return np.zeros_like(u)
    return amount * np.clip((u - (u_tip - length)) / length, 0.0, None)


# ---------------------------------------------------------------- pairs


def _material(gear: Gear) -> tuple[float, float]:
    return gear.youngs_modulus, gear.poisson_ratio


def _check_form(tooth: _InvoluteTooth, lowest_contact: float) -> None:
    """Raise ValueError where the mating tip would touch below the involute (interference)."""
    gear, form = tooth.gear, tooth.form_radius
    if lowest_contact < form - 1e-6:
        raise ValueError(
            f"the mating tip reaches '{gear.name}' at radius {lowest_contact * 1e3:.3f} mm, below its involute (form "
            f"radius {form * 1e3:.3f} mm, {gear.teeth} teeth cut by the standard rack): interference; give the gear "
            "more teeth"
        )


def _cylindrical_points(driver: Gear, driven: Gear, settings: LtcaSettings):
    path = inv.path_of_contact(driver, driven)
    r1, r2 = inv.radii(driver), inv.radii(driven)
    t1, t2 = _InvoluteTooth(driver, *_material(driver)), _InvoluteTooth(driven, *_material(driven))
    n = settings.slices
    width = path.face_width / n
    y = (np.arange(n) + 0.5) * width
    length = path.end - path.start
    t1t2 = (r1.pitch + r2.pitch) * np.sin(inv.transverse_pressure_angle(driver))
    shift = y * np.tan(path.base_helix_angle)  # helical contact lines cross the plane of action at beta_b
    teeth = np.arange(
        -int(np.ceil((shift[-1] + length) / path.base_pitch)) - 1, int(np.ceil(length / path.base_pitch)) + 2
    )
    u1_tip, u2_tip = np.sqrt(r1.tip**2 - r1.base**2), np.sqrt(r2.tip**2 - r2.base**2)
    _check_form(t1, np.hypot(r1.base, path.start))
    _check_form(t2, np.hypot(r2.base, t1t2 - path.end))

    half_spread = 0.5 * width * np.tan(path.base_helix_angle)

    def points(s):
        xi = (s + teeth[:, None]) * path.base_pitch + shift[None, :]
        share = _share(xi, half_spread, 0.0, length)
        k, j = np.nonzero(share > 1e-3)
        xi_k = np.clip(xi[k, j], 0.0, length)  # a partly covered slice carries its load at the zone's edge
        u1 = path.start + xi_k
        u2 = t1t2 - u1
        gap = _relief(u1, u1_tip, settings.tip_relief, settings.tip_relief_length) + _relief(
            u2, u2_tip, settings.tip_relief, settings.tip_relief_length
        )
        c1 = t1.compliance(np.hypot(r1.base, u1), width)
        c2 = t2.compliance(np.hypot(r2.base, u2), width)
        return _Points(k, j, c1, c2, gap, share[k, j])

    hertz = hertz_compliance(width / np.cos(path.base_helix_angle), _material(driver), _material(driven))
    # the pitch point lies T1P = r_b1 tan(alpha_t) from T1; at mid-face (y = b/2) a contact line reaches it when
    # (s + k) p_b + (b/2) tan(beta_b) = T1P - T1A
    pitch_xi = r1.base * np.tan(inv.transverse_pressure_angle(driver)) - path.start
    pitch_position = (pitch_xi - 0.5 * path.face_width * np.tan(path.base_helix_angle)) / path.base_pitch
    info = {
        "profile_contact_ratio": path.contact_ratio,
        "overlap_ratio": path.overlap_ratio,
        "contact_ratio": path.total_contact_ratio,
        "face_gear": None,
        "pitch_position": float(pitch_position % 1.0),
    }
    return points, hertz, r1.base, width, info


def _face_points(pinion: Gear, face: Gear, settings: LtcaSettings):
    geo = face_gear_geometry(pinion, face)
    r1 = inv.radii(pinion)
    tooth = _InvoluteTooth(pinion, *_material(pinion))
    n = settings.slices
    width = (geo.contact_outer - geo.contact_inner) / n
    L = geo.contact_inner + (np.arange(n) + 0.5) * width
    alpha = geo.pressure_angle(L)
    u_start = np.maximum((geo.tip_height - r1.base * np.cos(alpha)) / np.sin(alpha), 0.0)
    u_end = np.sqrt(r1.tip**2 - r1.base**2)
    _check_form(tooth, np.hypot(r1.base, u_start.min()))
    p_b = 2 * np.pi * r1.base / pinion.teeth
    shift = r1.base * (alpha - alpha[0])  # the contact line runs across the pinion flank as alpha_L grows
    teeth = np.arange(-int(np.ceil((u_end + shift[-1]) / p_b)) - 1, int(np.ceil(u_end / p_b)) + 2)

    half_spread = 0.5 * r1.base * np.gradient(alpha) if n > 1 else np.zeros(1)

    def points(s):
        u = u_start[0] + (s + teeth[:, None]) * p_b + shift[None, :]
        share = _share(u, half_spread[None, :], u_start[None, :], u_end)
        k, j = np.nonzero(share > 1e-3)
        uk = np.clip(u[k, j], u_start[j], u_end)
        height = r1.base * np.cos(alpha[j]) + uk * np.sin(alpha[j])
        gap = _relief(uk, u_end, settings.tip_relief, settings.tip_relief_length)
        c1 = tooth.compliance(np.hypot(r1.base, uk), width)
        c2 = _face_tooth_compliance(geo, L[j], height, width, *_material(face))
        return _Points(k, j, c1, c2, gap, share[k, j])

    per_slice = (u_end - u_start) / p_b
    # at the face-gear pitch radius (alpha_L = alpha_n) the contact passes the pinion's pitch circle,
    # u = r_b tan(alpha_L), when u_start[0] + (s + k) p_b + r_b (alpha_L - alpha[0]) reaches it
    alpha_p = float(geo.pressure_angle(geo.pitch_radius))
    pitch_position = (r1.base * np.tan(alpha_p) - u_start[0] - r1.base * (alpha_p - alpha[0])) / p_b
    info = {
        "profile_contact_ratio": float(per_slice.mean()),
        "overlap_ratio": float(shift[-1] / p_b),
        "contact_ratio": None,  # counted from the contact below
        "face_gear": geo,
        "pitch_position": float(pitch_position % 1.0),
    }
    return points, hertz_compliance(width, _material(pinion), _material(face)), r1.base, width, info


def pair_stiffness(
    driver: Gear, driven: Gear, normal_force: float, settings: LtcaSettings = LtcaSettings()
) -> PairStiffness:
    """LTCA of one pair at the nominal tooth-normal mesh force F_bn [N] (the
    multibody model's convention: transverse force F_bt = F_bn cos(beta_b),
    ISO 6336-1)."""
    if driven.kind == "face" or driver.kind == "face":
        pinion, face = (driver, driven) if driven.kind == "face" else (driven, driver)
        points, hertz, r_b, width, info = _face_points(pinion, face, settings)
        beta_b = 0.0
    else:
        points, hertz, r_b, width, info = _cylindrical_points(driver, driven, settings)
        beta_b = inv.base_helix_angle(driver)
    cos_beta_b = float(np.cos(beta_b))
    face_width = settings.slices * width  # the slices cover the loaded face
    # neighbouring slices tied so that a load spreads over about one tooth height across the face
    coupling = (inv.DEDENDUM + inv.ADDENDUM) * driver.module / width
    transverse_load = normal_force * cos_beta_b
    torque = transverse_load * r_b
    loads = np.array(settings.load_fractions) * torque
    positions = np.arange(settings.positions) / settings.positions
    te = np.zeros((settings.positions, len(loads)))
    in_contact = np.zeros(settings.positions, int)
    geometric_contact = np.zeros(settings.positions)
    for i, s in enumerate(positions):
        pts = points(s)
        F = _matrix(pts, hertz, coupling)
        for j, torque_j in enumerate(loads):
            p, Z = solve_contact(F, pts.gap, torque_j / r_b)
            te[i, j] = Z / r_b
        in_contact[i] = len(np.unique(pts.tooth[p > 0]))
        geometric_contact[i] = len(np.unique(pts.tooth))
    # dphi = a + b T + c T^(2/3) through the three points (least squares for more), in T / T_nominal for conditioning
    x = loads / torque
    basis = np.column_stack([np.ones_like(x), x, x ** (2.0 / 3.0)])
    coef = np.linalg.lstsq(basis, te.T, rcond=None)[0]
    a, b, c = coef[0], coef[1] / torque, coef[2] / torque ** (2.0 / 3.0)
    dphi_nominal = a + b * torque + c * torque ** (2.0 / 3.0)
    stiffness = torque / (r_b**2 * cos_beta_b**2 * dphi_nominal)
    contact_ratio = info["contact_ratio"] if info["contact_ratio"] is not None else float(geometric_contact.mean())
    return PairStiffness(
        positions=positions,
        stiffness=stiffness,
        a=a,
        b=b,
        c=c,
        loads=loads,
        transmission_error=te,
        teeth_in_contact=in_contact,
        torque=float(torque),
        contact_ratio=float(contact_ratio),
        profile_contact_ratio=float(info["profile_contact_ratio"]),
        overlap_ratio=float(info["overlap_ratio"]),
        settings=settings,
        pitch_position=info["pitch_position"],
        base_helix_angle=beta_b,
        face_width=face_width,
        face_gear=info["face_gear"],
    )
