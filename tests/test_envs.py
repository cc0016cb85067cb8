"""The environments (pj_envs): Gymnasium's and PettingZoo's checkers, the judge's episode ends, seeds, frames."""

from __future__ import annotations

import math
import os
import subprocess
import sys
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from pettingzoo.test import parallel_api_test, parallel_seed_test

import pj_envs  # noqa: F401 -- registers pj/BaggageTrain-v0
from pj_app.scenarios import find as find_scenario
from pj_core.protocol import ControlContext
from pj_core.reference import PathFollowing
from pj_core.run import RunParams
from pj_core.scenario import HAVTask, Scenario
from pj_core.world import World
from pj_envs.fleet import BaggageFleetEnv
from pj_envs.session import RewardParams
from pj_envs.train import BaggageTrainEnv
from pj_mujoco.model.vehicle_spec import preset, to_hav_geometry

SIMULATORS = ("twin", "actuated", "physics")
REPO = Path(__file__).resolve().parents[1]


def head_on() -> Scenario:
    """Two 2-cart trains 24 m apart driving at each other (footprints d = 7.4 m each: overlap at 14.8 m)."""
    geometry = to_hav_geometry(preset("baggage-2cart"))
    havs = (HAVTask(geometry, (-12.0, 0.0, 0.0), ((30.0, 0.0, 0.0),), preset="baggage-2cart"),
            HAVTask(geometry, (12.0, 0.0, math.pi), ((-30.0, 0.0, math.pi),), preset="baggage-2cart"))
    return Scenario(world=World(), havs=havs, name="head-on")


@pytest.mark.filterwarnings("ignore:.*symmetric and normalized space")  # real units, by design
@pytest.mark.parametrize("simulator", SIMULATORS)
def test_the_train_environment_passes_gymnasiums_checker(simulator):
    env = gym.make("pj/BaggageTrain-v0", simulator=simulator)
    check_env(env.unwrapped, skip_render_check=simulator == "physics")  # physics frames: a test of their own
    env.close()


@pytest.mark.parametrize("simulator", SIMULATORS)
def test_the_fleet_environment_passes_pettingzoos_parallel_api_and_seed_tests(simulator):
    parallel_api_test(BaggageFleetEnv(simulator=simulator), num_cycles=30)
    parallel_seed_test(lambda: BaggageFleetEnv(simulator=simulator))


def test_the_action_space_is_the_vehicle_presets_speed_and_steering_in_real_units():
    env = BaggageTrainEnv()
    spec = preset("baggage-2cart")
    assert env.action_space.low.tolist() == [0.0, -spec.tractor.steering_range]
    assert env.action_space.high.tolist() == [spec.actuators.top_speed, spec.tractor.steering_range]
    assert env.observation_space["headings"].shape == (len(to_hav_geometry(spec).lengths),)


def test_the_same_seed_gives_the_same_episode_and_another_seed_another_scenario():
    def episode(seed):
        env = BaggageTrainEnv(simulator="actuated")
        observation, _ = env.reset(seed=seed)
        env.action_space.seed(seed)
        rows = [observation["rear_axle"]]
        for _ in range(40):
            observation, reward, *_ = env.step(env.action_space.sample())
            rows.append(np.append(observation["rear_axle"], reward))
        return rows

    first, again, other = episode(4), episode(4), episode(5)
    assert all(np.array_equal(a, b) for a, b in zip(first, again, strict=True))
    assert not np.array_equal(first[0], other[0])


@pytest.mark.parametrize("simulator", SIMULATORS)
def test_driving_a_train_with_the_reference_controller_ends_in_success_with_both_arrivals(simulator):
    env = BaggageTrainEnv(simulator=simulator, scenario=find_scenario("one-tug"), run=RunParams(max_steps=3000))
    env.reset(seed=0)
    scenario = env.episodes.scenario
    driver = PathFollowing(ControlContext(tuple(h.geometry for h in scenario.havs), scenario.world,
                                          env.episodes.params))
    arrivals, total = 0, 0.0
    while True:
        command = driver.decide(env.session.observation)
        _, reward, terminated, truncated, info = env.step([command.speed[0], command.steering[0]])
        arrivals, total = arrivals + info["arrivals"], total + reward
        if terminated or truncated:
            break
    assert (terminated, truncated, info["outcome"], arrivals) == (True, False, "success", 2)
    assert info["result"]["outcome"] == "success" and total > 2 * RewardParams().arrival


def test_the_step_cap_truncates_and_standing_still_is_the_judges_deadlock():
    env = BaggageTrainEnv(run=RunParams(max_steps=5))
    env.reset(seed=1)
    for _ in range(5):
        _, _, terminated, truncated, info = env.step([1.0, 0.0])
    assert (terminated, truncated, info["outcome"]) == (False, True, "livelock")
    env.reset(seed=1)
    _, _, terminated, truncated, info = env.step([0.0, 0.3])
    assert (terminated, truncated, info["outcome"]) == (True, False, "deadlock")
    with pytest.raises(RuntimeError, match="after the episode ended"):
        env.step([1.0, 0.0])


def test_a_collision_terminates_every_agent_of_the_fleet_with_the_safety_penalty():
    env = BaggageFleetEnv(scenario=head_on())
    env.reset(seed=0)
    for _ in range(100):
        _, rewards, terminations, truncations, infos = env.step({a: np.array([4.0, 0.0]) for a in env.agents})
        if not env.agents:
            break
    assert all(terminations.values()) and not any(truncations.values())
    assert all("footprint" in info["safety_events"] for info in infos.values())
    assert all(reward < RewardParams().safety / 2 for reward in rewards.values())
    # the same scene without terminate_on_safety drives on through the overlap
    on = BaggageFleetEnv(scenario=head_on(), terminate_on_safety=False)
    on.reset(seed=0)
    for _ in range(40):
        on.step({a: np.array([4.0, 0.0]) for a in on.agents})
    assert on.agents == on.possible_agents


def test_a_non_finite_or_misshapen_action_is_one_line_naming_the_step():
    env = BaggageTrainEnv()
    env.reset(seed=0)
    env.step([1.0, 0.0])
    with pytest.raises(ValueError, match=r"^BaggageTrainEnv.step 1: the action must be finite; got \[nan, 0.0\]$"):
        env.step([np.nan, 0.0])
    with pytest.raises(ValueError, match=r"shape \(2,\); got shape \(3,\)"):
        env.step([1.0, 0.0, 0.0])
    fleet = BaggageFleetEnv()
    fleet.reset(seed=0)
    with pytest.raises(ValueError, match=r"no action for \['hav2'\]"):
        fleet.step({"hav0": [1.0, 0.0], "hav1": [1.0, 0.0]})


def test_the_twin_top_view_draws_each_train_where_it_is():
    env = BaggageTrainEnv(render_mode="rgb_array", width=200, height=160)
    env.reset(seed=2)
    first = env.render()
    assert first.shape == (160, 200, 3) and first.dtype == np.uint8
    assert (first != 255).any(axis=-1).sum() > 50  # the train and its goal
    for _ in range(40):
        env.step([4.0, 0.0])
    assert not np.array_equal(first, env.render())


def test_the_physics_environment_renders_through_mujocos_renderer_or_skips_without_offscreen_gl():
    script = ("import numpy as np, gymnasium as gym, pj_envs\n"
              "env = gym.make('pj/BaggageTrain-v0', simulator='physics', render_mode='rgb_array', width=160, "
              "height=120)\n"
              "env.reset(seed=0)\n"
              "a = env.render()\n"
              "for _ in range(30):\n    env.step([4.0, 0.3])\n"
              "b = env.render()\n"
              "env.close()\n"
              "print(*a.shape, a.dtype, int((a != b).any(axis=-1).sum()))\n")
    env = {**os.environ, "MUJOCO_GL": os.environ.get("MUJOCO_GL", "osmesa"),
           "PYTHONPATH": os.pathsep.join([str(REPO), os.environ.get("PYTHONPATH", "")])}
    done = subprocess.run([sys.executable, "-c", script], env=env, capture_output=True, text=True, timeout=300)
    if done.returncode != 0:
        last = (done.stderr.strip().splitlines() or [""])[-1]
        if "GL" in done.stderr or "osmesa" in done.stderr.lower() or "egl" in done.stderr.lower():
            pytest.skip(f"no offscreen GL here: {last}")
        pytest.fail(done.stderr)
    height, width, channels, dtype, changed = done.stdout.split()
    assert (int(height), int(width), int(channels), dtype) == (120, 160, 3, "uint8")
    assert int(changed) > 0  # the train moved in the frame
