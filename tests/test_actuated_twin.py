"""The actuated twin (`pj_core.actuated_twin`): the ideal twin's kinematics when its actuators are instant, and
MuJoCo's rear-axle paths when its actuators are the identified ones (open loop, on replayed decisions)."""

from __future__ import annotations

import numpy as np
import pytest

from pj_app.scenarios import find as find_scenario
from pj_core.actuated_twin import ActuatedTwin
from pj_core.actuation import ActuatorModel
from pj_core.params import ControllerParams, load_preset
from pj_core.run import RunParams
from pj_core.twin import Twin
from pj_mujoco.harness.actuated import actuated_twin
from pj_mujoco.harness.replay import replay_errors
from pj_mujoco.params import PhysicsParams

REPLAY_BOUND = RunParams().arrival_distance / 2
"""Largest rear-axle error [m] of the actuated twin against MuJoCo over a replayed three-havs run: half the
arrival tolerance, so that the twin's prediction of where a HAV stops cannot be off by a whole arrival
circle. Measured: 0.06 m (4 carts), 0.38 m and 0.30 m (2 carts) over the 813 steps of the run; the ideal
twin is off by 9-37 m on the same decisions."""


def test_with_instant_actuators_and_one_substep_the_actuated_twin_drives_the_ideal_twins_run():
    scenario, params, run = find_scenario("crossing-two"), ControllerParams(), RunParams(max_steps=3000)
    ideal = Twin(scenario, params, run).run()
    actuated = ActuatedTwin(scenario, params, run, actuators=ActuatorModel(), substep=params.dt,
                            sample_rate=1 / params.dt).run()
    assert (actuated.outcome, actuated.summary["steps"]) == (ideal.outcome, ideal.summary["steps"]) == ("success", 1490)
    assert set(actuated.trace) == set(ideal.trace) and actuated.summary["simulator"] == "actuated"
    for column in ("x", "y", "theta_0", "theta_1", "theta_2", "v", "phi"):
        # Only rounding separates them (a shaper step φ + (φ_ref − φ) is φ_ref to within an ulp).
        np.testing.assert_allclose(actuated.trace[column], ideal.trace[column], atol=1e-9, rtol=0, equal_nan=True)


def test_the_actuated_twin_starts_from_rest_and_ramps_no_faster_than_the_acceleration_limit():
    scenario, params = find_scenario("three-havs"), load_preset("baggage-tractor")
    twin = actuated_twin(scenario, params, RunParams(max_steps=40))
    result = twin.run()
    a_max = np.array([model.acceleration for model in twin.actuators])
    # After t seconds a HAV starting at rest has covered at most a·t²/2 (the servo lags it further behind).
    t = result.summary["steps"] * params.dt
    driven = np.array([hav["distance"] for hav in result.summary["havs"]])
    assert np.all(driven <= a_max * t * t / 2) and np.all(driven > 0.25 * a_max * t * t / 2)


def test_the_actuated_twin_refuses_a_substep_that_does_not_divide_the_control_step():
    with pytest.raises(ValueError, match=r"^PhysicsParams.timestep must be a whole fraction of the control step"):
        ActuatedTwin(find_scenario("three-havs"), actuators=ActuatorModel(), substep=0.03, sample_rate=50.0)


@pytest.fixture(scope="module")
def three_havs_replay():
    return replay_errors(find_scenario("three-havs"), load_preset("baggage-tractor"), max_steps=1500,
                         physics=PhysicsParams())


def test_replayed_on_the_physics_decisions_the_actuated_twin_stays_with_mujoco(three_havs_replay):
    replay = three_havs_replay
    print(f"\nthree-havs replay, {replay.steps} steps: actuated max {replay.max('actuated').round(3)} mean "
          f"{replay.mean('actuated').round(3)}; ideal max {replay.max('ideal').round(3)} mean "
          f"{replay.mean('ideal').round(3)} [m]")
    assert replay.steps > 500  # the whole run to its end, not a few steps of it
    assert np.all(replay.max("actuated") <= REPLAY_BOUND)


def test_the_ideal_twin_on_the_same_decisions_is_off_by_ten_times_more(three_havs_replay):
    replay = three_havs_replay
    assert np.all(replay.max("ideal") >= 10 * replay.max("actuated"))


def test_the_actuated_speed_rises_no_faster_than_the_drive_and_falls_no_faster_than_the_brakes():
    from pj_core.actuated_twin import _Actuators

    model = ActuatorModel(top_speed=4.0, drive_acceleration=1.5, brake_deceleration=3.0)  # ramp and lags: none
    actuators = _Actuators([model], phi_max=0.8, substep=0.01)
    speeds = [float(actuators.step(np.array([4.0 if k < 300 else 0.0]), np.array([0.0]), 0.01)[0][0])
              for k in range(400)]
    rises, falls = np.diff(speeds[:300]), np.diff(speeds[300:])
    assert rises.max() == pytest.approx(0.015) and speeds[299] == pytest.approx(4.0)
    assert falls.min() == pytest.approx(-0.03) and speeds[-1] == pytest.approx(1.0)
