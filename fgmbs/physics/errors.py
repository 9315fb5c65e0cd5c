"""Transmission-error excitation of a mesh from eccentricity and installation
errors of its two gears (spec section 3)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from fgmbs.physics.force_laws import NumpyOps, terms
from fgmbs.physics.kinematics import gear_frame


@dataclass(frozen=True)
class ErrorExcitation:
    """Normal-direction mesh error e(t) = constant + sum_k a_k cos(w_k t + p_k) [m]."""

    constant: float  # [m]
    amplitude: tuple[float, ...]  # [m]
    omega: tuple[float, ...]  # [rad/s]
    phase: tuple[float, ...]  # [rad]

    def terms(self, t, ops=NumpyOps) -> list:
        """The non-zero terms of e(t) [m] (a compiled expression pays for every term, zero or not)."""
        lines = [a * ops.cos(w * t + p) for a, w, p in zip(self.amplitude, self.omega, self.phase) if a != 0.0]
        return ([self.constant] if self.constant != 0.0 else []) + lines

    def rate_terms(self, t, ops=NumpyOps) -> list:
        """The non-zero terms of de/dt [m/s]."""
        return [-a * w * ops.sin(w * t + p) for a, w, p in zip(self.amplitude, self.omega, self.phase) if a != 0.0]

    def value(self, t, ops=NumpyOps):
        """e(t) [m]"""
        return terms(self.terms(t, ops))

    def rate(self, t, ops=NumpyOps):
        """de/dt [m/s]"""
        return terms(self.rate_terms(t, ops))


def mesh_error(transmission, kinematics, mesh_name: str) -> ErrorExcitation:
    """Error excitation of one mesh: the gear centres' error vectors projected
    on the line of action, e = cos(beta_b) n . (eps_driver - eps_driven).

    The eccentricity vector of gear i (length E_i, phase eta_i) lies in the
    plane perpendicular to the gear's axis and turns with the gear:
    eps_i(t) = E_i (cos th e1 + sin th e2), th = w_i t + eta_i, with (e1, e2)
    the gear's frame (`kinematics.gear_frame`: e1 its first lateral axis
    projected on that plane, or the second where the first is the axis, as for
    a face gear; e1 x e2 = its spin). So eta_i is the angle of the
    eccentricity at t = 0, from e1, counted in the gear's sense of rotation.
    With (n.e1, n.e2) = rho (cos psi, sin psi), n . eps_i = E_i rho cos(w_i t +
    eta_i - psi): a line at the gear's rotation frequency for every gear,
    including a face gear, whose line of action has an axial component
    (rho = cos alpha_n) that its eccentricity cannot project on. For a gear
    turning counter-clockwise in lateral coordinates perpendicular to its axis,
    psi is the angle alpha of the line of action in those coordinates: the
    paper's sin(-w_i t + eta_i + alpha_ij) form with its phases shifted.

    The installation error (A_i, delta_i) is a fixed vector in the gear's
    lateral coordinates (delta_i from the first towards the second), giving
    the constant A_i cos(delta_i - alpha). The paper's sign flip for the second
    branch of each split is a phase of pi, so phases, not signs, carry it here
    (see the model file)."""
    k = kinematics.meshes[mesh_name]
    alpha = k.direction_angle
    constant, amplitude, omega, phase = 0.0, [], [], []
    for gear_name, sign in ((k.driver, 1.0), (k.driven, -1.0)):
        g = transmission.gears[gear_name]
        constant += sign * g.installation * np.cos(g.installation_phase - alpha)
        e1, e2 = gear_frame(g, kinematics.spin[gear_name])
        rho, psi = np.hypot(k.normal @ e1, k.normal @ e2), np.arctan2(k.normal @ e2, k.normal @ e1)
        amplitude.append(float(sign * g.eccentricity * rho * k.cos_beta_b))
        omega.append(float(kinematics.speed[gear_name]))
        phase.append(float(g.eccentricity_phase - psi))
    return ErrorExcitation(constant * k.cos_beta_b, tuple(amplitude), tuple(omega), tuple(phase))
