"""Dubins goal attraction, interest (paper 4.1).

The path follower (pj_core.path_follow) turns the planned Dubins path into the best steering φ_C
(eq. 9-11); this behavior spreads interest around the action (φ_C, v^max) as a unit-peak Gaussian. The physical
controller centres it on the fastest speed at which φ_C is friction-feasible instead: a HAV
that must steer hard to hold its path is drawn to slow down for the curve rather than to run wide of it
at full speed (which, with the friction-feasible action set, replans forever and livelocks).
"""

from __future__ import annotations

import numpy as np

from pj_core.params import GoalParams


def goal_interest(target_steering, speeds, steerings, v_max, params: GoalParams):
    """I_goal(v, φ) = exp(−½((φ − φ_C)/σ_φ)² − ½((v − v^max)/σ_v)²).

    target_steering: (H,) φ_C per HAV [rad]; speeds: (n_v,) [m/s]; steerings: (n_φ,) [rad];
    v_max: the speed the Gaussian is centred on [m/s], the paper's v^max (scalar) or one per HAV (H,)
    (the physical controller: the fastest speed at which the vehicle can take φ_C, `curve_speed`).
    returns: (H, n_v, n_φ) interest in (0, 1], 1 at (φ_C, v^max).
    """
    steering_term = ((steerings[None, :] - np.asarray(target_steering)[:, None]) / params.sigma_phi) ** 2
    if np.ndim(v_max) == 0:  # the paper's: one centre for every HAV
        speed_term = ((speeds - v_max) / params.sigma_v) ** 2
        return np.exp(-0.5 * (steering_term[:, None, :] + speed_term[None, :, None]))
    speed_term = ((speeds[None, :] - np.asarray(v_max)[:, None]) / params.sigma_v) ** 2
    return np.exp(-0.5 * (steering_term[:, None, :] + speed_term[:, :, None]))


def curve_speed(target_steering, wheelbase, lateral_acceleration, v_max: float):
    """The fastest speed [m/s] at which a truck can steer φ_C within its friction limit, capped at v^max:
    v = √(a_lat · l0 / tan|φ_C|) (from v² tan|φ| / l0 ≤ a_lat; the physical controller).

    All arguments (H,) or scalars: φ_C [rad], l0 [m], a_lat [m/s²].
    """
    tangent = np.tan(np.abs(np.asarray(target_steering, dtype=float)))
    with np.errstate(divide="ignore"):
        feasible = np.sqrt(np.asarray(lateral_acceleration) * np.asarray(wheelbase) / tangent)
    return np.minimum(v_max, feasible)
