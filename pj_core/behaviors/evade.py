"""Evade attraction, interest (paper 4.3.2, eq. 14-15).

Each action is rolled out over d_evade^LA = 8 m; at its endpoint the separation to HAV h is
g_h = ‖p − p_h‖ − d_{i,h}, penalized by

    p(g) = 1 if g < 0;  (1 − g / d_B)^E_c if g < d_B;  0 otherwise                (eq. 14)

and the interest is I_evade = max(0, 1 − Σ_h p(g_h))                               (eq. 15).
"""

from __future__ import annotations

import numpy as np

from pj_core.params import EvadeParams
from pj_core.world import World


def separation_penalty(gap, params: EvadeParams):
    """p(g_h) of eq. 14, elementwise. gap: separations g_h [m]."""
    gap = np.asarray(gap, dtype=float)
    inside_band = np.clip(1.0 - gap / params.band, 0.0, 1.0) ** params.exponent
    return np.where(gap < 0, 1.0, inside_band)


def evade_interest(rollout_end, own, positions, radii, world: World, params: EvadeParams):
    """I_evade of each rollout endpoint.

    rollout_end: (k, S, 2) rear-axle endpoints of S rollouts (8 m each) of each of k HAVs [m];
    own: (k,) index of each rolling HAV in `positions`;
    positions: (H, 2) all HAVs' rear axles [m]; radii: (H,) d_i [m].
    returns: (k, S) interest in [0, 1].
    """
    own = np.asarray(own)
    offsets = world.displacement(rollout_end[:, :, None, :], positions[None, None, :, :])
    distance = np.hypot(offsets[..., 0], offsets[..., 1])  # (k, S, H)
    gap = distance - (radii[own][:, None] + radii[None, :])[:, None, :]
    penalty = separation_penalty(gap, params)
    penalty[np.arange(len(own)), :, own] = 0.0  # no penalty from oneself
    return np.maximum(0.0, 1.0 - penalty.sum(axis=-1))
