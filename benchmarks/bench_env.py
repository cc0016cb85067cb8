"""Step overhead of the environments (pj_envs) over each simulator's own loop, as ratios (goal: physics ≤ 1.10).

    .venv/bin/python benchmarks/bench_env.py            # 5 rounds of 600 control steps per case
    .venv/bin/python benchmarks/bench_env.py --quick    # 3 rounds of 200

The same fixed command (v = 2 m/s, φ = 0.2 rad: a steady circle that never reaches a goal) drives the same
scenario for the same number of control steps twice, and the wall time per control step is compared:

    own loop     the simulator's `run(record_trace=False)` with a controller that returns that command (the protocol's
                 per-step check included: it is part of every run now)
    environment  `env.step(action)` of `pj/BaggageTrain-v0` (one-tug, one train) or `BaggageFleetEnv` (three-havs,
                 three trains; terminate_on_safety off): the action check and clip, the judge's step report, the
                 reward, the observation dicts and the info

ratio = environment / own loop, per round, rounds interleaved (own, env, own, env, ...) so that a change of
the machine's load hits both; the table gives the median ratio and its range. The machine's load (`uptime`)
is printed before and after: on a shared machine the absolute times move, the ratio much less.
"""

from __future__ import annotations

import argparse
import os
import statistics
import time

import numpy as np

from pj_app.scenarios import find as find_scenario
from pj_core.protocol import Command
from pj_core.run import RunParams
from pj_core.twin import Twin
from pj_envs.fleet import BaggageFleetEnv
from pj_envs.session import default_params
from pj_envs.train import BaggageTrainEnv
from pj_mujoco.harness.actuated import actuated_twin
from pj_mujoco.sim.scene import PhysicsScene

SPEED, STEERING = 2.0, 0.2


class Fixed:
    """The benchmark's controller: the same command for every HAV at every step."""

    def __init__(self, context):
        self.n = len(context.geometries)

    def reset(self) -> None:
        pass

    def decide(self, observation) -> Command:
        return Command(speed=np.full(self.n, SPEED), steering=np.full(self.n, STEERING))


def own_loop(simulator: str, scenario, steps: int) -> float:
    """Seconds per control step of the simulator's own run loop."""
    run, params = RunParams(max_steps=steps), default_params()
    if simulator == "twin":
        sim = Twin(scenario, params, run, controller=Fixed)
    elif simulator == "actuated":
        sim = actuated_twin(scenario, params, run, controller=Fixed)
    else:
        sim = PhysicsScene(scenario, params, run, controller=Fixed)
    started = time.perf_counter()
    result = sim.run(record_trace=False)
    wall = time.perf_counter() - started
    assert result.summary["steps"] == steps, result.summary["outcome"]
    return wall / steps


def environment(simulator: str, scenario, steps: int) -> float:
    """Seconds per control step of env.step (one train: gymnasium; a fleet: PettingZoo)."""
    run = RunParams(max_steps=steps + 1)
    action = np.array([SPEED, STEERING])
    if scenario.n_havs == 1:
        env = BaggageTrainEnv(simulator, scenario=scenario, run=run)
        env.reset(seed=0)
        started = time.perf_counter()
        for _ in range(steps):
            _, _, terminated, truncated, _ = env.step(action)
        wall = time.perf_counter() - started
        assert not (terminated or truncated)
    else:
        env = BaggageFleetEnv(simulator, scenario=scenario, run=run, terminate_on_safety=False)
        env.reset(seed=0)
        actions = {agent: action for agent in env.possible_agents}
        started = time.perf_counter()
        for _ in range(steps):
            env.step(actions)
        wall = time.perf_counter() - started
        assert env.agents == env.possible_agents
    env.close()
    return wall / steps


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--quick", action="store_true", help="3 rounds of 200 steps")
    parser.add_argument("--simulators", default="physics,actuated,twin")
    args = parser.parse_args()
    rounds, steps = (3, 200) if args.quick else (5, 600)
    print(f"load before: {os.getloadavg()[0]:.2f} {os.getloadavg()[1]:.2f} {os.getloadavg()[2]:.2f} "
          f"(1, 5, 15 min) on {os.cpu_count()} CPUs; {rounds} rounds x {steps} control steps")
    print(f"{'simulator':<9} {'scenario':<11} {'own [ms/step]':>13} {'env [ms/step]':>13} {'ratio':>6} "
          f"{'range':>13}")
    for simulator in args.simulators.split(","):
        for name in ("one-tug", "three-havs"):
            scenario = find_scenario(name)
            own, env = [], []
            for _ in range(rounds):
                own.append(own_loop(simulator, scenario, steps))
                env.append(environment(simulator, scenario, steps))
            ratios = [e / o for e, o in zip(env, own, strict=True)]
            print(f"{simulator:<9} {name:<11} {1e3 * statistics.median(own):>13.3f} "
                  f"{1e3 * statistics.median(env):>13.3f} {statistics.median(ratios):>6.3f} "
                  f"{min(ratios):>6.3f}-{max(ratios):<6.3f}", flush=True)
    print(f"load after: {os.getloadavg()[0]:.2f} {os.getloadavg()[1]:.2f} {os.getloadavg()[2]:.2f}")


if __name__ == "__main__":
    main()
