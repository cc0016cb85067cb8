"""Straightening attraction, interest (paper 4.2.2, eq. 12-13).

    I_J = Σ_j j^−0.2 · f(δ_j),   f(δ) = 1 + tanh(0.5 − 2 cos δ)

on every action with φ = 0, and 0 on all others. f(0) ≈ 0.095 and f(π) ≈ 1.98, so the raw sum grows
with the number of trailers and is not in [0, 1] as the paper says interest values are: a straight HAV
with 8 trailers already gets ≈ 0.59 on the φ = 0 column, which beats the goal Gaussian at any other
steering angle and keeps the truck from turning. We therefore normalize by the largest
possible value, 2·Σ_j j^−0.2, so that I_J ∈ [0, 1) (`StraightenParams.normalize`, on by default).
"""

from __future__ import annotations

import numpy as np

from pj_core.params import StraightenParams


def straightening_level(articulation, valid, params: StraightenParams):
    """I_J per HAV. articulation: (H, N) δ_j [rad]; valid: (H, N) bool. returns (H,)."""
    joint = np.arange(1, articulation.shape[-1] + 1, dtype=float)
    weights = np.where(valid, joint ** -params.decay, 0.0)
    level = (weights * (1.0 + np.tanh(0.5 - 2.0 * np.cos(articulation)))).sum(axis=-1)
    if params.normalize:
        level = level / (2.0 * weights.sum(axis=-1))
    return level


def straighten_interest(articulation, valid, n_v: int, steerings, params: StraightenParams):
    """I_J on the φ = 0 column of each HAV's map, 0 elsewhere.

    articulation: (H, N) [rad]; valid: (H, N); steerings: (n_φ,) must contain 0. returns (H, n_v, n_φ).
    """
    level = straightening_level(articulation, valid, params)
    straight = np.abs(steerings) < 1e-12
    interest = np.zeros((articulation.shape[0], n_v, len(steerings)))
    interest[:, :, straight] = level[:, None, None]
    return interest
