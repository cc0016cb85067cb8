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

import functools
import math

import numpy as np
from gymnasium import spaces

from pj_core.controller import Observation
from pj_core.vehicle import wrap_angle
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


def observations(observation: Observation, n_segments, world: World, commands: np.ndarray,
                 radii: np.ndarray | None = None) -> list[dict[str, np.ndarray]]:
    """Every HAV's entry of the fleet's `Observation` as the Dict above, computed for the fleet at once (one
    numpy call per quantity, then a view per HAV). n_segments: (H,) N_i + 1; commands: (H, 2) the last ones;
    radii given: with `others`."""
    rear_axle = world.wrap(observation.rear_axle)
    n, width = observation.headings.shape
    # Θ0..ΘN, δ1..δN and the goal heading wrapped in one call: columns [0, width), [width, 2 width − 1), last.
    angles = wrap_angle(np.concatenate([observation.headings, np.diff(observation.headings, axis=1),
                                        observation.goals[:, 2:]], axis=1))
    headings, joints = angles[:, :width], angles[:, width:-1]
    goals = np.concatenate([observation.goals[:, :2], angles[:, -1:]], axis=1)
    commands = np.array(commands, dtype=np.float64)
    if radii is not None:
        fleet = np.column_stack([rear_axle, radii])
        others = [fleet[_others(n)[i]] for i in range(n)]
    out = []
    for i in range(n):
        k = n_segments[i]
        obs = {"rear_axle": rear_axle[i], "headings": headings[i, :k], "articulation": joints[i, : k - 1],
               "goal": goals[i], "command": commands[i]}
        if radii is not None:
            obs["others"] = others[i]
        out.append(obs)
    return out


@functools.cache
def _others(n: int) -> tuple[np.ndarray, ...]:
    """For each of n HAVs the indices of the others."""
    return tuple(np.flatnonzero(np.arange(n) != i) for i in range(n))


def checked_action(action, space: spaces.Box, where: str) -> np.ndarray:
    """The action as (v, φ) clipped to `space`; ValueError naming `where` for a wrong shape or a non-finite value."""
    value = np.asarray(action, dtype=np.float64)
    if value.shape != space.shape:
        raise ValueError(f"{where}: an action is (v [m/s], φ [rad]), shape {space.shape}; got shape {value.shape}")
    if not np.isfinite(value).all():
        raise ValueError(f"{where}: the action must be finite; got {value.tolist()}")
    return np.clip(value, space.low, space.high)


def checked_actions(actions, space: spaces.Box, where: str, names) -> np.ndarray:
    """The fleet's actions (one per name) as an (H, 2) array clipped to `space`, checked as `checked_action` does
    (the error names the agent)."""
    try:
        value = np.array(actions, dtype=np.float64)
    except ValueError:  # ragged: some action has another shape
        value = None
    if value is None or value.shape != (len(names), *space.shape):
        for name, action in zip(names, actions, strict=True):
            checked_action(action, space, f"{where} ({name})")
    bad = np.flatnonzero(~np.isfinite(value).all(axis=1))
    if len(bad):
        raise ValueError(f"{where} ({names[bad[0]]}): the action must be finite; got {value[bad[0]].tolist()}")
    return np.clip(value, space.low, space.high)
