"""The physics scene: the same controller in MuJoCo, judged like the twin."""

import dataclasses
import math
import re

import numpy as np
import pytest

from pj_app import scenarios
from pj_app.cli import main
from pj_core.params import PRESET_DIR, ControllerParams, JackknifeParams, load_preset
from pj_core.run import RunParams
from pj_core.scenario import HAVTask, Scenario
from pj_core.twin import Twin
from pj_core.vehicle import HAVGeometry
from pj_core.world import World
from pj_mujoco.harness import compare
from pj_mujoco.model.vehicle_spec import preset as vehicle_preset
from pj_mujoco.sim import scene as scene_module
from pj_mujoco.sim.scene import PhysicsDiverged, PhysicsParams, PhysicsScene, check_consistency

PARAMS = load_preset("baggage-tractor")
RUN = RunParams(max_steps=600)


def one_tractor(goal=(40.0, 12.0, 0.0), preset="baggage-2cart", world=None):
    geometry = HAVGeometry(scenarios.preset_lengths(preset))
    return Scenario(world or World(), (HAVTask(geometry, (0.0, 0.0, 0.0), (goal,), preset=preset),), name="one")


@pytest.fixture(scope="module")
def single_comparison():
    return compare.compare(one_tractor(), PARAMS, RUN, context_hav=None)


def test_a_single_tractor_drives_the_twin_path_in_physics(single_comparison):
    row = single_comparison.per_pair.iloc[0]
    hav = single_comparison.per_hav.iloc[0]
    assert single_comparison.physics.outcome == "success" and row.pair == "twin_physics"
    # Same path to within half a metre at equal arc length (the arrival tolerance is 1 m).
    assert row.frechet_m < 0.5 and row.hausdorff_m < 0.5
    # Timing: the speed ramp at a = 1 m/s² costs v_max / (2a) = 2 s against the twin's instant start.
    assert 1.5 < row.arrival_delay_s < 3.0
    assert hav.physics_jackknife_events == 0 and hav.physics_footprint_events == 0
    assert row.outcome_agree and row.events_agree


def test_the_physics_trace_has_the_twin_columns(single_comparison):
    assert set(single_comparison.twin.trace) == set(single_comparison.physics.trace)
    trace = single_comparison.physics.trace
    assert np.isfinite(trace["theta_4"]).all() and np.isnan(trace["theta_5"]).all()  # 2 carts = 4 trailers


def test_a_higher_acceleration_limit_shrinks_the_arrival_delay():
    slow = compare.compare(one_tractor(), PARAMS, RUN, PhysicsParams(acceleration=1.0), context_hav=None)
    fast = compare.compare(one_tractor(), PARAMS, RUN, PhysicsParams(acceleration=4.0), context_hav=None)
    # v_max / (2a): 2 s at 1 m/s², 0.5 s at 4 m/s² (the drive force caps the real train near 1.5 m/s²).
    assert fast.per_pair.arrival_delay_s[0] < slow.per_pair.arrival_delay_s[0] - 0.5


def test_the_same_scenario_repeats_bit_for_bit_in_physics():
    first = PhysicsScene(one_tractor(), PARAMS, RunParams(max_steps=100)).run()
    second = PhysicsScene(one_tractor(), PARAMS, RunParams(max_steps=100)).run()
    for name in first.trace:
        assert np.array_equal(first.trace[name], second.trace[name], equal_nan=True), name


def test_a_blow_up_names_the_step_and_keeps_the_run_so_far(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # MuJoCo writes MUJOCO_LOG.TXT into the working folder on a warning
    scene = PhysicsScene(one_tractor(), PARAMS, RunParams(max_steps=200))

    def sabotage(step, decision):
        if step == 30:
            scene.data.qvel[0] = math.nan

    with pytest.raises(PhysicsDiverged, match="control step 30") as caught:
        scene.run(on_step=sabotage)
    partial = caught.value.partial
    # MuJoCo notices the NaN velocity itself (mjWARN_BADQVEL, then resets the state): either names it.
    assert "BADQVEL" in partial.summary["error"] or partial.summary["error"].startswith("NaN")
    assert len(partial.trace["step"]) == 31 + 1  # steps 0..30 and the last good state


def test_the_twin_and_physics_judge_by_the_same_rules():
    twin = Twin(one_tractor(), PARAMS, RUN).run()
    physics = PhysicsScene(one_tractor(), PARAMS, RUN).run()
    assert twin.summary.keys() - {"simulator", "timestep", "physics_s", "controller_s"} <= physics.summary.keys()


@pytest.mark.parametrize("scenario, match", [
    (lambda: one_tractor(world=World("torus", 200.0)), "plane world"),
    (lambda: Scenario(World(), (HAVTask(HAVGeometry((1.8, 2.0)), (0, 0, 0), ((9, 9, 0),), preset="baggage-2cart"),)),
     r"havs\[0\].*do not match"),
    (lambda: Scenario(World(), (HAVTask(HAVGeometry((1.8, 2.0)), (0, 0, 0), ((9, 9, 0),), preset="tractor-9"),)),
     "tractor-9"),
])
def test_scenes_the_physics_cannot_build_are_refused_by_name(scenario, match):
    with pytest.raises(ValueError, match=match):
        PhysicsScene(scenario(), PARAMS, RUN)


def test_a_timestep_that_does_not_divide_the_control_step_is_refused():
    with pytest.raises(ValueError, match="timestep"):
        PhysicsScene(one_tractor(), PARAMS, RUN, PhysicsParams(timestep=0.003))


def test_the_shipped_scenes_load_with_their_presets():
    for name, count in (("three-havs", 3), ("ten-havs", 10)):
        scenario = scenarios.find(name)
        assert len(scenario.havs) == count and all(h.preset for h in scenario.havs)


@pytest.mark.parametrize("preset", ["baseline", *sorted(p.stem for p in PRESET_DIR.glob("*.json"))])
def test_every_shipped_controller_preset_drives_both_simulators(preset):
    """Presets (`pj study params` saves its tuned set as one) load into the twin and the physics scene."""
    params = load_preset(preset)
    scenario = one_tractor()
    run = RunParams(max_steps=60)
    twin, physics = Twin(scenario, params, run).run(), PhysicsScene(scenario, params, run).run()
    for result in (twin, physics):
        x, y = result.trace["x"], result.trace["y"]  # one HAV: one row per step
        assert np.hypot(x[-1] - x[0], y[-1] - y[0]) > 1.0, f"{preset}: the tractor did not move in 3 s"


@pytest.mark.parametrize("argv, match", [
    (["compare", "--scenario", "nowhere", "--out", "OUT"], "unknown scenario 'nowhere'"),
    (["compare", "--params", "fast-and-loose", "--out", "OUT"], "unknown preset 'fast-and-loose'"),
    (["compare", "--acceleration", "1,-2", "--out", "OUT"], "PhysicsParams.acceleration must be > 0"),
])
def test_bad_comparison_input_is_a_one_line_error(tmp_path, capsys, argv, match):
    argv = [str(tmp_path / "out") if a == "OUT" else a for a in argv]
    assert main(argv) == 2
    error = capsys.readouterr().err.strip()
    assert match in error and "\n" not in error


def test_a_scenario_file_with_unknown_keys_is_refused_naming_the_key(tmp_path, capsys):
    path = tmp_path / "bad.json"
    path.write_text('{"world": {"kind": "plane"}, "havs": [{"preset": "baggage-2cart", "start": '
                    '{"x": 0, "y": 0, "heading_deg": 0}, "goals": [{"x": 9, "y": 0, "heading_deg": 0}], "speed": 3}]}')
    assert main(["compare", "--scenario", str(path), "--out", str(tmp_path / "out")]) == 2
    assert "unknown key 'speed'" in capsys.readouterr().err


def test_the_articulation_from_segment_headings_is_the_articulation_of_the_yaw_joints():
    # The monitor judges jackknifing on δ_j = Θ_j − Θ_{j−1} from the segment bodies' yaw; on the MuJoCo side
    # these are the passive hitch and turntable hinges. Check they agree after a turning drive.

    from pj_core.vehicle import articulation

    scene = PhysicsScene(one_tractor(goal=(10.0, 25.0, math.pi)), PARAMS, RunParams(max_steps=200))
    result = scene.run()
    model, data = scene.model, scene.data
    joints = [f"v0/cart{k}/{part}" for k in range(2) for part in ("hitch", "turntable")]
    from_joints = np.array([data.qpos[model.jnt_qposadr[model.joint(name).id]] for name in joints])
    last = {name: values[-1] for name, values in result.trace.items()}
    from_headings = articulation(np.array([last[f"theta_{j}"] for j in range(5)]))
    assert np.abs(from_joints).max() > math.radians(5)  # it did turn
    # The small hitch pitch tilts the drawbar; its yaw differs from the hinge angle by far less than 0.01°.
    assert np.allclose(from_headings, from_joints, atol=math.radians(0.01))


@pytest.fixture(scope="module")
def one_tug():
    from pj_app import scenarios

    return compare.compare(scenarios.find("one-tug"), PARAMS, context_hav=None,
                           simulators=("actuated", "physics"))


def test_a_lone_tug_driving_to_two_goals_follows_the_actuated_twin_over_the_whole_run(one_tug):
    row = one_tug.per_pair.iloc[0]
    a, b = (compare._view(one_tug.runs[name], 1).tracks[0] for name in ("actuated", "physics"))
    # Alone, no evasion, arrival, goal or speed decision splits them over the whole run (the steering may jump a bin
    # where the twin's and the physics' states differ by centimetres: the split rule counts that, this does not).
    assert row.pair == "actuated_physics" and compare.decision_split(a, b, compare.DECISIONS_BEFORE_STEERING) is None
    # Half the 1 m arrival tolerance, over ~90 m of driving (measured 0.19 m).
    n = min(len(a.path), len(b.path))
    assert np.hypot(*(a.path[:n] - b.path[:n]).T).max() <= 0.5
    arrival = one_tug.physics.summary["steps"] * PARAMS.dt  # the run ends at the second arrival
    assert abs(row.arrival_delay_s) <= 0.02 * arrival  # measured 0.05 s of 26.8 s
    assert one_tug.outcomes() == {"actuated": "success", "physics": "success"}


# ------------------------------------------------------------------- controller against vehicle


@pytest.mark.parametrize("path, value, field", [
    ("grid.phi_max", math.radians(55.0), "grid.phi_max"),  # the tractor steers 50°
    ("grid.v_max", 5.0, "grid.v_max"),  # top speed 4 m/s
    ("jackknife", JackknifeParams(limit=math.radians(85.0)), "jackknife.limit"),  # turntable stops at 80°
])
def test_a_controller_beyond_the_vehicle_is_refused_in_one_line_before_anything_is_built(monkeypatch, path,
                                                                                         value, field):
    def no_model(*args, **kwargs):
        raise AssertionError("the scene built a model before checking the controller")

    monkeypatch.setattr(scene_module, "FleetBackend", no_model)
    expected = re.escape(f"ControllerParams.{field} = ") + ".* above vehicle 0"
    with pytest.raises(ValueError, match=expected) as error:
        PhysicsScene(one_tractor(), ControllerParams().replace(path, value), RUN)
    assert "\n" not in str(error.value)


def test_the_jackknife_limit_binds_at_the_lowest_joint_stop_the_turntable():
    at_stop = ControllerParams().replace("jackknife", JackknifeParams(limit=math.radians(80.0)))
    assert check_consistency(at_stop, [vehicle_preset("baggage-4cart")]) == ()
    above = ControllerParams().replace("jackknife", JackknifeParams(limit=math.radians(80.5)))
    with pytest.raises(ValueError, match=r"cart0/turntable stop"):
        check_consistency(above, [vehicle_preset("baggage-4cart")])


@pytest.mark.parametrize("preset", ["baseline", *sorted(p.stem for p in PRESET_DIR.glob("*.json"))])
def test_a_shipped_preset_with_the_papers_jackknife_check_passes_with_the_stated_reason(preset):
    params = load_preset(preset)
    if params.jackknife != JackknifeParams():
        pytest.skip(f"{preset} sets its own jackknife check: the check binds (see the refusal tests)")
    scene = PhysicsScene(one_tractor(), params, RUN)
    # π/2 is above the carts' 80° turntable stops; the paper's kinematic limit is exempt, and says why.
    assert params.jackknife.limit > math.radians(80.0)
    assert len(scene.exemptions) == 1 and "kinematic" in scene.exemptions[0]


def test_a_preset_that_sets_its_own_jackknife_check_gets_no_exemption():
    physical_like = dataclasses.replace(ControllerParams().jackknife, limit=math.radians(89.0))
    with pytest.raises(ValueError, match="jackknife.limit"):
        check_consistency(ControllerParams().replace("jackknife", physical_like), [vehicle_preset("baggage-2cart")])


def track(evading=(0, 0, 0, 0, 0), arrived=(0, 0, 0, 0, 0), goal=(0, 0, 0, 0, 0), speed=(4, 4, 4, 4, 4),
          steering=(0, 0, 0, 0, 0), replanned=(0, 0, 0, 0, 0)):
    """A hand-made track of one HAV: its decisions per control step (the last row is the final state)."""
    n = len(evading)
    return compare._Track(np.zeros((n, 2)), np.zeros(n), np.array(evading, bool), np.array(arrived, bool),
                          np.array(goal), np.array(speed, float), np.array(steering, float),
                          np.array(replanned, bool), {}, [])


def test_the_split_is_the_first_step_whose_decisions_differ_in_evasion_arrival_goal_or_speed():
    decision_split = compare.decision_split

    same = track()
    assert decision_split(same, track()) is None
    assert decision_split(same, track(evading=(0, 0, 1, 1, 1))) == 2
    assert decision_split(same, track(arrived=(0, 1, 1, 1, 1))) == 1
    assert decision_split(same, track(goal=(0, 0, 0, 1, 1))) == 3
    assert decision_split(same, track(speed=(4, 4, 4, 3, 3))) == 3
    assert decision_split(same, track(speed=(4, 4 + 1e-9, 4, 4, 4))) is None  # within SplitRule.speed
    assert decision_split(same, track(evading=(0, 0, 0, 0, 1))) is None  # the last row is the final state


def test_a_steering_bin_jump_alone_splits_two_runs_and_pure_pursuit_noise_does_not():
    """Two traces that differ only by the steering: a jump of the context map's argmax to another bin splits them,
    a steering that moves continuously by less than the threshold does not, and the old rule saw neither."""
    rule = compare.SplitRule()
    noise = rule.steering / 2
    jump = (0.02, 0.02, 0.87, 0.87, 0.87)  # the review's case: 0.02 against 0.87 rad
    assert compare.decision_split(track(steering=(0.02,) * 5), track(steering=jump)) == 2
    assert compare.decision_split(track(steering=(0.02,) * 5), track(steering=(0.02, 0.02 + noise, 0.02, 0, 0))) is None
    assert compare.decision_split(track(steering=(0.02,) * 5), track(steering=jump),
                                  compare.DECISIONS_BEFORE_STEERING) is None


def test_a_replan_in_one_run_and_not_the_other_splits_them():
    assert compare.decision_split(track(replanned=(1, 0, 0, 0, 0)), track(replanned=(1, 0, 0, 1, 0))) == 3
    assert compare.decision_split(track(replanned=(1, 0, 0, 1, 0)), track(replanned=(1, 0, 0, 1, 0))) is None
    assert compare.decision_split(track(replanned=(1, 0, 0, 0, 0)), track(replanned=(1, 0, 0, 1, 0)),
                                  compare.DECISIONS_BEFORE_STEERING) is None
