"""HAV geometry and the geometric tests on a HAV's state (paper section 3).

A HAV (heavy articulated vehicle) is a truck with wheelbase l0 towing N passive trailers with
wheelbases l1..lN, each hitched on-axle at the rear virtual axle of its predecessor.

Symbols (paper -> code):
    l_i^0, l_i^j         lengths[0], lengths[j]        wheelbases [m]
    N_i                  n_trailers                    number of trailers, 1..10
    d_i                  collision_radius              max(l0, sum_j lj) [m], eq. 5
    R_i^min              min_turning_radius            sqrt(sum_j lj^2) [m], section 4.1
    Θ_i^0, Θ_i^j         headings[..., 0], headings[..., j]   segment headings [rad]
    δ_i^j                articulation                  Θ_j − Θ_{j−1} wrapped to (−π, π] [rad], eq. 3
    (x_i^1, y_i^1)       rear_axle                     truck rear axle, the reference point [m]

State arrays put the HAV's segments on the last axis so that every function here broadcasts over any
leading shape (actions, HAVs, time). Unused trailer slots of padded arrays are ignored by passing
`n_trailers` or a `valid` mask.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

MAX_TRAILERS = 10
"""The paper's vehicles tow 1..10 trailers (section 5.1)."""
LENGTH_RANGE = (0.01, 50.0)
"""[low, high] [m] of every wheelbase: from a 1 cm drawbar eye to 50 m, 4x the paper's longest (12 m) and
longer than any road vehicle's segment; outside it curvatures and footprints leave physics."""

def wrap_angle(angle):
    """Wrap angles [rad] into [−π, π)."""
    return (np.asarray(angle) + np.pi) % (2 * np.pi) - np.pi


@dataclass(frozen=True)
class HAVGeometry:
    """The geometry of one HAV: its wheelbases.

    lengths  (l0, l1, ..., lN) [m]  truck wheelbase, then trailer wheelbases front to back
    """

    lengths: tuple[float, ...]

    def __post_init__(self) -> None:
        lengths = tuple(float(length) for length in self.lengths)
        object.__setattr__(self, "lengths", lengths)
        if len(lengths) < 2:
            raise ValueError(f"HAVGeometry.lengths needs a truck and at least one trailer; got {lengths!r}")
        if len(lengths) - 1 > MAX_TRAILERS:
            raise ValueError(
                f"HAVGeometry.lengths has {len(lengths) - 1} trailers; at most {MAX_TRAILERS} are allowed"
            )
        low, high = LENGTH_RANGE
        for j, length in enumerate(lengths):
            if not (math.isfinite(length) and low <= length <= high):
                raise ValueError(f"HAVGeometry.lengths[{j}] must be a length in [{low:g}, {high:g}] m; got {length!r}")

    @property
    def n_trailers(self) -> int:
        """N_i: number of trailers."""
        return len(self.lengths) - 1

    @property
    def truck_wheelbase(self) -> float:
        """l_i^0 [m]."""
        return self.lengths[0]

    @property
    def collision_radius(self) -> float:
        """d_i = max(l0, Σ_j lj) [m], eq. 5: footprint circle around the truck's rear axle."""
        return max(self.lengths[0], sum(self.lengths[1:]))

    @property
    def min_turning_radius(self) -> float:
        """R_i^min with (R^min)² = Σ_{j=0..N} lj² [m] (section 4.1): the Dubins arc radius."""
        return math.sqrt(sum(length * length for length in self.lengths))


def articulation(headings):
    """δ_j = Θ_j − Θ_{j−1} wrapped to [−π, π), eq. 3.

    headings: (..., N+1) segment headings [rad]; returns (..., N).
    """
    headings = np.asarray(headings)
    return wrap_angle(headings[..., 1:] - headings[..., :-1])


def is_jackknifed(headings, limit: float, valid=None):
    """True where any |δ_j| > limit (eq. 3; the paper's limit is `JackknifeParams.limit`).

    headings: (..., N+1) [rad]; valid: optional (..., N) bool mask of real joints (padded arrays).
    returns: (...) bool.
    """
    exceeded = np.abs(articulation(headings)) > limit
    if valid is not None:
        exceeded &= valid
    return exceeded.any(axis=-1)


def axle_positions(rear_axle, headings, lengths):
    """Every virtual axle's position, front to back [m].

    Axle 0 is the truck's front axle, axle 1 its rear axle (the reference point), axle j+1 the rear
    axle of trailer j: p_{j+1} = p_j − lj·(cos Θj, sin Θj).

    rear_axle: (..., 2); headings: (..., N+1); lengths: (N+1,) or broadcastable to headings.
    returns: (..., N+2, 2).
    """
    rear_axle = np.asarray(rear_axle, dtype=float)
    headings = np.asarray(headings, dtype=float)
    lengths = np.broadcast_to(np.asarray(lengths, dtype=float), headings.shape)
    steps = lengths[..., None] * np.stack([np.cos(headings), np.sin(headings)], axis=-1)
    front = rear_axle + steps[..., 0, :]
    behind = rear_axle[..., None, :] - np.cumsum(steps[..., 1:, :], axis=-2)
    return np.concatenate([front[..., None, :], rear_axle[..., None, :], behind], axis=-2)


def _orientation(a, b, c):
    """Sign of the cross product (b − a) × (c − a), broadcasting over leading axes of (..., 2) points."""
    cross = (b[..., 0] - a[..., 0]) * (c[..., 1] - a[..., 1]) - (b[..., 1] - a[..., 1]) * (c[..., 0] - a[..., 0])
    return np.sign(cross)


def _on_segment(a, b, p):
    """p lies in the bounding box of segment a-b (used for collinear cases)."""
    return (
        (np.minimum(a[..., 0], b[..., 0]) <= p[..., 0])
        & (p[..., 0] <= np.maximum(a[..., 0], b[..., 0]))
        & (np.minimum(a[..., 1], b[..., 1]) <= p[..., 1])
        & (p[..., 1] <= np.maximum(a[..., 1], b[..., 1]))
    )


def chains_intersect(chain_a, chain_b) -> bool:
    """Actual collision P_i ∩ P_h ≠ ∅, eq. 6: do two polygonal chains (axle to axle) intersect?

    chain_a: (Na, 2), chain_b: (Nb, 2) axle positions [m], e.g. from `axle_positions`.
    Touching counts as intersecting.
    """
    a = np.asarray(chain_a, dtype=float)
    b = np.asarray(chain_b, dtype=float)
    p1, p2 = a[:-1, None, :], a[1:, None, :]
    q1, q2 = b[None, :-1, :], b[None, 1:, :]
    o1, o2 = _orientation(p1, p2, q1), _orientation(p1, p2, q2)
    o3, o4 = _orientation(q1, q2, p1), _orientation(q1, q2, p2)
    proper = (o1 * o2 < 0) & (o3 * o4 < 0)
    p1b, p2b = np.broadcast_arrays(p1, p2, q1)[:2]
    q1b, q2b = np.broadcast_arrays(q1, q2, p1)[:2]
    collinear = (
        ((o1 == 0) & _on_segment(p1b, p2b, q1b))
        | ((o2 == 0) & _on_segment(p1b, p2b, np.broadcast_to(q2, q1b.shape)))
        | ((o3 == 0) & _on_segment(q1b, q2b, p1b))
        | ((o4 == 0) & _on_segment(q1b, q2b, np.broadcast_to(p2, p1b.shape)))
    )
    return bool((proper | collinear).any())


def pad_lengths(geometries, n_trailers: int = MAX_TRAILERS, fill: float = 1.0) -> tuple[np.ndarray, np.ndarray]:
    """A fleet's wheelbases as one padded array, and the mask of its real joints.

    geometries: (H,) HAVGeometry; n_trailers: width of the padding (≥ every HAV's N_i)
    returns: lengths (H, n_trailers + 1) [m], l0..l_N per HAV and `fill` in the slots past its N_i
             (pj_core.kinematics integrates padded slots, so keep `fill` a positive length), and
             valid (H, n_trailers) bool, True where joint δ_j is real
    """
    lengths = np.full((len(geometries), n_trailers + 1), float(fill))
    valid = np.zeros((len(geometries), n_trailers), dtype=bool)
    for i, geometry in enumerate(geometries):
        lengths[i, : len(geometry.lengths)] = geometry.lengths
        valid[i, : geometry.n_trailers] = True
    return lengths, valid
