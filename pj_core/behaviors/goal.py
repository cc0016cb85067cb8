"""Dubins goal attraction, interest (paper 4.1).

The path follower (pj_core.path_follow) turns the planned Dubins path into the best steering φ_C
(eq. 9-11); this behavior spreads interest around the action (φ_C, v^max) as a unit-peak Gaussian.
"""

from __future__ import annotations

import numpy as np

from pj_core.params import GoalParams


def goal_interest(target_steering, speeds, steerings, v_max: float, params: GoalParams):
    """I_goal(v, φ) = exp(−½((φ − φ_C)/σ_φ)² − ½((v − v^max)/σ_v)²).

    target_steering: (H,) φ_C per HAV [rad]; speeds: (n_v,) [m/s]; steerings: (n_φ,) [rad].
    returns: (H, n_v, n_φ) interest in (0, 1], 1 at (φ_C, v^max).
    """
    steering_term = ((steerings[None, :] - np.asarray(target_steering)[:, None]) / params.sigma_phi) ** 2
    speed_term = ((speeds - v_max) / params.sigma_v) ** 2
    return np.exp(-0.5 * (steering_term[:, None, :] + speed_term[None, :, None]))
