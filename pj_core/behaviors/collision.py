"""Collision prevention, danger (paper 4.3.1, eq. 5).

Each action's rear-axle rollout over d_coll^LA = 2 m (action held) is checked against every other HAV's
footprint circle: the danger is the number of other HAVs whose footprint it enters anywhere along the
rollout (eq. 5: ‖p_i − p_h‖ ≤ d_i + d_h). The rollout is sampled every `sample_step` metres; between
two samples 0.25 m apart an arc can dip into a circle of radius d_i + d_h ≥ 4 m by at most the sagitta
0.125² / (2·4) ≈ 2 mm. A v = 0 action stays where it is and is never blocked.
"""

from __future__ import annotations

import numpy as np

from pj_core.world import World


def collision_danger(rollout, own, positions, radii, world: World):
    """Number of other HAVs whose footprint each rollout enters.

    rollout: (k, S, K, 2) rear-axle samples of S rollouts of each of k HAVs [m];
    own: (k,) index of each rolling HAV in `positions` (it does not collide with itself);
    positions: (H, 2) rear axles of all HAVs [m]; radii: (H,) d_i [m].
    returns: (k, S) danger, a count >= 0. The caller gives v = 0 actions danger 0 (they do not move).
    """
    own = np.asarray(own)
    offsets = world.displacement(rollout[:, :, :, None, :], positions[None, None, None, :, :])
    distance = np.hypot(offsets[..., 0], offsets[..., 1])  # (k, S, K, H)
    reach = radii[own][:, None] + radii[None, :]  # (k, H): d_i + d_h
    reach[np.arange(len(own)), own] = -np.inf
    hits = (distance <= reach[:, None, None, :]).any(axis=2)  # (k, S, H)
    return hits.sum(axis=-1).astype(float)
