"""The split physics model (one MjModel per vehicle on `mujoco.batch`) against the fleet model.

"Same physics" is judged open loop: the fleet scene's decisions replayed through both models.
Closed loop, a 1e-14 m difference grows chaotically, so closed-loop runs are compared only for repeatability.
"""

import numpy as np
import pytest

from pj_app import scenarios
from pj_app.cli import main
from pj_core.params import load_preset
from pj_core.run import RunParams
from pj_mujoco.sim.scene import PhysicsParams, PhysicsScene

PARAMS = load_preset("baggage-tractor")
SPLIT = PhysicsParams(split_vehicles=True)

OPEN_LOOP_TOLERANCE_M = 1e-3
"""Replayed commands through the split model give the fleet model's rear axles within 1 mm."""


def decisions(scenario, steps, physics=None):
    """The fleet scene's decisions (K, H) speeds and steerings over a closed-loop run, and the run."""
    speeds, steerings = [], []

    def keep(_step, decision):
        speeds.append(decision.speed.copy())
        steerings.append(decision.steering.copy())

    run = PhysicsScene(scenario, PARAMS, RunParams(max_steps=steps), physics).run(on_step=keep)
    return np.array(speeds), np.array(steerings), run


@pytest.fixture(scope="module")
def three_havs():
    scenario = scenarios.find("three-havs")
    return scenario, *decisions(scenario, 500)


def test_replaying_a_runs_decisions_reproduces_its_trace_bit_for_bit(three_havs):
    scenario, speeds, steerings, run = three_havs
    replayed = PhysicsScene(scenario, PARAMS).replay(speeds, steerings)
    traced = np.stack([run.trace["x"], run.trace["y"]], axis=-1).reshape(-1, scenario.n_havs, 2)
    assert np.array_equal(replayed, traced[: len(replayed)])


@pytest.mark.parametrize("name, steps", [("three-havs", None), ("ten-havs", 300)])
def test_the_split_model_drives_the_fleet_models_paths_open_loop(three_havs, name, steps):
    if steps is None:
        scenario, speeds, steerings, _ = three_havs
    else:
        scenario = scenarios.find(name)
        speeds, steerings, _ = decisions(scenario, steps)
    fleet = PhysicsScene(scenario, PARAMS).replay(speeds, steerings)
    split = PhysicsScene(scenario, PARAMS, physics=SPLIT).replay(speeds, steerings)
    assert fleet.shape == split.shape == (len(speeds) + 1, scenario.n_havs, 2)
    moved = np.linalg.norm(fleet[-1] - fleet[0], axis=-1)
    assert (moved > 5.0).all()  # every vehicle drove: the comparison is not of parked vehicles
    assert np.linalg.norm(split - fleet, axis=-1).max() <= OPEN_LOOP_TOLERANCE_M


def test_the_split_model_brakes_like_the_fleet_model():
    # A raw stop (no downward ramp) from 3 m/s puts the service brakes on within a control step: the split model
    # must rewind and take those control steps substep by substep with the pedal from each rim-speed reading.
    scenario = scenarios.find("three-havs")
    physics = PhysicsParams(deceleration=float("inf"))
    n = scenario.n_havs
    speeds = np.concatenate([np.full((80, n), 3.0), np.zeros((40, n))])
    steerings = np.full((120, n), 0.1)
    fleet = PhysicsScene(scenario, PARAMS, physics=physics).replay(speeds, steerings)
    scene = PhysicsScene(scenario, PARAMS, physics=PhysicsParams(deceleration=float("inf"), split_vehicles=True))
    split = scene.replay(speeds, steerings)
    assert np.linalg.norm(split - fleet, axis=-1).max() <= OPEN_LOOP_TOLERANCE_M
    stopped = np.linalg.norm(fleet[-1] - fleet[-11], axis=-1)
    assert (stopped < 1e-3).all()  # they did stop


def test_the_split_model_repeats_bit_for_bit_on_one_or_two_threads():
    scenario = scenarios.find("three-havs")
    run = RunParams(max_steps=150)
    one = PhysicsScene(scenario, PARAMS, run, SPLIT).run()
    two = PhysicsScene(scenario, PARAMS, run, PhysicsParams(split_vehicles=True, threads=2)).run()
    assert one.outcome == two.outcome
    for column in ("x", "y", "theta_0", "theta_1"):
        assert np.array_equal(one.trace[column], two.trace[column], equal_nan=True), column


@pytest.mark.parametrize("fields, message", [
    ({"threads": 2}, "PhysicsParams.threads"),
    ({"threads": 0, "split_vehicles": True}, "PhysicsParams.threads"),
    ({"split_vehicles": 1}, "PhysicsParams.split_vehicles"),
])
def test_bad_split_settings_are_refused_naming_the_field(fields, message):
    with pytest.raises(ValueError, match=message):
        PhysicsParams(**fields)


@pytest.mark.parametrize("command, options, message", [
    ("compare", ["--threads", "2"], "PhysicsParams.threads"),
    ("compare", ["--threads", "2", "--acceleration", "1,2"], "PhysicsParams.threads"),
    ("compare", ["--workers", "0"], "--workers"),
])
def test_the_cli_refuses_bad_physics_and_worker_settings_by_name(command, options, message, tmp_path, capsys):
    assert main([command, *options, "--out", str(tmp_path / "out")]) == 2
    assert message in capsys.readouterr().err
