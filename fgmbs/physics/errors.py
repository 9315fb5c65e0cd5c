"""Transmission-error excitation of a mesh from eccentricity and installation
errors of its two gears (spec section 3)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from fgmbs.physics.force_laws import NumpyOps


@dataclass(frozen=True)
class ErrorExcitation:
    """Normal-direction mesh error e(t) = constant + sum_k a_k cos(w_k t + p_k) [m]."""

    constant: float  # [m]
    amplitude: tuple[float, ...]  # [m]
    omega: tuple[float, ...]  # [rad/s]
    phase: tuple[float, ...]  # [rad]

    def value(self, t, ops=NumpyOps):
        """e(t) [m]"""
        return self.constant + sum(a * ops.cos(w * t + p) for a, w, p in zip(self.amplitude, self.omega, self.phase))

    def rate(self, t, ops=NumpyOps):
        """de/dt [m/s]"""
        return sum(-a * w * ops.sin(w * t + p) for a, w, p in zip(self.amplitude, self.omega, self.phase))


def mesh_error(transmission, kinematics, mesh_name: str) -> ErrorExcitation:
    """Error excitation of one mesh: the gear centres' error vectors projected
    on the line of action, e = cos(beta) n . (eps_driver - eps_driven).

    The eccentricity vector of gear i (length E_i, phase eta_i) turns with the
    gear, eps_i = E_i (cos th, sin th) with th = s_i w_i t + eta_i in its lateral
    coordinates (s_i its sense of rotation there); the installation error
    (A_i, delta_i) is fixed. With alpha the direction of the line of action in
    the lateral coordinates, n . eps_i = E_i cos(s_i w_i t + eta_i - alpha):
    the paper's sin(-w_i t + eta_i + alpha_ij) form with its phases shifted.
    The paper's sign flip for the second branch of each split is a phase of pi,
    so phases, not signs, carry it here (see the model file)."""
    k = kinematics.meshes[mesh_name]
    alpha = k.direction_angle
    constant, amplitude, omega, phase = 0.0, [], [], []
    for gear_name, sign in ((k.driver, 1.0), (k.driven, -1.0)):
        g = transmission.gears[gear_name]
        constant += sign * g.installation * np.cos(g.installation_phase - alpha)
        amplitude.append(sign * g.eccentricity * k.cos_beta)
        omega.append(kinematics.rotation_sense(g) * kinematics.speed[gear_name])
        phase.append(g.eccentricity_phase - alpha)
    return ErrorExcitation(constant * k.cos_beta, tuple(amplitude), tuple(omega), tuple(phase))
