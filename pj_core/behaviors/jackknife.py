"""Jackknife prevention, danger (paper 4.2.1).

Every action is simulated one control step ahead with the kinematic model; an action whose result has
any |δ_j| above the limit gets danger 1, all others 0.

One-step rollouts of all actions are the most expensive part of a control step, and almost always
pointless: one step can change δ_j by at most Δt·(|Θ̇_j| + |Θ̇_{j−1}|) ≤ Δt·v^max·(1/l_j + 1/l_{j−1})
(|Θ̇_j| ≤ v_{j−1}/l_j ≤ v0/l_j by eq. 2; for the truck |Θ̇_0| ≤ v0·tan φ^max / l0). A HAV whose every joint
is further than that bound from the limit cannot jackknife with any action, so its danger map is exactly
zero without a rollout (`can_reach_limit`).

The physical variant (`predicted_jackknife_danger`, ours, opt-in) predicts the articulation along each
action's braking rollout with the steering ramping at φ̇^max instead of one step of instant steering.
"""

from __future__ import annotations

import numpy as np

from pj_core import kernel_seam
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


def predicted_jackknife_danger(headings, lengths, valid, speed, steering, current_steering, limits,
                               n_steps: int):
    """1 where an action's braking rollout (pj_core.behaviors.braking) articulates a joint past the limit.

    The physical variant (ours, opt-in): the speed is held for t_l and then brakes at a_b to rest while
    the steering ramps from φ_now toward the action's φ at φ̇^max, and the full kinematics (eq. 1-2) run
    along it in `n_steps` RK4 steps of equal arc length, the steering of each taken at its middle. A
    joint already beyond the limit may not articulate further than it is now (limit max(δ^max_p,
    |δ_j now|)), so that a HAV past the limit can straighten.

    headings: (k, N+1) [rad]; lengths: (k, N+1) [m]; valid: (k, N) bool;
    speed, steering: (k, A) actions; current_steering: (k,); limits: (a_b, t_l, φ̇^max, δ^max_p), each (k,).
    returns (k, A) danger in {0, 1}.
    """
    deceleration, latency, rate, limit = (np.asarray(x, dtype=float)[:, None] for x in limits)
    speed = np.asarray(speed, dtype=float)
    step = (speed * latency + speed ** 2 / (2 * deceleration)) / n_steps  # (k, A) arc length per step
    middle = (np.arange(n_steps) + 0.5) * step[..., None]  # (k, A, M) arc length at each step's middle
    phi = ramped_steering_at(middle, speed, latency, deceleration, current_steering, steering, rate)
    now = articulation(headings)
    bound = np.maximum(limit, np.abs(now))[:, None, :]  # (k, 1, N)
    # Headings rebuilt from the wrapped articulation, so that along the rollout δ_j is a plain difference.
    start = np.asarray(headings, dtype=float)[:, :1] + np.concatenate([np.zeros((len(now), 1)), np.cumsum(now, -1)], -1)
    state = np.broadcast_to(start[:, None, :], (*speed.shape, start.shape[-1]))
    lengths = np.asarray(lengths, dtype=float)
    turn = np.tan(phi) / lengths[:, :1, None] * step[..., None]  # (k, A, M) truck heading change per step
    scaled = -step[..., None] / lengths[:, None, 1:]  # (k, A, N): −ds / l_j
    kernels = kernel_seam.kernels()
    if kernels is not None:  # the same steps, compiled (pj_kernels.kernels.jackknife_rollout)
        exceeded = kernels.jackknife_rollout(np.ascontiguousarray(start), np.ascontiguousarray(scaled),
                                             np.ascontiguousarray(turn), np.ascontiguousarray(bound[:, 0, :]),
                                             np.ascontiguousarray(valid, dtype=bool))
        return np.where(speed > 0, exceeded, False).astype(float)
    exceeded = np.zeros(speed.shape, dtype=bool)
    check = valid[:, None, :]
    for n in range(n_steps):
        state = _headings_step(state, scaled, turn[..., n])
        exceeded |= ((np.abs(np.diff(state, axis=-1)) > bound) & check).any(axis=-1)
    return np.where(speed > 0, exceeded, False).astype(float)


def ramped_steering_at(distance, speed, latency, deceleration, current, target, rate):
    """φ at arc length `distance` of the braking rollout: the time t(s) it is reached, then the ramp.

    distance: (k, A, M) [m]; speed, target: (k, A); latency, deceleration, rate: (k, 1); current: (k,).
    s(t) = v t up to t_l, then v t_l + v τ − ½ a_b τ²: t = s / v, or t_l + (v − √(v² − 2 a_b (s − v t_l))) / a_b.
    """
    v = np.maximum(speed, 1e-12)[..., None]
    latency, deceleration = latency[..., None], deceleration[..., None]
    braking = np.maximum(distance - v * latency, 0.0)
    tau = (v - np.sqrt(np.maximum(v * v - 2 * deceleration * braking, 0.0))) / deceleration
    time = np.minimum(distance / v, latency) + tau
    current = np.asarray(current, dtype=float)[:, None, None]
    reach = rate[..., None] * time
    return current + np.clip(np.asarray(target)[..., None] - current, -reach, reach)


def _headings_step(headings, scaled, turn):
    """Headings after one RK4 step of eq. 1-2 in arc length (the rear axle is not needed here).

    headings: (..., N+1); scaled: (..., N) −ds / l_j; turn: (...) the truck's heading change κ·ds.
    dΘ_j = −(ds / l_j) · Π_{k<j} cos δ_k · sin δ_j.
    """
    turn = turn[..., None]

    def increments(state):
        delta = state[..., 1:] - state[..., :-1]
        out = scaled * np.sin(delta)
        out[..., 1:] *= np.cumprod(np.cos(delta[..., :-1]), axis=-1)
        return out

    def advance(change, fraction):
        out = headings.copy()
        out[..., :1] += fraction * turn
        out[..., 1:] += fraction * change
        return out

    k1 = increments(headings)
    k2 = increments(advance(k1, 0.5))
    k3 = increments(advance(k2, 0.5))
    k4 = increments(advance(k3, 1.0))
    return advance((k1 + 2 * (k2 + k3) + k4) / 6, 1.0)
