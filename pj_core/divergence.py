"""How far one run's paths diverge from another's: the paper's Gazebo comparison (5.3) as numbers.

The kinematic twin accelerates instantly; a physical vehicle with acceleration limit a starting from rest
trails it by about v²/(2a) for the rest of the run (4 m at 4 m/s and 2 m/s², SPEC 7). Time-aligned errors
therefore measure timing more than path shape. Path similarity is judged by timing-free measures:

    time-aligned error     ‖p_A(t) − p_B(t)‖ at equal control steps [m]: timing and shape together
    heading error          |Θ0_A(t) − Θ0_B(t)| at equal steps [rad]
    discrete Fréchet       the shortest leash that walks both paths forward, ignoring speed [m]
    arc-length error       ‖p_A(s) − p_B(s)‖ at equal distance travelled s along each path [m]
    arrival delay          t_B − t_A of each goal arrival [s]: timing alone

Paths are (M, 2) arrays of rear-axle positions in the world frame (a plane; no wrapping).
"""

from __future__ import annotations

import numpy as np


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
    (about 0.2 s for two 2,000-point paths, SPEC 9).
    """
    a, b = np.asarray(path_a, dtype=float), np.asarray(path_b, dtype=float)
    m, n = len(a), len(b)
    if m == 0 or n == 0:
        raise ValueError("discrete_frechet needs two non-empty paths")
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


def first_difference(flags_a, flags_b) -> int | None:
    """First index where two boolean sequences differ over their common length, or None."""
    n = min(len(flags_a), len(flags_b))
    differs = np.flatnonzero(np.asarray(flags_a[:n]) != np.asarray(flags_b[:n]))
    return int(differs[0]) if len(differs) else None
