"""How far one run's paths diverge from another's: the paper's Gazebo comparison (5.3) as numbers.

The kinematic twin accelerates instantly; a physical vehicle with acceleration limit a starting from rest
trails it by about v²/(2a) for the rest of the run (4 m at 4 m/s and 2 m/s², docs/comparison.md). Time-aligned errors
therefore measure timing more than path shape, and a shape measure taken over a time window inherits
the same bias: over the first k steps the slower run has driven v²/(2a) less, so the Fréchet distance of
the two windows is at least that difference of path lengths even when both drive the very same curve.
Path shape is therefore judged at **equal arc length** (both paths cut to the shorter one's length):

    time-aligned error     ‖p_A(t) − p_B(t)‖ at equal control steps [m]: timing and shape together
    heading error          |Θ0_A(t) − Θ0_B(t)| at equal steps [rad]
    equal-arc Fréchet      the discrete Fréchet distance of both paths cut to the shorter one's length and
                           resampled at equal spacing: shape alone, neither timing nor a length difference
    directed Hausdorff     how far the points of one path get from the other path at most
    arc-length error       ‖p_A(s) − p_B(s)‖ at equal distance travelled s along each path [m]
    arrival delay          t_B − t_A of each goal arrival [s]: timing alone
    rest overshoot         how far past the goal a vehicle comes to rest after it arrived [m]

Paths are (M, 2) arrays of rear-axle positions in the world frame (a plane; no wrapping).
"""

from __future__ import annotations

import numpy as np
from scipy.spatial.distance import directed_hausdorff as _scipy_directed_hausdorff

from pj_core import kernel_seam

FRECHET_POINTS = 1500
"""Equal-arc paths are resampled to at most this many points (the Fréchet distance is O(M·N) in memory)."""

FRECHET_SPACING = 0.05
"""Finest resampling spacing [m]: its discretisation error (at most half a spacing) stays below 3 cm."""

REST_STEP = 1e-3
"""A vehicle is at rest once it moves less than this in one control step [m] (1 mm)."""


def time_aligned_error(path_a, path_b):
    """‖p_A(k) − p_B(k)‖ over the steps both runs have: (min(M_A, M_B),) [m]."""
    n = min(len(path_a), len(path_b))
    return np.hypot(*(np.asarray(path_a[:n]) - np.asarray(path_b[:n])).T)


def heading_error(heading_a, heading_b):
    """|wrap(Θ_A(k) − Θ_B(k))| over the common steps [rad]."""
    n = min(len(heading_a), len(heading_b))
    difference = np.asarray(heading_a[:n]) - np.asarray(heading_b[:n])
    return np.abs((difference + np.pi) % (2 * np.pi) - np.pi)


def arc_length(path):
    """(M,) distance travelled along the path up to each point [m]."""
    steps = np.hypot(*np.diff(np.asarray(path, dtype=float), axis=0).T)
    return np.concatenate([[0.0], np.cumsum(steps)])


def resample_by_arc_length(path, spacing: float):
    """Points every `spacing` metres along the path (linear between samples): (K, 2)."""
    path = np.asarray(path, dtype=float)
    s = arc_length(path)
    if s[-1] == 0:
        return path[:1].copy()
    stations = np.arange(0.0, s[-1] + 1e-12, spacing)
    return np.column_stack([np.interp(stations, s, path[:, 0]), np.interp(stations, s, path[:, 1])])


def arc_length_error(path_a, path_b, spacing: float = 0.5):
    """‖p_A(s) − p_B(s)‖ at equal distance travelled, up to the shorter path's length: (K,) [m]."""
    a = resample_by_arc_length(path_a, spacing)
    b = resample_by_arc_length(path_b, spacing)
    n = min(len(a), len(b))
    return np.hypot(*(a[:n] - b[:n]).T)


def discrete_frechet(path_a, path_b) -> float:
    """Discrete Fréchet distance between two polylines [m] (Eiter & Mannila 1994).

    c(i, j) = max(d(a_i, b_j), min(c(i−1, j), c(i, j−1), c(i−1, j−1))), filled one anti-diagonal i + j = k
    at a time so that each diagonal is one numpy operation: O(M·N) work, O(M + N) Python steps
    (about 0.2 s for two 2,000-point paths). With the compiled kernels installed (pj_core.kernel_seam) and finite
    paths, the same recurrence row by row in one compiled loop: the same value, ~100× faster.
    """
    a, b = np.asarray(path_a, dtype=float), np.asarray(path_b, dtype=float)
    m, n = len(a), len(b)
    if m == 0 or n == 0:
        raise ValueError("discrete_frechet needs two non-empty paths")
    kernels = kernel_seam.kernels()
    if kernels is not None and np.isfinite(a).all() and np.isfinite(b).all():  # the same value, compiled
        return float(kernels.discrete_frechet(np.ascontiguousarray(a[:, :2]), np.ascontiguousarray(b[:, :2])))
    distance = np.hypot(a[:, None, 0] - b[None, :, 0], a[:, None, 1] - b[None, :, 1])
    coupling = np.full((m, n), np.inf)
    for k in range(m + n - 1):
        i = np.arange(max(0, k - n + 1), min(m, k + 1))
        j = k - i
        if k == 0:
            coupling[0, 0] = distance[0, 0]
            continue
        best = np.full(len(i), np.inf)
        has_up = i > 0
        best[has_up] = np.minimum(best[has_up], coupling[i[has_up] - 1, j[has_up]])
        has_left = j > 0
        best[has_left] = np.minimum(best[has_left], coupling[i[has_left], j[has_left] - 1])
        has_diagonal = has_up & has_left
        best[has_diagonal] = np.minimum(best[has_diagonal], coupling[i[has_diagonal] - 1, j[has_diagonal] - 1])
        coupling[i, j] = np.maximum(distance[i, j], best)
    return float(coupling[-1, -1])


def cut_at_arc_length(path, length: float):
    """The path up to arc length `length` [m], its last point interpolated on the segment where it ends: (K, 2)."""
    path = np.asarray(path, dtype=float)
    s = arc_length(path)
    if length >= s[-1]:
        return path.copy()
    end = int(np.searchsorted(s, length, side="right"))  # s[end - 1] <= length < s[end]
    fraction = (length - s[end - 1]) / (s[end] - s[end - 1])
    tip = path[end - 1] + fraction * (path[end] - path[end - 1])
    return np.vstack([path[:end], tip])


def equal_arc_paths(path_a, path_b, max_points: int = FRECHET_POINTS):
    """Both paths cut to the shorter one's arc length and resampled at one equal spacing: ((K, 2), (K', 2)).

    The spacing is the larger of FRECHET_SPACING and length / max_points, so a discrete measure on the result
    is within half a spacing of the continuous one.
    """
    length = min(arc_length(path_a)[-1], arc_length(path_b)[-1])
    spacing = max(FRECHET_SPACING, length / max_points)
    a = resample_by_arc_length(cut_at_arc_length(path_a, length), spacing)
    b = resample_by_arc_length(cut_at_arc_length(path_b, length), spacing)
    return a, b


def equal_arc_frechet(path_a, path_b) -> float:
    """Discrete Fréchet distance of the two paths at equal arc length (`equal_arc_paths`) [m].

    Unbiased by timing and by how far each run got: two runs that drive the same curve at different speeds,
    or one that stops early on it, score ~0.
    """
    return discrete_frechet(*equal_arc_paths(path_a, path_b))


def directed_hausdorff(path_from, path_to) -> float:
    """sup over the points p of `path_from` of the distance from p to the polyline `path_to` [m].

    Directed: how far `path_from` strays from `path_to`; a detour one run drives and the other does not shows
    up in one direction only. Taken from the path that got less far to the one that got further, it is
    unbiased by a run that stopped early. `path_to` is resampled at FRECHET_SPACING, so the distance to its
    points is within half a spacing of the distance to the polyline.
    """
    a = np.asarray(path_from, dtype=float)
    b = resample_by_arc_length(path_to, FRECHET_SPACING)
    return float(_scipy_directed_hausdorff(a, b)[0])


def rest_index(path, start: int, end: int | None = None, tolerance: float = REST_STEP) -> int | None:
    """First index in [start, end) from which the vehicle moves less than `tolerance` [m] in one step, or None."""
    path = np.asarray(path, dtype=float)
    stop = len(path) if end is None else min(end, len(path))
    steps = np.hypot(*np.diff(path[start:stop], axis=0).T)
    still = np.flatnonzero(steps < tolerance)
    return start + int(still[0]) if len(still) else None


def rest_overshoot(path, arrival: int, goal, end: int | None = None, tolerance: float = REST_STEP) -> float:
    """‖p_rest − p_goal‖ [m]: where a vehicle that arrived at step `arrival` comes to rest, from its goal.

    The ideal twin stops on the spot, within the arrival tolerance; a physical train at 4 m/s rolls on
    while it brakes (v²/(2a) and the servo lag). NaN if it does not come to rest before `end` (the step
    its next goal was handed out, e.g. because it was the last to arrive).
    """
    rest = rest_index(path, arrival, end, tolerance)
    if rest is None:
        return float("nan")
    return float(np.hypot(*(np.asarray(path, dtype=float)[rest] - np.asarray(goal, dtype=float)[:2])))
