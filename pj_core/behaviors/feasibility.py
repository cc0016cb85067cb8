"""Which actions a HAV can physically do, danger (ours, opt-in).

friction       an action asks for the lateral acceleration v² tan|φ| / l0 (rear axle on an arc of radius
               l0 / tan|φ|); above a_lat it is blocked: the tyres would slide.
goal slowdown  a HAV braking at a_b stops within d from speeds up to √(2 a_b d): speeds above it, with
               d the distance to the goal, are blocked, except the slowest moving grid speed v_1, which
               stays allowed so that a HAV next to its goal can creep into the arrival tolerance
               (it overshoots by at most v_1² / (2 a_b)).
"""

from __future__ import annotations

import numpy as np


def friction_danger(speed, steering, wheelbase, lateral_acceleration):
    """1 where v² tan|φ| / l0 > a_lat, else 0.

    speed v, steering φ: (k, A) actions [m/s, rad]; wheelbase l0, lateral_acceleration a_lat: (k,).
    returns (k, A) danger in {0, 1}.
    """
    demand = np.asarray(speed) ** 2 * np.tan(np.abs(steering)) / np.asarray(wheelbase)[:, None]
    return (demand > np.asarray(lateral_acceleration)[:, None]).astype(float)


def goal_speed_danger(speed, goal_distance, deceleration, creep_speed: float):
    """1 where v > max(√(2 a_b d_goal), v_1), else 0.

    speed: (k, A) [m/s]; goal_distance d_goal, deceleration a_b: (k,) [m, m/s²]; creep_speed v_1 [m/s].
    returns (k, A) danger in {0, 1}.
    """
    cap = np.maximum(np.sqrt(2.0 * np.asarray(deceleration) * np.asarray(goal_distance)), creep_speed)
    return (np.asarray(speed) > cap[:, None]).astype(float)
