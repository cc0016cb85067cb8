"""Kinematics (eq. 1-2) against a fine-step reference integrator, and the geometry of a HAV."""

import math

import numpy as np
import pytest

from pj_core import kinematics
from pj_core.vehicle import HAVGeometry, articulation, axle_positions, chains_intersect, is_jackknifed


def reference_step(rear_axle, headings, lengths, speed, steering, dt, h=1e-4):
    """RK4 on the full state (x1, y1, Θ0..ΘN) of eq. 1-2 with a 0.1 ms step: the ground truth."""
    position, headings = np.array(rear_axle, float), np.array(headings, float)

    def rates(position, headings):
        heading_rates, _ = kinematics.derivatives(headings, lengths, speed, steering)
        return speed * np.array([math.cos(headings[0]), math.sin(headings[0])]), heading_rates

    for _ in range(round(dt / h)):
        a1, b1 = rates(position, headings)
        a2, b2 = rates(position + h / 2 * a1, headings + h / 2 * b1)
        a3, b3 = rates(position + h / 2 * a2, headings + h / 2 * b2)
        a4, b4 = rates(position + h * a3, headings + h * b3)
        position = position + h / 6 * (a1 + 2 * a2 + 2 * a3 + a4)
        headings = headings + h / 6 * (b1 + 2 * b2 + 2 * b3 + b4)
    return position, headings


@pytest.mark.parametrize("steering", [-0.8, 0.0, 0.6])
def test_one_control_step_matches_a_fine_step_reference(steering):
    lengths = np.array([3.0, 2.0, 5.0, 2.0, 11.0])
    headings = np.array([0.3, 1.3, 0.8, -0.2, 0.5])  # δ up to 1 rad, 2 m trailers
    position, after = kinematics.step([1.0, 2.0], headings, lengths, 4.0, steering, 0.05)
    ref_position, ref_after = reference_step([1.0, 2.0], headings, lengths, 4.0, steering, 0.05)
    # Plain Euler is off by ~2e-3 rad here; we require three orders of magnitude better.
    assert np.abs(after - ref_after).max() < 1e-6
    assert np.abs(position - ref_position).max() < 1e-9


def test_a_long_run_stays_on_the_reference_to_a_thousandth_of_a_radian():
    lengths = np.array([4.0, 2.0, 6.0, 3.0])
    headings = np.zeros(4)
    ref = (np.zeros(2), headings)
    state = (np.zeros(2), headings)
    for k in range(100):  # 5 s of a slalom
        steering = 0.7 * math.sin(k / 10)
        state = kinematics.step(*state, lengths, 4.0, steering, 0.05)
        ref = reference_step(*ref, lengths, 4.0, steering, 0.05, h=5e-4)
    assert np.abs(state[1] - ref[1]).max() < 1e-3
    assert np.abs(state[0] - ref[0]).max() < 1e-6


def test_the_truck_drives_an_exact_circle_at_constant_steering():
    l0, steering = 3.0, 0.4
    radius = l0 / math.tan(steering)
    position, headings = np.zeros(2), np.zeros(2)
    for _ in range(200):
        position, headings = kinematics.step(position, headings, [l0, 5.0], 2.0, steering, 0.05)
    centre = np.array([0.0, radius])
    assert np.linalg.norm(position - centre) == pytest.approx(radius, abs=1e-9)


def test_straight_driving_removes_an_initial_articulation():
    headings = np.array([0.0, 0.6, -0.4])
    _, after = kinematics.step(np.zeros(2), headings, [3.0, 4.0, 5.0], 4.0, 0.0, 20.0, substeps=400)
    assert np.abs(articulation(after)).max() < 1e-3


def test_standing_still_changes_nothing():
    headings = np.array([0.1, 0.9, -0.4])
    position, after = kinematics.step([5.0, 6.0], headings, [3.0, 4.0, 5.0], 0.0, 0.5, 0.05)
    assert np.array_equal(position, [5.0, 6.0]) and np.allclose(after, headings)


def test_step_broadcasts_over_actions_and_havs():
    lengths = np.array([[3.0, 4.0, 5.0], [6.0, 2.0, 2.0]])[:, None, :]
    headings = np.zeros((2, 7, 3))
    speed = np.linspace(0, 4, 7)[None, :].repeat(2, 0)
    steering = np.full((2, 7), 0.3)
    position, after = kinematics.step(np.zeros((2, 7, 2)), headings, lengths, speed, steering, 0.05)
    single = kinematics.step(np.zeros(2), np.zeros(3), [6.0, 2.0, 2.0], 4.0, 0.3, 0.05)
    assert position.shape == (2, 7, 2) and after.shape == (2, 7, 3)
    assert np.allclose(after[1, -1], single[1]) and np.allclose(position[1, -1], single[0])


def test_geometry_gives_the_paper_radius_and_minimum_turning_radius():
    geometry = HAVGeometry((4.0, 3.0, 5.0))
    assert geometry.collision_radius == 8.0  # max(l0, Σ lj), eq. 5
    assert geometry.min_turning_radius == pytest.approx(math.sqrt(16 + 9 + 25))
    assert HAVGeometry((12.0, 3.0)).collision_radius == 12.0


@pytest.mark.parametrize("lengths, match", [
    ((4.0, 0.0), r"lengths\[1\]"), ((4.0, -2.0), r"lengths\[1\]"), ((float("nan"), 2.0), r"lengths\[0\]"),
    ((4.0,), "at least one trailer"), ((4.0,) + (2.0,) * 11, "at most 10"),
])
def test_impossible_geometries_are_refused_naming_the_field(lengths, match):
    with pytest.raises(ValueError, match=match):
        HAVGeometry(lengths)


def test_axles_lie_one_wheelbase_apart_behind_each_other():
    headings = np.array([0.0, math.pi / 2, math.pi])
    axles = axle_positions([0.0, 0.0], headings, [2.0, 3.0, 4.0])
    assert np.allclose(axles, [[2, 0], [0, 0], [0, -3], [4, -3]])


def test_jackknife_is_flagged_only_beyond_the_limit():
    assert not is_jackknifed([0.0, math.pi / 2 - 1e-6], math.pi / 2)
    assert is_jackknifed([0.0, math.pi / 2 + 1e-6], math.pi / 2)
    assert not is_jackknifed([3.0, -3.0], math.pi / 2)  # wraps: δ = −6 + 2π ≈ 0.28 rad
    assert not is_jackknifed([0.0, 2.0], math.pi / 2, valid=[False])


def test_crossing_chains_intersect_and_parallel_ones_do_not():
    a = np.array([[0.0, 0.0], [4.0, 0.0], [8.0, 0.0]])
    assert chains_intersect(a, np.array([[2.0, -1.0], [2.0, 1.0]]))
    assert not chains_intersect(a, a + [0.0, 0.5])
    assert chains_intersect(a, np.array([[8.0, 0.0], [9.0, 3.0]]))  # touching counts
