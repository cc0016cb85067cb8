"""Jackknife prevention, danger (paper 4.2.1).

Every action is simulated one control step ahead with the kinematic model; an action whose result has
any |δ_j| above the limit gets danger 1, all others 0.

One-step rollouts of all actions are the most expensive part of a control step, and almost always
pointless: one step can change δ_j by at most Δt·(|Θ̇_j| + |Θ̇_{j−1}|) ≤ Δt·v^max·(1/l_j + 1/l_{j−1})
(|Θ̇_j| ≤ v_{j−1}/l_j ≤ v0/l_j by eq. 2; for the truck |Θ̇_0| ≤ v0·tan φ^max / l0). A HAV whose every joint
is further than that bound from the limit cannot jackknife with any action, so its danger map is exactly
zero without a rollout (`can_reach_limit`).
"""

from __future__ import annotations

import numpy as np

from pj_core.vehicle import articulation


def jackknife_danger(headings_after, valid, limit: float):
    """1 where an action's one-step result is jackknifed, else 0.

    headings_after: (H, A, N+1) headings after one step of each action [rad];
    valid: (H, N) bool, the HAV's real joints; limit: δ^max [rad].
    returns: (H, A) danger in {0, 1}.
    """
    exceeded = (np.abs(articulation(headings_after)) > limit) & valid[:, None, :]
    return exceeded.any(axis=-1).astype(float)


def articulation_step_bound(lengths, v_max: float, phi_max: float, dt: float):
    """Largest change of each δ_j in one step of any action [rad].

    lengths: (H, N+1) wheelbases [m]. returns (H, N).
    """
    lengths = np.asarray(lengths, dtype=float)
    rate_bound = v_max / lengths
    rate_bound[:, 0] = v_max * np.tan(phi_max) / lengths[:, 0]
    return dt * (rate_bound[:, 1:] + rate_bound[:, :-1])


def can_reach_limit(current_articulation, valid, step_bound, limit: float):
    """(H,) True where some joint is within one step's reach of the limit (a rollout is needed)."""
    return ((np.abs(current_articulation) + step_bound > limit) & valid).any(axis=-1)
