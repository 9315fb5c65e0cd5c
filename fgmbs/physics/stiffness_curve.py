"""Periodic mesh-stiffness curves over one mesh cycle."""

from __future__ import annotations

import numpy as np


def rectangular_curve(
    k_min: float, k_max: float, k_mean: float, samples: int = 64, edge_fraction: float = 0.05
) -> np.ndarray:
    """Two-level mesh stiffness of alternating single and double tooth contact
    [N/m], sampled at `samples` equally spaced positions of one cycle.

    The double-contact share d of the cycle follows from the mean,
    k_mean = k_min + d (k_max - k_min) (for a spur pair d = eps_alpha - 1);
    the switches are linear ramps over `edge_fraction` of the cycle so that an
    explicit integrator sees a continuous curve. The sampled curve is scaled
    about k_min so that its cycle mean is exactly k_mean."""
    if k_max == k_min:
        return np.full(samples, k_mean)
    duty = (k_mean - k_min) / (k_max - k_min)
    edge = min(edge_fraction, duty, 1.0 - duty)
    s = np.arange(samples) / samples  # sample i sits at mesh position i / samples
    # high plateau of length duty - edge centred on s = 0.5, ramps of length edge on both sides
    dist = np.abs(s - 0.5) - (duty - edge) / 2.0
    level = np.clip(1.0 - dist / edge, 0.0, 1.0) if edge > 0 else (dist <= 0).astype(float)
    values = k_min + (k_max - k_min) * level
    if values.mean() > k_min:
        values = k_min + (values - k_min) * (k_mean - k_min) / (values.mean() - k_min)
    return values


def periodic_interp(values: np.ndarray, cycles: np.ndarray) -> np.ndarray:
    """Piecewise-linear periodic interpolation of equally spaced samples at
    mesh positions `cycles` (1 = one mesh cycle)."""
    n = len(values)
    s = np.mod(cycles, 1.0) * n
    i = np.floor(s).astype(int) % n
    frac = s - np.floor(s)
    return values[i] + (values[(i + 1) % n] - values[i]) * frac
