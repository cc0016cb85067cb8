"""Per-step safety checks and per-run metrics of the kinematic twin (paper 5.1, "Metrics").

    jackknife event        a HAV enters a state with some |δ_j| > δ^max (eq. 3)
    collision event        two footprints start to overlap (eq. 5, potential collision)
    chain collision event  two polygonal chains start to intersect (eq. 6, actual collision)
    average speed          distance travelled / time spent driving (waiting at a goal not counted) [m/s]
    path deviation         distance travelled / length of the Dubins paths first planned to its goals [-]
    affected fraction      share of HAVs that did not reach all their goals (0 in a successful run)
"""

from __future__ import annotations

import numpy as np

from pj_core.vehicle import axle_positions, chains_intersect
from pj_core.world import World


def overlapping_pairs(positions, radii, world: World) -> set[tuple[int, int]]:
    """Pairs (i, h), i < h, whose footprints overlap: ‖p_i − p_h‖ ≤ d_i + d_h (eq. 5)."""
    offsets = world.displacement(positions[:, None, :], positions[None, :, :])
    distance = np.hypot(offsets[..., 0], offsets[..., 1])
    close = distance <= radii[:, None] + radii[None, :]
    i, h = np.nonzero(np.triu(close, k=1))
    return set(zip(i.tolist(), h.tolist(), strict=True))


def chain_pairs(pairs, positions, headings, lengths, n_segments, world: World) -> set[tuple[int, int]]:
    """Of the footprint-overlapping `pairs`, those whose polygonal chains intersect (eq. 6).

    A chain lies inside its HAV's footprint circle, so only overlapping footprints can have
    intersecting chains. positions: (H, 2); headings: (H, S); lengths: (H, S); n_segments: (H,) real
    segment counts. On a torus, HAV h's chain is placed at its minimum image relative to HAV i.
    """
    hits = set()
    for i, h in pairs:
        image_h = positions[i] + world.displacement(positions[i], positions[h])
        chain_i = axle_positions(positions[i], headings[i, : n_segments[i]], lengths[i, : n_segments[i]])
        chain_h = axle_positions(image_h, headings[h, : n_segments[h]], lengths[h, : n_segments[h]])
        if chains_intersect(chain_i, chain_h):
            hits.add((i, h))
    return hits


def average_speed(distance, driving_time):
    """Distance / driving time per HAV [m/s]; NaN for a HAV that never drove."""
    distance, driving_time = np.asarray(distance, float), np.asarray(driving_time, float)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(driving_time > 0, distance / driving_time, np.nan)


def path_deviation(distance, planned_length):
    """Distance travelled / length of the first-planned Dubins paths per HAV [-]; NaN without a plan."""
    distance, planned_length = np.asarray(distance, float), np.asarray(planned_length, float)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(planned_length > 0, distance / planned_length, np.nan)
