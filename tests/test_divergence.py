"""Divergence measures of the comparison harness (pj_core.divergence)."""

import math

import numpy as np
import pytest

from pj_core import divergence


def line(n, speed=1.0, offset=0.0):
    t = np.arange(n, dtype=float)
    return np.column_stack([speed * t, np.full(n, offset)])


def test_the_frechet_distance_of_parallel_lines_is_their_offset():
    assert divergence.discrete_frechet(line(50), line(50, offset=2.0)) == pytest.approx(2.0)


def test_the_frechet_distance_ignores_timing_but_the_time_aligned_error_does_not():
    slow = np.column_stack([np.linspace(0, 49, 200), np.zeros(200)])  # same line, four times the samples
    fast = line(50)
    assert divergence.discrete_frechet(slow, fast) <= 0.5  # at most half the coarse spacing
    assert divergence.time_aligned_error(slow, fast).max() > 30


def test_the_frechet_distance_matches_a_plain_recursive_definition():
    rng = np.random.default_rng(0)
    a, b = rng.normal(size=(9, 2)), rng.normal(size=(7, 2))

    def reference(i, j, memo={}):  # noqa: B006 - a memo for this one pair
        if (i, j) in memo:
            return memo[(i, j)]
        d = float(np.linalg.norm(a[i] - b[j]))
        if i == 0 and j == 0:
            value = d
        elif i == 0:
            value = max(reference(0, j - 1), d)
        elif j == 0:
            value = max(reference(i - 1, 0), d)
        else:
            value = max(min(reference(i - 1, j), reference(i, j - 1), reference(i - 1, j - 1)), d)
        memo[(i, j)] = value
        return value

    assert divergence.discrete_frechet(a, b) == pytest.approx(reference(8, 6))


def test_arc_length_error_is_zero_for_the_same_path_driven_at_another_speed():
    t = np.linspace(0, math.pi, 400)
    arc = np.column_stack([10 * np.cos(t), 10 * np.sin(t)])
    slower = arc[np.clip((np.arange(900) * 0.45).astype(int), 0, 399)]  # lingers, then follows the same arc
    assert divergence.arc_length_error(arc, slower, spacing=0.25).max() < 0.1


def test_heading_error_wraps_around_pi():
    assert divergence.heading_error([math.pi - 0.1], [-math.pi + 0.1])[0] == pytest.approx(0.2)


def arc(radius: float, sweep: float, n: int) -> np.ndarray:
    t = np.linspace(0.0, sweep, n)
    return np.column_stack([radius * np.sin(t), radius * (1 - np.cos(t))])


def test_the_equal_arc_frechet_of_one_curve_driven_late_is_zero_where_the_time_window_one_is_the_lag():
    curve = arc(10.0, math.pi, 2000)  # 31.4 m
    lagging = divergence.cut_at_arc_length(curve, divergence.arc_length(curve)[-1] - 4.0)  # 4 m behind at the end
    assert divergence.discrete_frechet(curve, lagging) == pytest.approx(4.0 * 2 / math.pi * math.sqrt(2), rel=0.3)
    assert divergence.equal_arc_frechet(curve, lagging) < divergence.FRECHET_SPACING


def test_the_equal_arc_frechet_of_parallel_lines_is_their_offset():
    assert divergence.equal_arc_frechet(line(50), line(80, offset=0.3)) == pytest.approx(0.3, abs=1e-9)


def test_cutting_a_path_at_an_arc_length_interpolates_its_end():
    cut = divergence.cut_at_arc_length(line(11), 2.5)
    assert cut[-1] == pytest.approx([2.5, 0.0]) and divergence.arc_length(cut)[-1] == pytest.approx(2.5)


def test_the_directed_hausdorff_distance_sees_a_detour_in_one_direction_only():
    straight = line(41)  # 0..40 m
    detour = np.array([[0, 0], [18, 0], [20, 3], [22, 0], [40, 0]], dtype=float)  # a 3 m bump
    assert divergence.directed_hausdorff(detour, straight) == pytest.approx(3.0, abs=1e-9)
    assert divergence.directed_hausdorff(straight, detour) == pytest.approx(2 * 3 / math.hypot(2, 3), abs=0.03)


def test_the_rest_overshoot_is_where_a_rolling_vehicle_stops_from_its_goal():
    rolling = np.concatenate([line(10), np.full((5, 2), [12.0, 0.0]) + np.linspace(0, 1e-5, 5)[:, None]])
    rolling[10:, 0] = 12.0
    assert divergence.rest_overshoot(rolling, arrival=8, goal=(8.0, 0.0, 0.0)) == pytest.approx(4.0)
    assert math.isnan(divergence.rest_overshoot(line(10), arrival=3, goal=(3.0, 0.0, 0.0)))  # never stops
    assert math.isnan(divergence.rest_overshoot(rolling, arrival=8, goal=(8.0, 0.0, 0.0), end=10))  # goal moved on


def test_a_jackknife_event_has_no_other_hav_in_its_text():
    from pj_core.events import Event, EventKind
    from pj_mujoco.harness.compare import event_text

    assert event_text(Event(7, 1, EventKind.JACKKNIFE), 1) == "jackknife@7"
    assert event_text(Event(9, 0, EventKind.FOOTPRINT, other=2), 2) == "footprint@9 (with 0)"
