"""The transmission as a lumped system: degrees of freedom, how every element
sees them, the linearised M, C, K, the static state under load, and the forces
of every element from a state (shared by post-processing and the scipy
reference).

Degrees of freedom: per gear (a, b, phi) with a, b its lateral coordinates
[m] and phi its rotation [rad], positive in its nominal direction of rotation;
per rotor one rotation [rad]."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from fgmbs.model.transmission import Spline, Transmission
from fgmbs.physics import force_laws
from fgmbs.physics.errors import ErrorExcitation, mesh_error
from fgmbs.physics.kinematics import Kinematics, kinematics
from fgmbs.physics.mesh_phasing import mesh_phasing
from fgmbs.physics.stiffness_curve import periodic_interp


def spline_parameters(spline: Spline, kin: Kinematics) -> force_laws.SplineLaw:
    """The spline law of a floating pinion (force_laws.spline_support).

    F_N = nominal pinion torque / spline pitch radius is the normal force on
    the spline teeth and tau_0 F_N the friction limit; the shaft bends
    elastically about the stick point up to S1 = tau_0 F_N / k_w, where the
    bending force reaches that limit (decision, spec section 3)."""
    normal_force = kin.nominal_torque[spline.gear] / spline.spline_radius
    friction = spline.friction_coefficient * normal_force
    return force_laws.SplineLaw(
        spline.stiffness,
        spline.damping[0],
        spline.damping[1],
        friction / spline.stiffness,
        spline.clearance,
        friction,
        spline.friction_damping,
        spline.transition,
    )


@dataclass
class Assembly:
    """Index maps and coefficient vectors of every element."""

    transmission: Transmission
    kin: Kinematics
    dof_names: list[str]
    start: dict[str, int]  # body -> index of its first coordinate
    mass: np.ndarray  # diagonal of M [kg or kg m^2]
    mesh_vector: dict[str, np.ndarray]  # transverse mesh deflection = vector . q
    mesh_error: dict[str, ErrorExcitation]
    spline_params: dict[str, force_laws.SplineLaw]  # floating pinion -> its law; slip state in this order
    load: np.ndarray  # constant generalised load: input and balancing output torque [N m]

    def __post_init__(self):
        # every mesh at once: tooth-normal deflection = cos(beta_b) x transverse = q @ mesh_matrix.T + error, in
        # mesh order (ISO 6336-1's projection, MeshKinematics.cos_beta_b)
        t, kin = self.transmission, self.kin
        self.mesh_names = list(t.meshes)
        self.mesh_matrix = np.array([self.mesh_vector[n] * kin.meshes[n].cos_beta_b for n in self.mesh_names])
        errors = [self.mesh_error[n] for n in self.mesh_names]
        self._error = tuple(
            np.array([getattr(e, key) for e in errors]) for key in ("constant", "amplitude", "omega", "phase")
        )
        self._mesh_law = tuple(
            np.array([getattr(t.meshes[n], key) for n in self.mesh_names]) for key in ("damping", "backlash")
        )
        # the layout's clocking of the gears; a mesh's stiffness_phase from the model file wins over the derived one
        self.phasing = mesh_phasing(t, kin)
        self.mesh_phase = self.phasing.curve_phase  # mesh -> phase of its stiffness curve [cycles]
        self._mesh_cycle = (
            np.array([kin.meshes[n].mesh_frequency for n in self.mesh_names]),
            np.array([self.mesh_phase[n] for n in self.mesh_names]),
        )
        self.bearing_index = np.array([self.start[b.gear] + j for b in t.bearings for j in range(2)], dtype=int)
        self._bearing_law = tuple(
            np.array([getattr(b, key)[j] if key != "clearance" else b.clearance for b in t.bearings for j in range(2)])
            for key in ("stiffness", "damping", "clearance")
        )
        self._shaft_damping, self._shaft_stiffness = self._shaft_matrices()

    @property
    def n(self) -> int:
        return len(self.dof_names)

    @property
    def slip_size(self) -> int:
        """Length of the first-order state: the slip (x, y) of every floating spline [m]."""
        return 2 * len(self.spline_params)

    def initial_slip(self, q: np.ndarray) -> np.ndarray:
        """Slip of every spline at the start: the pinion sticks where it starts,
        its shaft bent by at most the elastic range S1 (return mapping of the
        elasto-plastic law) [m]."""
        p = np.zeros(self.slip_size)
        for k, (gear, law) in enumerate(self.spline_params.items()):
            u = q[self.start[gear] : self.start[gear] + 2]
            r = np.hypot(*u)
            if r > law.stick_limit:
                p[2 * k : 2 * k + 2] = u * (1.0 - law.stick_limit / r)
        return p

    def rotation(self, body: str) -> int:
        """Index of a body's rotation coordinate."""
        return self.start[body] + (2 if body in self.transmission.gears else 0)

    # ---------------------------------------------------------- element forces

    def mesh_states(self, t, q, v):
        """Normal deflection [m], its rate [m/s] and stiffness [N/m] of every
        mesh (last axis, in mesh order); q, v are (..., n), t matches their
        leading shape."""
        constant, amplitude, omega, phase = self._error
        t = np.asarray(t, dtype=float)[..., None]
        angle = omega * t[..., None] + phase
        x = q @ self.mesh_matrix.T + constant + np.sum(amplitude * np.cos(angle), axis=-1)
        x_dot = v @ self.mesh_matrix.T - np.sum(amplitude * omega * np.sin(angle), axis=-1)
        cycles = self._mesh_cycle[0] * t + self._mesh_cycle[1]
        stiffness = np.stack(
            [
                periodic_interp(self.transmission.meshes[n].stiffness.values, cycles[..., j])
                for j, n in enumerate(self.mesh_names)
            ],
            axis=-1,
        )
        return x, x_dot, stiffness

    def mesh_forces(self, t, q, v):
        """Normal force of every mesh [N] (last axis, in mesh order)."""
        x, x_dot, stiffness = self.mesh_states(t, q, v)
        return force_laws.mesh_force(x, x_dot, stiffness, *self._mesh_law)

    def bearing_forces(self, q, v):
        """Bearing reactions along every supported coordinate [N] (last axis, in bearing_index order)."""
        i = self.bearing_index
        return force_laws.bearing_force(q[..., i], v[..., i], *self._bearing_law)

    def spline_forces(self, gear: str, q, v, slip):
        """Support force on a floating pinion (Fa, Fb) [N] and the rate of its
        slip [m/s], from the state and the slip of every spline (last axis)."""
        i, k = self.start[gear], 2 * list(self.spline_params).index(gear)
        return force_laws.spline_support(
            q[..., i], q[..., i + 1], v[..., i], v[..., i + 1], slip[..., k], slip[..., k + 1], self.spline_params[gear]
        )

    def shaft_torque(self, index: int, q, v):
        """Torque shaft `index` carries from end a to end b [N m]."""
        s = self.transmission.shafts[index]
        ia, ib = self.rotation(s.a), self.rotation(s.b)
        return s.stiffness * (q[..., ia] - q[..., ib]) + s.damping * (v[..., ia] - v[..., ib])

    def generalised_force(self, t: float, q: np.ndarray, v: np.ndarray, slip: np.ndarray):
        """Sum of all element forces and loads on the coordinates, and the slip
        rate of every spline (1-D state)."""
        f = self.load - self.mesh_forces(t, q, v) @ self.mesh_matrix
        f[self.bearing_index] -= self.bearing_forces(q, v)
        slip_rate = np.zeros(self.slip_size)
        for k, gear in enumerate(self.spline_params):
            j = self.start[gear]
            fa, fb, slip_rate[2 * k], slip_rate[2 * k + 1] = self.spline_forces(gear, q, v, slip)
            f[j : j + 2] += (fa, fb)
        return f - self._shaft_stiffness @ q - self._shaft_damping @ v, slip_rate

    # ---------------------------------------------------------- linear system

    def linear_matrices(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """M, C, K of the system linearised about full contact with mean mesh
        stiffness, zero clearances and sticking splines (bending k_w about the
        stick point)."""
        n, t = self.n, self.transmission
        k_mat, c_mat = np.zeros((n, n)), np.zeros((n, n))
        for name, vec in self.mesh_vector.items():
            c = vec * self.kin.meshes[name].cos_beta_b
            k_mat += t.meshes[name].stiffness.mean * np.outer(c, c)
            c_mat += t.meshes[name].damping * np.outer(c, c)
        for b in t.bearings:
            for j in range(2):
                i = self.start[b.gear] + j
                k_mat[i, i] += b.stiffness[j]
                c_mat[i, i] += b.damping[j]
        for s in t.splines:
            for j in range(2):
                i = self.start[s.gear] + j
                k_mat[i, i] += s.stiffness
                c_mat[i, i] += s.damping[j]
        c_shaft, k_shaft = self._shaft_matrices()
        return np.diag(self.mass), c_mat + c_shaft, k_mat + k_shaft

    def _shaft_matrices(self) -> tuple[np.ndarray, np.ndarray]:
        """Damping and stiffness matrices of the torsional shafts."""
        c_mat, k_mat = np.zeros((self.n, self.n)), np.zeros((self.n, self.n))
        for s in self.transmission.shafts:
            ia, ib = self.rotation(s.a), self.rotation(s.b)
            for mat, value in ((k_mat, s.stiffness), (c_mat, s.damping)):
                mat[ia, ia] += value
                mat[ib, ib] += value
                mat[ia, ib] -= value
                mat[ib, ia] -= value
        return c_mat, k_mat

    def static_state(self) -> np.ndarray:
        """Deflection under the nominal load with every mesh on its drive flank
        and every bearing against the side it is pushed to [m, rad], with the
        mesh errors as they are at t = 0 (the dynamic run starts from them);
        the free rigid-body rotation is fixed by the minimum-norm solution."""
        t = self.transmission
        _, _, k_mat = self.linear_matrices()
        offset = np.zeros(self.n)
        for name, vec in self.mesh_vector.items():
            c = vec * self.kin.meshes[name].cos_beta_b
            mesh = t.meshes[name]
            offset -= mesh.stiffness.mean * (float(self.mesh_error[name].value(0.0)) - mesh.backlash) * c
        q = np.linalg.lstsq(k_mat, self.load + offset, rcond=None)[0]
        for _ in range(3):  # bearings take up their clearance on the side they are loaded
            shift = offset.copy()
            for b in t.bearings:
                for j in range(2):
                    i = self.start[b.gear] + j
                    shift[i] += b.stiffness[j] * b.clearance * np.sign(q[i])
            q = np.linalg.lstsq(k_mat, self.load + shift, rcond=None)[0]
        return q


def assemble(t: Transmission, kin: Kinematics | None = None) -> Assembly:
    """Index every coordinate and compute the coefficient vector of every mesh."""
    kin = kin or kinematics(t)
    dof_names, start, mass = [], {}, []
    for g in t.gears.values():
        start[g.name] = len(dof_names)
        dof_names += [f"{g.name}.{g.lateral_dofs[0]}", f"{g.name}.{g.lateral_dofs[1]}", f"{g.name}.phi"]
        mass += [g.mass, g.mass, g.inertia]
    for r in t.rotors.values():
        start[r.name] = len(dof_names)
        dof_names.append(f"{r.name}.phi")
        mass.append(r.inertia)
    n = len(dof_names)
    vectors = {}
    for name, k in kin.meshes.items():
        vec = np.zeros(n)
        i, j = start[k.driver], start[k.driven]
        vec[i : i + 2] += k.plane_direction
        vec[i + 2] += k.lever_driver
        vec[j : j + 2] -= k.plane_direction
        vec[j + 2] -= k.lever_driven
        vectors[name] = vec
    asm = Assembly(
        t,
        kin,
        dof_names,
        start,
        np.array(mass),
        vectors,
        {name: mesh_error(t, kin, name) for name in t.meshes},
        {s.gear: spline_parameters(s, kin) for s in t.splines},
        np.zeros(n),
    )
    asm.load[asm.rotation(t.operating.input_body)] += t.operating.input_torque
    asm.load[asm.rotation(t.operating.output_body)] -= kin.output_torque
    return asm
