"""The Dubins planner (pj_core.dubins): end poses, lengths, words, sampling."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from pj_core.dubins import WORDS, DubinsPath, plan, plan_all
from pj_core.vehicle import wrap_angle

END_TOLERANCE = 1e-9
"""[m] and [rad]: the end pose is closed-form arithmetic on O(10 m) numbers, exact to ~1e-13."""

START = (0.0, 0.0, 0.0)
RADIUS = 1.0

WORD_CASES = {
    # goal pose from START with RADIUS = 1 for which the word is the unique shortest
    "LSL": (0.0, 20.0, math.pi),  # U-turn to the left
    "RSR": (0.0, -20.0, math.pi),  # U-turn to the right
    "LSR": (0.0, 20.0, 0.0),  # move over to the left, same heading
    "RSL": (0.0, -20.0, 0.0),  # move over to the right, same heading
    "LRL": (0.5, -1.0, math.pi),  # turn around close by: three arcs
    "RLR": (0.5, 1.0, math.pi),
}


def pose_error(a, b) -> float:
    """Largest of |Δx|, |Δy|, |wrapped Δheading|."""
    return max(abs(a[0] - b[0]), abs(a[1] - b[1]), abs(float(wrap_angle(a[2] - b[2]))))


@pytest.mark.parametrize("word", WORDS)
def test_each_word_is_the_shortest_on_its_hand_picked_case(word):
    path = plan(START, WORD_CASES[word], RADIUS)
    assert path.word == word
    others = [p.length for w, p in plan_all(START, WORD_CASES[word], RADIUS).items() if w != word]
    assert path.length < min(others) - 1e-6


@pytest.mark.parametrize("word", WORDS)
def test_every_feasible_path_ends_exactly_at_the_goal(word):
    goal = WORD_CASES[word]
    paths = plan_all(START, goal, RADIUS)
    assert {"LSL", "RSR"} <= set(paths)
    for path in paths.values():
        assert pose_error(path.sample(0.05)[-1, :3], goal) < END_TOLERANCE
        assert pose_error(path.end, goal) < END_TOLERANCE


@pytest.mark.parametrize("word", WORDS)
def test_arcs_have_the_radius_and_straights_do_not_turn(word):
    path = plan(START, WORD_CASES[word], 2.5)
    samples = path.sample(0.01)
    s, heading = samples[:, 3], samples[:, 2]
    rate = np.diff(heading) / np.diff(s)  # dΘ/ds = σ / R on each segment
    middle = 0.5 * (s[1:] + s[:-1])
    bounds = np.cumsum((0.0, *path.segment_lengths))
    for k, letter in enumerate(word):
        inside = (middle > bounds[k] + 0.02) & (middle < bounds[k + 1] - 0.02)
        expected = {"L": 1 / 2.5, "S": 0.0, "R": -1 / 2.5}[letter]
        np.testing.assert_allclose(rate[inside], expected, atol=1e-9)


@pytest.mark.parametrize("word", WORDS)
def test_positions_follow_the_headings(word):
    """Integrating (cos Θ, sin Θ) ds along the samples reproduces the closed-form positions."""
    path = plan((1.0, -2.0, 0.7), WORD_CASES[word], 1.5)
    samples = path.sample(0.001)
    ds = np.diff(samples[:, 3])
    mid_heading = 0.5 * (samples[1:, 2] + samples[:-1, 2])
    # midpoint rule on a chord: error per step ds³/(24 R²), about 1e-9 m over the whole path
    x = samples[0, 0] + np.concatenate([[0.0], np.cumsum(ds * np.cos(mid_heading))])
    y = samples[0, 1] + np.concatenate([[0.0], np.cumsum(ds * np.sin(mid_heading))])
    np.testing.assert_allclose(x, samples[:, 0], atol=1e-6)
    np.testing.assert_allclose(y, samples[:, 1], atol=1e-6)


def test_samples_are_continuous_and_end_at_the_end():
    step = 0.25
    path = plan((3.0, 4.0, -2.0), (-6.0, 1.0, 2.5), 3.0)
    samples = path.sample(step)
    gaps = np.hypot(np.diff(samples[:, 0]), np.diff(samples[:, 1]))
    assert gaps.max() <= step + 1e-12
    assert np.abs(np.diff(samples[:, 2])).max() <= step / 3.0 + 1e-12  # continuous, not wrapped
    assert samples[0, 3] == 0.0 and samples[-1, 3] == path.length
    np.testing.assert_allclose(samples[0, :3], (3.0, 4.0, -2.0))
    assert np.all(np.diff(samples[:, 3]) > 0)


def test_pose_at_is_vectorized_and_refuses_arc_lengths_off_the_path():
    path = plan(START, WORD_CASES["LSR"], RADIUS)
    s = np.linspace(0.0, path.length, 7)
    assert path.pose_at(s).shape == (7, 3)
    assert path.pose_at(s.reshape(7, 1)).shape == (7, 1, 3)
    np.testing.assert_allclose(path.pose_at(s[3]), path.pose_at(s)[3])
    with pytest.raises(ValueError, match="path length"):
        path.pose_at(path.length + 0.1)


def test_a_zero_length_path_samples_to_its_start():
    path = plan((1.0, 2.0, 0.5), (1.0, 2.0, 0.5 + 2 * math.pi), 4.0)
    assert path.length == 0.0
    samples = path.sample(0.1)
    assert samples.shape == (2, 4)
    np.testing.assert_allclose(samples[:, :3], [(1.0, 2.0, 0.5)] * 2)


def test_a_goal_straight_ahead_is_one_straight_segment():
    path = plan((0.0, 0.0, 0.3), (10 * math.cos(0.3), 10 * math.sin(0.3), 0.3), 5.0)
    assert path.length == pytest.approx(10.0, abs=1e-9)
    assert path.segment_lengths[0] == pytest.approx(0.0, abs=1e-9)


@pytest.mark.parametrize("radius", [0.0, -1.0, math.nan, math.inf, "a"])
def test_a_bad_radius_is_refused_by_name(radius):
    with pytest.raises(ValueError, match="radius"):
        plan(START, (1.0, 1.0, 0.0), radius)


@pytest.mark.parametrize(("name", "start", "goal"), [
    ("start", (math.nan, 0.0, 0.0), (1.0, 1.0, 0.0)),
    ("goal", START, (1.0, math.inf, 0.0)),
    ("goal", START, (1.0, 1.0)),
    ("start", None, (1.0, 1.0, 0.0)),
])
def test_a_bad_pose_is_refused_by_name(name, start, goal):
    with pytest.raises(ValueError, match=f"^{name} "):
        plan_all(start, goal, RADIUS)


def test_a_path_refuses_an_unknown_word():
    with pytest.raises(ValueError, match="word"):
        DubinsPath(START, 1.0, "SSS", (1.0, 1.0, 1.0))


coordinate = st.floats(-50.0, 50.0, allow_nan=False)
angle = st.floats(-4 * math.pi, 4 * math.pi, allow_nan=False)


@settings(max_examples=300, deadline=None)
@given(start=st.tuples(coordinate, coordinate, angle), goal=st.tuples(coordinate, coordinate, angle),
       radius=st.floats(0.1, 20.0))
def test_plan_always_ends_at_the_goal_and_is_no_shorter_than_the_distance(start, goal, radius):
    paths = plan_all(start, goal, radius)
    best = plan(start, goal, radius)
    scale = 1.0 + max(map(abs, (*start[:2], *goal[:2])))
    for path in paths.values():
        assert pose_error(path.end, goal) < 1e-9 * scale * max(1.0, 1.0 / radius)
    assert best.length == min(path.length for path in paths.values())
    assert best.length >= math.hypot(goal[0] - start[0], goal[1] - start[1]) - 1e-9 * scale
