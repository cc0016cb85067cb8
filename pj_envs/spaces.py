"""The environments' observation and action spaces, in real units (float64), and one HAV's observation.

Action of a HAV: Box([0, −φ^max], [v^max, φ^max]) = (v0 [m/s], φ [rad]), the command it executes for one
control step; v^max and φ^max from its vehicle preset (`session.command_limits`). Actions outside the box are
clipped to it; a non-finite action is a ValueError.

Observation of HAV i, a Dict (what the controller protocol's `Observation` holds for it):

    rear_axle     (2,)       its truck's rear axle (x1, y1) [m], world frame (wrapped on a torus)
    headings      (N+1,)     segment headings Θ0..ΘN [rad], wrapped to [−π, π)
    articulation  (N,)       δ_j = Θ_j − Θ_{j−1} [rad], wrapped
    goal          (3,)       its current goal pose (x, y, Θ) [m, m, rad]
    command       (2,)       the command it executed last (v0 [m/s], φ [rad]); (0, 0) after reset
    others        (H−1, 3)   fleet only: every other HAV's rear axle (x, y) [m] and footprint radius d_h [m]
"""

from __future__ import annotations

import math

import numpy as np
from gymnasium import spaces

from pj_core.controller import Observation
from pj_core.vehicle import articulation, wrap_angle
from pj_core.world import MAX_COORDINATE, World


def action_space(v_max: float, phi_max: float) -> spaces.Box:
    return spaces.Box(low=np.array([0.0, -phi_max]), high=np.array([v_max, phi_max]), dtype=np.float64)


def observation_space(n_trailers: int, v_max: float, phi_max: float, n_others: int | None = None) -> spaces.Dict:
    """One HAV's observation space (`n_others` None: no `others` entry, the one-train environment)."""
    big, pi = MAX_COORDINATE, math.pi
    entries = {
        "rear_axle": spaces.Box(-big, big, shape=(2,), dtype=np.float64),
        "headings": spaces.Box(-pi, pi, shape=(n_trailers + 1,), dtype=np.float64),
        "articulation": spaces.Box(-pi, pi, shape=(n_trailers,), dtype=np.float64),
        "goal": spaces.Box(np.array([-big, -big, -pi]), np.array([big, big, pi]), dtype=np.float64),
        "command": action_space(v_max, phi_max),
    }
    if n_others is not None:
        entries["others"] = spaces.Box(np.tile([-big, -big, 0.0], (n_others, 1)),
                                       np.tile([big, big, big], (n_others, 1)), dtype=np.float64)
    return spaces.Dict(entries)


def hav_observation(observation: Observation, i: int, n_segments: int, world: World, command: np.ndarray,
                    radii: np.ndarray | None = None) -> dict[str, np.ndarray]:
    """HAV i's entry of the fleet's `Observation` as the Dict above (radii given: with `others`)."""
    headings = observation.headings[i, :n_segments]
    goal = observation.goals[i]
    obs = {
        "rear_axle": world.wrap(observation.rear_axle[i]).astype(np.float64),
        "headings": wrap_angle(headings).astype(np.float64),
        "articulation": wrap_angle(articulation(headings)).astype(np.float64),
        "goal": np.array([goal[0], goal[1], float(wrap_angle(goal[2]))]),
        "command": np.asarray(command, dtype=np.float64).copy(),
    }
    if radii is not None:
        others = [h for h in range(len(radii)) if h != i]
        obs["others"] = np.column_stack([world.wrap(observation.rear_axle[others]), radii[others]]).astype(np.float64)
    return obs


def checked_action(action, space: spaces.Box, where: str) -> np.ndarray:
    """The action as (v, φ) clipped to `space`; ValueError naming `where` for a wrong shape or a non-finite value."""
    value = np.asarray(action, dtype=np.float64)
    if value.shape != space.shape:
        raise ValueError(f"{where}: an action is (v [m/s], φ [rad]), shape {space.shape}; got shape {value.shape}")
    if not np.isfinite(value).all():
        raise ValueError(f"{where}: the action must be finite; got {value.tolist()}")
    return np.clip(value, space.low, space.high)
