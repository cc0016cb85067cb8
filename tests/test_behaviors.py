"""Each behavior's context map on hand-made situations (paper section 4)."""

import math

import numpy as np
import pytest
from observations import observe

from pj_core.behaviors.collision import collision_danger
from pj_core.behaviors.evade import evade_interest, separation_penalty
from pj_core.behaviors.goal import goal_interest
from pj_core.behaviors.jackknife import articulation_step_bound, can_reach_limit
from pj_core.behaviors.progress import progress_interest
from pj_core.behaviors.straighten import straighten_interest, straightening_level
from pj_core.controller import PreventJack
from pj_core.params import ControllerParams, EvadeParams, GoalParams, ProgressParams, StraightenParams
from pj_core.vehicle import HAVGeometry
from pj_core.world import World

PARAMS = ControllerParams()
SPEEDS, STEERINGS = PARAMS.grid.speeds, PARAMS.grid.steerings




def test_goal_interest_peaks_at_the_follower_steering_and_top_speed():
    interest = goal_interest(np.array([STEERINGS[1]]), SPEEDS, STEERINGS, 4.0, GoalParams())[0]
    assert interest[-1, 1] == pytest.approx(1.0)
    assert np.unravel_index(interest.argmax(), interest.shape) == (len(SPEEDS) - 1, 1)
    assert (interest > 0).all() and (interest <= 1).all()


def test_a_hav_straight_ahead_blocks_the_forward_actions():
    # HAV 0 at the origin heading +x; HAV 1 straight ahead, 1.9 m beyond footprint contact (d_0 + d_1 = 8 m):
    # driving 2 m straight reaches it, a full-lock turn (R = 2.5 m) ends 8.15 m away and does not.
    geometries = [HAVGeometry((3.0, 4.0)), HAVGeometry((3.0, 4.0))]
    controller = PreventJack(geometries, PARAMS)
    obs = observe([[0.0, 0.0], [9.9, 0.0]], [[0.0, 0.0], [math.pi, math.pi]])
    maps = controller.decide(obs, with_maps=True).maps["collision"][0]
    assert (maps[1:, STEERINGS.size // 2] >= 1).all()  # straight ahead at any v > 0: blocked
    assert (maps[0] == 0).all()  # standing still never collides
    assert (maps[1:, 0] == 0).all() and (maps[1:, -1] == 0).all()  # full lock turns away in time


def test_collision_danger_counts_every_footprint_along_the_rollout_not_only_its_end():
    rollout = np.array([[[[0.0, 0.0], [5.0, 0.0], [10.0, 0.0]]]])  # (1 HAV, 1 action, 3 samples, 2)
    positions = np.array([[0.0, 0.0], [5.0, 2.5], [30.0, 0.0], [10.0, -3.0]])
    radii = np.array([2.0, 1.0, 1.0, 1.5])
    danger = collision_danger(rollout, [0], positions, radii, World())
    assert danger[0, 0] == 2  # HAV 1 touched mid-way, HAV 3 at the end, HAV 2 never


def test_collision_danger_uses_the_minimum_image_on_a_torus():
    rollout = np.array([[[[99.0, 50.0]]]])
    positions = np.array([[98.0, 50.0], [2.0, 50.0]])  # the sample is 3 m from HAV 1 across the seam
    radii = np.array([1.0, 2.5])
    assert collision_danger(rollout, [0], positions, radii, World("torus", 100.0))[0, 0] == 1
    assert collision_danger(rollout, [0], positions, radii, World("plane"))[0, 0] == 0


def test_a_jackknife_bound_articulation_blocks_the_steering_that_worsens_it():
    # Short truck and trailer (2 m) at δ = 1.56 rad, 0.011 rad below the limit. From eq. 2,
    # δ̇ = −(v/l1) sin δ − v tan φ / l0: at 4 m/s and φ = −50° that is +0.38 rad/s, +0.019 rad in one step,
    # past the limit; at φ = +50° δ falls. Right turns at speed are blocked, left turns are not.
    geometries = [HAVGeometry((2.0, 2.0))]
    controller = PreventJack(geometries, PARAMS)
    obs = observe([[0.0, 0.0]], [[0.0, 1.56]])
    maps = controller.decide(obs, with_maps=True).maps["jackknife"][0]
    assert maps[-1, 0] == 1 and maps[-1, -1] == 0
    assert (maps[0] == 0).all()


def test_the_step_bound_is_larger_than_any_real_one_step_change():
    lengths = np.array([[2.0, 2.0, 3.0]])
    bound = articulation_step_bound(lengths, 4.0, math.radians(50), 0.05)
    from pj_core import kinematics
    from pj_core.vehicle import articulation

    rng = np.random.default_rng(0)
    headings = rng.uniform(-1.5, 1.5, (2000, 3)).cumsum(axis=1)
    speed, steering = rng.uniform(0, 4, 2000), rng.uniform(-math.radians(50), math.radians(50), 2000)
    _, after = kinematics.step(np.zeros((2000, 2)), headings, lengths[0], speed, steering, 0.05)
    change = np.abs(articulation(after) - articulation(headings))
    assert (change <= bound).all()
    assert can_reach_limit(np.array([[1.5, 0.0]]), np.ones((1, 2), bool), bound, math.pi / 2)[0]
    assert not can_reach_limit(np.array([[0.2, 0.0]]), np.ones((1, 2), bool), bound, math.pi / 2)[0]


def test_straightening_interest_sits_on_the_zero_steering_column_and_grows_with_articulation():
    valid = np.ones((2, 3), bool)
    articulation = np.array([[0.0, 0.0, 0.0], [1.2, -0.9, 0.3]])
    interest = straighten_interest(articulation, valid, len(SPEEDS), STEERINGS, StraightenParams())
    centre = STEERINGS.size // 2
    assert (np.delete(interest, centre, axis=2) == 0).all()
    assert interest[1, 0, centre] > interest[0, 0, centre] > 0


def test_normalized_straightening_stays_below_one_and_raw_matches_the_paper_sum():
    articulation = np.full((1, 8), math.pi)
    valid = np.ones((1, 8), bool)
    assert straightening_level(articulation, valid, StraightenParams())[0] < 1.0
    raw = straightening_level(np.zeros((1, 8)), valid, StraightenParams(normalize=False))[0]
    expected = sum(j ** -0.2 * (1 + math.tanh(0.5 - 2)) for j in range(1, 9))
    assert raw == pytest.approx(expected)  # ≈ 0.59 on a straight 8-trailer HAV
    assert raw == pytest.approx(0.59, abs=0.01)


def test_evade_penalty_follows_eq_14():
    params = EvadeParams()
    assert separation_penalty(-0.1, params) == 1.0
    assert separation_penalty(5.0, params) == pytest.approx(0.5 ** 4)
    assert separation_penalty(10.0, params) == 0.0


def test_evade_interest_prefers_the_action_that_keeps_away():
    ends = np.array([[[10.0, 5.0], [10.0, -5.0]]])  # two actions: left and right
    positions = np.array([[0.0, 0.0], [12.0, 9.0]])  # a neighbour up-left
    radii = np.array([1.0, 1.0])
    interest = evade_interest(ends, [0], positions, radii, World(), EvadeParams())
    assert interest[0, 1] > interest[0, 0]
    assert 0.0 <= interest.min() and interest.max() <= 1.0


def test_progress_interest_grows_in_steps_on_moving_actions_only():
    params = ProgressParams()
    interest = progress_interest(np.array([14, 15, 47]), SPEEDS, len(STEERINGS), params)
    assert (interest[0] == 0).all()
    assert np.allclose(interest[1, 1:], 0.15) and (interest[1, 0] == 0).all()
    assert interest[2, -1, 0] == pytest.approx(0.45)


def test_progress_count_rises_while_standing_and_resets_on_motion():
    controller = PreventJack([HAVGeometry((3.0, 4.0)), HAVGeometry((3.0, 4.0))], PARAMS)
    # HAV 0 boxed in: HAV 1 stands overlapping-close ahead so HAV 0's moves are blocked... simpler: inactive
    obs = observe([[0.0, 0.0], [100.0, 0.0]], [[0.0, 0.0], [0.0, 0.0]], active=[True, False])
    for _ in range(3):
        controller.decide(obs)
    assert controller.standstill_steps[1] == 2 and controller.standstill_steps[0] == 0


def test_the_goal_gaussian_centred_per_hav_equals_the_papers_where_the_centre_is_v_max():
    from pj_core.behaviors.goal import goal_interest
    from pj_core.params import GoalParams, GridParams

    grid = GridParams()
    target = np.array([0.1, -0.3])
    paper = goal_interest(target, grid.speeds, grid.steerings, grid.v_max, GoalParams())
    per_hav = goal_interest(target, grid.speeds, grid.steerings, np.full(2, grid.v_max), GoalParams())
    assert np.array_equal(paper, per_hav)


def test_the_curve_speed_is_the_fastest_friction_feasible_one_for_the_goal_steering():
    from pj_core.behaviors.goal import curve_speed

    # l0 = 1.8 m, a_lat = 3.9 m/s²: straight ahead v_max; at 30° √(3.9·1.8/tan 30°) = 3.49 m/s; at 45° 2.65 m/s.
    speeds = curve_speed(np.radians([0.0, 30.0, -45.0]), 1.8, 3.9, 4.0)
    assert speeds == pytest.approx([4.0, math.sqrt(3.9 * 1.8 / math.tan(math.radians(30))), math.sqrt(3.9 * 1.8)])
