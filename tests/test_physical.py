"""The physical controller (ours, opt-in: `ControllerParams.physical`) on hand-made situations, and the
paper's baseline left bit for bit as it was."""

import dataclasses
import hashlib
import json
import math

import numpy as np
import pytest
from observations import observe

from pj_app.scenarios import find as find_scenario
from pj_core.behaviors.braking import clearance_danger
from pj_core.behaviors.jackknife import predicted_jackknife_danger
from pj_core.controller import Decision, PreventJack
from pj_core.params import (
    PRESET_DIR,
    ControllerParams,
    GridParams,
    JackknifeParams,
    PhysicalParams,
    VehicleLimits,
    load_preset,
    save_preset,
)
from pj_core.run import FleetState, RunMonitor, RunParams
from pj_core.scenario_random import random_scenario
from pj_core.twin import Twin
from pj_core.vehicle import HAVGeometry

PHYSICAL = load_preset("physical")
LIMITS = PHYSICAL.physical
SPEEDS, STEERINGS = PHYSICAL.grid.speeds, PHYSICAL.grid.steerings
STRAIGHT = STEERINGS.size // 2
TRUCK = HAVGeometry((4.0, 6.0))  # d_i = 6 m




def moving_at(controller, obs, velocities):
    """Give the controller a previous observation and last speeds as if each HAV drove at `velocities`."""
    velocities = np.asarray(velocities, float)
    controller.previous_positions = obs.rear_axle - velocities * controller.params.dt
    controller.last_speed = np.hypot(velocities[:, 0], velocities[:, 1])


def braking_distance(v, limits=LIMITS):
    return v * limits.braking_latency + v ** 2 / (2 * limits.braking_deceleration)


# -- the baseline stays what the studies measured -------------------------------------------------------

def trace_digest(trace):
    digest = hashlib.sha256()
    for name in sorted(trace):
        column = np.ascontiguousarray(trace[name])
        digest.update(name.encode())
        digest.update(str(column.dtype).encode())
        digest.update(column.tobytes())
    return digest.hexdigest()


def test_the_baseline_decisions_are_bit_identical_to_before_the_physical_controller():
    # SHA-256 of every trace column, recorded at 6ea17a0 before any of this was written.
    random_run = Twin(random_scenario(5, 0.12, seed=3), ControllerParams(), RunParams(max_steps=1500)).run()
    assert trace_digest(random_run.trace) == "9fc48427cc3f3d0dcbb83d87499c546b840189164fbe3d4b60a23419c7986ce5"
    shipped = Twin(find_scenario("three-havs"), load_preset("baggage-tractor"), RunParams(max_steps=1500)).run()
    assert trace_digest(shipped.trace) == "15418df7939f445ccf4459eaf46641d7b249a91439f416967e9f714610aa6349"


@pytest.mark.parametrize("name, digest", [
    ("baseline", "a2dfadee2ae1ad2770d1c54ac6e892855a0f9ac49ddd153aa98dc0f52732c6d7"),
    ("baggage-tractor", "a00ba8b8d2b9d9d916fdc1e3ee8b0fe5ccd8a9c73af68e05beb539618a99afe2"),
    ("paper-eq7", "b1851b8d85b117f61295ee71bd11b5140fd65e6e238fa4878a9ce36f85f9e64a"),
    ("tuned", "f3f89649c0816f6183be58fdbfb3dc73bcf3204a35947f519462cb50e1cce340"),
])
def test_the_earlier_presets_keep_the_parameter_dict_that_run_ids_hash(name, digest):
    data = load_preset(name).to_dict()
    assert "physical" not in data
    assert hashlib.sha256(json.dumps(data, sort_keys=True).encode()).hexdigest() == digest


# -- parameters and the preset ---------------------------------------------------------------------------

def test_the_physical_preset_is_the_baggage_tractor_preset_plus_the_physical_part_an_odd_grid_and_a_wider_evade_band(
        tmp_path):
    base, physical = load_preset("baggage-tractor").to_dict(), PHYSICAL.to_dict()
    assert physical.pop("physical") == dataclasses.asdict(LIMITS)
    assert physical.pop("grid")["n_phi_int"] == 41 and base.pop("grid")["n_phi_int"] == 40
    evade, base_evade = physical.pop("evade"), base.pop("evade")
    assert evade.pop("band") == 25.0 and base_evade.pop("band") == 10.0 and evade == base_evade
    assert physical == base
    save_preset(PHYSICAL, tmp_path / "again.json", "round trip")
    assert load_preset(tmp_path / "again.json") == PHYSICAL
    assert ControllerParams.from_dict(PHYSICAL.to_dict()) == PHYSICAL
    assert (PRESET_DIR / "physical.json").is_file()


def test_the_preset_values_are_the_shipped_tractors_numbers():
    assert LIMITS.steering_rate == pytest.approx(math.radians(35.0))  # pj_mujoco ActuatorLimits.steering_rate
    assert LIMITS.lateral_acceleration == pytest.approx(0.5 * 0.8 * 9.81)  # half of μ g, μ = 0.8
    assert LIMITS.articulation_limit <= math.radians(80.0)  # the carts' turntable stops


def test_an_odd_upsampled_steering_grid_has_straight_ahead_as_an_action_and_the_baseline_keeps_40():
    assert GridParams().n_phi_int == 40
    assert 0.0 in PreventJack([TRUCK], PHYSICAL).grid.fine_steerings
    assert 0.0 not in PreventJack([TRUCK], ControllerParams()).grid.fine_steerings


@pytest.mark.parametrize("field, value", [("braking_deceleration", 0.0), ("braking_latency", -0.1),
                                          ("steering_rate", math.inf), ("articulation_limit", 4.0),
                                          ("lateral_acceleration", -1.0), ("prediction_distance", 0.0)])
def test_a_bad_physical_parameter_is_a_one_line_error_naming_it(field, value):
    with pytest.raises(ValueError, match=f"PhysicalParams.{field} must be") as error:
        PhysicalParams(**{field: value})
    assert "\n" not in str(error.value)


def test_per_vehicle_limits_need_the_physical_controller_and_one_per_hav():
    limits = LIMITS.limits
    with pytest.raises(ValueError, match="params.physical"):
        PreventJack([TRUCK], ControllerParams(), limits=[limits])
    with pytest.raises(ValueError, match="one VehicleLimits per HAV"):
        PreventJack([TRUCK, TRUCK], PHYSICAL, limits=[limits])


# -- collision prevention over the braking distance -----------------------------------------------------

def collision_map(gap, params=PHYSICAL, limits=None, speed=4.0):
    """HAV 0 driving +x at `speed`; HAV 1 standing (arrived) straight ahead, footprints `gap` apart."""
    controller = PreventJack([TRUCK, TRUCK], params, limits=limits)
    obs = observe([[0.0, 0.0], [12.0 + gap, 0.0]], [[0.0, 0.0], [0.0, 0.0]], active=[True, False])
    if params.physical is not None:
        moving_at(controller, obs, [[speed, 0.0], [0.0, 0.0]])
    return controller.decide(obs, with_maps=True).maps["collision"][0]


def test_a_train_at_4_m_s_is_blocked_at_its_braking_distance_and_clearance_not_at_2_m():
    reach = braking_distance(4.0) + LIMITS.clearance  # 0.3 s · 4 m/s + 16 / 3 m + 2 m = 8.53 m
    assert collision_map(reach - 0.1)[-1, STRAIGHT] == 1
    assert collision_map(reach + 0.1)[-1, STRAIGHT] == 0
    assert collision_map(2.5, params=load_preset("baggage-tractor"))[-1, STRAIGHT] == 0  # the paper's 2 m
    without = PHYSICAL.replace("physical.clearance", 0.0)
    assert collision_map(braking_distance(4.0) + 0.1, params=without)[-1, STRAIGHT] == 0


def test_a_slower_action_is_blocked_later_and_standing_never():
    # 2 m/s from standstill: 0.6 + 4/3 + 2 = 3.93 m
    gap = braking_distance(2.0) + LIMITS.clearance + 0.1
    speeds = list(SPEEDS)
    danger = collision_map(gap, speed=0.0)
    assert danger[speeds.index(2.0), STRAIGHT] == 0 and danger[speeds.index(3.0), STRAIGHT] == 1
    assert (danger[0] == 0).all()


def abeam_collision_map(beyond, params=PHYSICAL):
    """HAV 0 (l0 = 4 m, standing, steering straight) with HAV 1 standing abeam on its right, `beyond` metres
    beyond footprint contact."""
    controller = PreventJack([TRUCK, TRUCK], params)
    obs = observe([[0.0, 0.0], [0.0, -(12.0 + beyond)]], [[0.0, 0.0], [0.0, 0.0]], active=[True, False])
    moving_at(controller, obs, [[0.0, 0.0], [0.0, 0.0]])
    return controller.decide(obs, with_maps=True).maps["collision"][0]


def test_inside_the_clearance_only_actions_that_come_to_rest_further_away_are_allowed():
    # 1 m beyond contact, inside the 2 m clearance: the sharp right turns at 3 and 4 m/s (toward HAV 1) come
    # to rest closer than now and are blocked; straight on, left, and the slow right turns end further away.
    speeds, right = list(SPEEDS), 0
    inside = abeam_collision_map(1.0)
    assert (inside[[speeds.index(3.0), speeds.index(4.0)], right] == 1).all()
    assert inside.sum() == 2
    assert (abeam_collision_map(1.0, PHYSICAL.replace("physical.clearance", 0.0)) == 0).all()  # no contact
    assert (abeam_collision_map(3.0) == 0).all()  # outside the clearance all along


def test_the_clearance_rule_blocks_contact_always_and_closeness_unless_the_action_leads_away():
    gaps = np.array([[[-0.1], [0.5], [0.5], [2.5]]])  # (k=1, A=4, H=1) smallest separations along the rollouts
    rest = np.array([[[3.0], [1.5], [0.5], [2.5]]])  # where each comes to rest
    danger = clearance_danger(gaps, rest, np.array([[1.0]]), clearance=2.0)
    assert danger.tolist() == [[1.0, 0.0, 1.0, 0.0]]
    assert clearance_danger(gaps, rest, np.array([[1.0]]), clearance=0.0).tolist() == [[1.0, 0.0, 0.0, 0.0]]


def test_before_any_velocity_is_known_the_others_may_be_coming_at_full_speed():
    # Two HAVs standing face to face 5 m apart at the first step: each might be driving at the other, so
    # neither starts toward it (in the twin, seed 83 of the avoid-jack study overlapped this way at step 18;
    # with the rule it deadlocks at step 27 with no overlap, two HAVs face to face inside their braking reach).
    obs = observe([[0.0, 0.0], [17.0, 0.0]], [[0.0, 0.0], [math.pi, math.pi]],
                  goals=[[300.0, 0.0, 0.0], [-300.0, 0.0, math.pi]])
    controller = PreventJack([TRUCK, TRUCK], PHYSICAL)
    first = controller.decide(obs, with_maps=True)
    assert (first.maps["collision"][:, 1:, STRAIGHT] == 1).all() and (first.speed == 0).all()
    assert not first.moving_blocked.any()  # a wait for the first velocity estimate, not a deadlock
    second = controller.decide(obs, with_maps=True)  # both stood: their velocities are now known to be 0
    assert (second.maps["collision"][:, 1, STRAIGHT] == 0).all()


def test_a_hav_with_weaker_brakes_of_its_own_is_blocked_earlier():
    weak = VehicleLimits(braking_deceleration=1.0, braking_latency=0.3, steering_rate=math.radians(35.0),
                         lateral_acceleration=3.924, articulation_limit=math.radians(75.0))
    gap = braking_distance(4.0) + LIMITS.clearance + 0.5  # free with 1.5 m/s², not with 1.0 m/s² (8 + 1.2 + 2 m)
    assert collision_map(gap)[-1, STRAIGHT] == 0
    assert collision_map(gap, limits=[weak, LIMITS.limits])[-1, STRAIGHT] == 1


def head_on_blocked(gap, closing_motion, others_brake=True):
    params = PHYSICAL.replace("physical.closing_motion", closing_motion).replace("physical.others_brake",
                                                                                 others_brake)
    controller = PreventJack([TRUCK, TRUCK], params)
    obs = observe([[0.0, 0.0], [12.0 + gap, 0.0]], [[0.0, 0.0], [math.pi, math.pi]],
                  goals=[[300.0, 0.0, 0.0], [-300.0, 0.0, math.pi]])
    moving_at(controller, obs, [[4.0, 0.0], [-4.0, 0.0]])
    collision = controller.decide(obs, with_maps=True).maps["collision"]
    return collision[:, -1, STRAIGHT] > 0


def test_two_havs_head_on_are_each_blocked_earlier_when_the_others_motion_is_foreseen():
    # Without it each sees the other standing: blocked within 6.53 + 2 m. With it the other's footprint
    # sweeps the other's own braking reach, 6.53 m more: blocked within 15.1 m. Swept along its velocity
    # over this HAV's whole horizon instead (`others_brake` off): 4 m/s · 2.97 s = 11.9 m, within 20.4 m.
    assert head_on_blocked(10.0, closing_motion=True).all()
    assert not head_on_blocked(10.0, closing_motion=False).any()
    assert head_on_blocked(8.0, closing_motion=False).all()
    assert not head_on_blocked(15.5, closing_motion=True).any()
    assert head_on_blocked(15.5, closing_motion=True, others_brake=False).all()
    assert not head_on_blocked(20.8, closing_motion=True, others_brake=False).any()


# -- goal slowdown, friction, braking with the steering kept ------------------------------------------------

def test_the_goal_slowdown_caps_the_speed_near_a_goal():
    obs = observe([[0.0, 0.0]], [[0.0, 0.0]], goals=[[2.0, 0.0, 0.0]])
    cap = math.sqrt(2 * LIMITS.braking_deceleration * 2.0)  # 2.45 m/s at 2 m
    decision = PreventJack([TRUCK], PHYSICAL).decide(obs, with_maps=True)
    assert 0 < decision.speed[0] <= cap
    assert (decision.maps["goal_speed"][0][SPEEDS > cap] == 1).all()
    assert (decision.maps["goal_speed"][0][SPEEDS <= cap] == 0).all()
    assert PreventJack([TRUCK], load_preset("baggage-tractor")).decide(obs).speed[0] > cap


def test_an_action_beyond_the_friction_limit_is_blocked():
    # l0 = 4 m: v² tan|φ| / l0 = 4.77 m/s² at (4 m/s, 50°) > 3.92; 1.86 at (4 m/s, 25°); 1.19 at (2 m/s, 50°).
    obs = observe([[0.0, 0.0]], [[0.0, 0.0]])
    friction = PreventJack([TRUCK], PHYSICAL).decide(obs, with_maps=True).maps["friction"][0]
    speeds, steerings = list(SPEEDS), list(np.round(np.degrees(STEERINGS)))
    assert friction[speeds.index(4.0), steerings.index(50)] == 1
    assert friction[speeds.index(4.0), steerings.index(-50)] == 1
    assert friction[speeds.index(4.0), steerings.index(25)] == 0
    assert friction[speeds.index(2.0), steerings.index(50)] == 0


def blocked_all_round(params=PHYSICAL):
    """HAV 0 with HAV 1 standing 0.2 m beyond footprint contact ahead: every moving action is blocked."""
    controller = PreventJack([TRUCK, TRUCK], params)
    obs = observe([[0.0, 0.0], [12.2, 0.0]], [[0.0, 0.0], [0.0, 0.0]], active=[True, False])
    controller.previous_positions = obs.rear_axle.copy()  # not the first step: both known to stand
    return controller, obs


def test_with_every_moving_action_blocked_the_hav_brakes_and_keeps_its_steering():
    controller, obs = blocked_all_round()
    controller.last_steering = controller.escape_steering = np.array([0.3, 0.0])
    decision = controller.decide(obs)
    assert decision.moving_blocked[0]
    assert decision.speed[0] == 0 and decision.steering[0] == 0.3
    baseline = PreventJack([TRUCK, TRUCK], ControllerParams()).decide(obs)
    assert baseline.moving_blocked[0] and baseline.steering[0] != 0.3


def test_braking_while_the_steering_still_ramps_follows_the_escape_that_was_checked():
    # The last moving action aimed at φ = 0.5 rad and was checked with the steering ramping there; the
    # steering stands at 0.3 rad. Braking keeps ramping toward 0.5 at φ̇^max, at a_b.
    controller, obs = blocked_all_round()
    controller.last_steering, controller.escape_steering = np.array([0.3, 0.0]), np.array([0.5, 0.0])
    controller.last_speed = np.array([2.0, 0.0])
    decision = controller.decide(obs)
    assert decision.steering[0] == pytest.approx(0.3 + LIMITS.steering_rate * PHYSICAL.dt)
    assert decision.speed[0] == pytest.approx(2.0 - LIMITS.braking_deceleration * PHYSICAL.dt)


def test_a_random_fleet_that_overlapped_when_braking_kept_the_current_steering_no_longer_does():
    # Seed 6 at a_b = 1 m/s²: with the current steering kept while braking the footprints met at step 421.
    params = PHYSICAL.replace("physical.braking_deceleration", 1.0)
    scenario = random_scenario(2, 0.12, world="torus", seed=6)
    result = Twin(scenario, params, RunParams(max_steps=450)).run(record_trace=False)
    assert result.summary["collision_events"] == 0 and result.summary["chain_collision_events"] == 0


def test_commands_are_shaped_to_the_braking_deceleration_and_the_steering_rate():
    controller = PreventJack([TRUCK], PHYSICAL)
    obs = observe([[0.0, 0.0]], [[0.0, 0.0]], goals=[[60.0, 60.0, math.pi / 2]])  # wants a left turn
    controller.last_speed, controller.last_steering = np.array([4.0]), np.array([-0.5])
    decision = controller.decide(obs)
    assert decision.steering[0] == pytest.approx(-0.5 + LIMITS.steering_rate * PHYSICAL.dt)
    assert decision.speed[0] >= 4.0 - LIMITS.braking_deceleration * PHYSICAL.dt - 1e-12


# -- jackknife under the steering-rate limit ------------------------------------------------------------------

def test_the_rate_limited_jackknife_check_blocks_a_full_lock_reversal_that_the_one_step_check_allows():
    # At full left lock (κ = tan 50° / 4 m) with δ_1 = −70°: dδ_1/ds = −sin δ_1 / l1 − κ = 0.16 − 0.30 < 0,
    # so |δ_1| grows until the steering has ramped past tan φ = l0 sin|δ_1| / l1 (≈ 32°), 0.5 s away at
    # 35 °/s: 2 m, past 75°. One step of instant full right lock makes δ_1 fall at once.
    limit = LIMITS.articulation_limit
    obs = observe([[0.0, 0.0]], [[0.0, math.radians(-70.0)]])
    physical = PreventJack([TRUCK], PHYSICAL)
    physical.last_steering = np.array([PHYSICAL.grid.phi_max])
    one_step = PreventJack([TRUCK], ControllerParams(jackknife=JackknifeParams(limit=limit)))
    full_right = (-1, 0)
    assert physical.decide(obs, with_maps=True).maps["jackknife"][0][full_right] == 1
    assert one_step.decide(obs, with_maps=True).maps["jackknife"][0][full_right] == 0


def test_a_joint_beyond_the_limit_may_straighten_but_not_articulate_further():
    headings = np.array([[0.0, math.radians(-80.0)]])  # δ_1 = −80°, past 75°
    lengths = np.array([[4.0, 6.0]])
    limits = tuple(np.array([x]) for x in (1.5, 0.3, math.radians(35.0), math.radians(75.0)))
    action = lambda phi: (np.array([[4.0]]), np.array([[phi]]))  # noqa: E731
    straighten = predicted_jackknife_danger(headings, lengths, np.ones((1, 1), bool), *action(-0.87),
                                            np.array([-0.87]), limits, 9)
    worsen = predicted_jackknife_danger(headings, lengths, np.ones((1, 1), bool), *action(0.87),
                                        np.array([0.87]), limits, 9)
    assert straighten[0, 0] == 0 and worsen[0, 0] == 1


# -- the run judge ---------------------------------------------------------------------------------------

def test_a_deadlock_is_judged_on_physical_motion_not_on_the_command():
    scenario = random_scenario(2, 0.12, seed=0)
    monitor = RunMonitor(scenario, ControllerParams(), RunParams())
    state = FleetState(scenario)
    n = len(scenario.havs)
    blocked = Decision(speed=np.full(n, 0.5), steering=np.zeros(n), blocked=np.ones((n, 5, 5), bool),
                       moving_blocked=np.ones(n, bool), replanned=np.zeros(n, bool),
                       rechecked_failed=np.zeros(n, bool), cross_track_error=np.zeros(n),
                       heading_error=np.zeros(n), goal_steering=np.zeros(n), evading=np.zeros(n, bool))
    assert monitor.judge(1, state, blocked, driven=np.full(n, 0.01)) is None  # still rolling
    assert monitor.judge(2, state, blocked, driven=np.full(n, 5e-4)) == "deadlock"  # commanded, not moving


def test_the_physical_preset_drives_a_random_fleet_in_the_twin_without_a_safety_event():
    result = Twin(random_scenario(2, 0.12, seed=0), PHYSICAL, RunParams(max_steps=1500)).run(record_trace=False)
    summary = result.summary
    assert summary["collision_events"] == 0 and summary["jackknife_events"] == 0
    assert all(hav["distance"] > 10 for hav in summary["havs"])


def test_a_retired_field_loads_at_its_off_value_and_any_other_value_is_a_one_line_error():
    # escape_distance (an experiment that was not kept): study folders written while it existed hold 0.0.
    data = PHYSICAL.to_dict()
    data["physical"]["escape_distance"] = 0.0
    assert ControllerParams.from_dict(data) == PHYSICAL
    data["physical"]["escape_distance"] = 4.0
    with pytest.raises(ValueError, match=r"ControllerParams.physical.escape_distance was removed; only its off "
                                         r"value 0.0 still loads, got 4.0") as error:
        ControllerParams.from_dict(data)
    assert "\n" not in str(error.value)


def test_a_study_design_written_with_a_retired_field_at_its_off_value_compares_equal_to_one_written_now():
    from pj_core.params import without_retired

    now = {"params": {"physical": PHYSICAL.to_dict()}, "max_steps": 10}
    old = {"params": {"physical": {**PHYSICAL.to_dict(), "physical": {**PHYSICAL.to_dict()["physical"],
                                                                     "escape_distance": 0.0}}}, "max_steps": 10}
    assert old != now and without_retired(old) == now
    kept = {"physical": {"escape_distance": 4.0}}
    assert without_retired(kept) == kept  # not its off value: loading it is the error
