"""One run of any simulator stepped from outside: the core the Gymnasium and PettingZoo environments share.

A `Session` starts a simulator's step generator (`Twin.steps`, `ActuatedTwin.steps`, `PhysicsScene.steps`),
hands it one command per control step (the agents' actions) and reads the run judge (`pj_core.run.RunMonitor`)
after it: what each HAV observes, how far it came toward its goal, its arrivals and safety events, and how the
run ended. Nothing here decides: the environments' actions are the commands, checked like any controller's
(`pj_envs.spaces.checked_action`: the action space lies within the commands a controller may give).

The run judge reads a commanded v = 0 as "every moving action blocked": a step in which nobody moves and
every HAV that has not arrived commanded v = 0 ends the run as a deadlock (the agents have no block mask to
report; see `pj_core.protocol.Command.moving_blocked`).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

import pj_kernels
from pj_core.controller import Observation
from pj_core.events import EventKind
from pj_core.params import ControllerParams, load_preset
from pj_core.protocol import Command, command_decision
from pj_core.run import RunMonitor, RunParams, RunResult
from pj_core.scenario import Scenario
from pj_mujoco.harness import simulators as registry
from pj_mujoco.model.vehicle_spec import preset
from pj_mujoco.params import PhysicsParams

DEFAULT_PARAMS = "baggage-tractor"
"""The controller preset whose dt, judge (jackknife limit) and path-follower gains the environments use."""


class EnvironmentAgent:
    """The controller a simulator is built with when an environment steps it: the environment's actions are its
    commands, so it is never asked to decide."""

    def reset(self) -> None:
        pass

    def decide(self, observation: Observation) -> Command:
        raise RuntimeError("an environment's simulator is stepped with Session.step, not asked to decide")


def make_simulator(simulator: str, scenario: Scenario, params: ControllerParams, run: RunParams,
                   physics: PhysicsParams):
    """The named simulator (`pj_mujoco.harness.simulators`) for `scenario`, driven by an `EnvironmentAgent`;
    ValueError naming the known ones for a wrong name."""
    pj_kernels.install()  # the compiled twin step and judge, as the `pj` command runs them
    return registry.build(simulator, scenario, params, run, physics, controller=EnvironmentAgent())


def command_limits(scenario: Scenario, params: ControllerParams) -> tuple[float, float]:
    """(v^max [m/s], φ^max [rad]) of the action spaces: the vehicle presets' top speed and steering range (the
    smallest in the fleet), never above the controller grid's (the commands the simulators accept)."""
    v_max, phi_max = params.grid.v_max, params.grid.phi_max
    for hav in scenario.havs:
        if hav.preset is not None:
            spec = preset(hav.preset)
            v_max = min(v_max, spec.actuators.top_speed)
            phi_max = min(phi_max, spec.tractor.steering_range)
    return v_max, phi_max


def default_params() -> ControllerParams:
    return load_preset(DEFAULT_PARAMS)


@dataclass(slots=True)
class HAVStep:
    """What one control step did for one HAV (the reward's input, the environments' info).

    progress_m     [m]   distance to its goal before the step minus after (the goal it had before the step)
    distance_m     [m]   distance to its current goal after the step
    arrivals       [-]   goals it reached in the step (0 or 1)
    safety_events  -     the judge's safety events it took part in, by kind (`pj_core.events.SAFETY_EVENTS`)
    reached        [-]   goals reached so far;  n_goals  [-]  goals in the scenario
    outcome        -     the run's outcome once it is over ("success", "deadlock", "livelock"), else None
    """

    progress_m: float
    distance_m: float
    arrivals: int
    safety_events: tuple[str, ...]
    reached: int
    n_goals: int
    outcome: str | None

    def as_info(self) -> dict[str, Any]:
        return {"progress_m": self.progress_m, "distance_m": self.distance_m, "arrivals": self.arrivals,
                "safety_events": list(self.safety_events), "reached": self.reached, "n_goals": self.n_goals,
                "outcome": self.outcome}


@dataclass(frozen=True)
class RewardParams:
    """The environments' default reward, per HAV and control step (the examples'; pass your own `reward`).

    r = progress · progress_m + arrival · arrivals + safety · (number of safety events) + time

    progress  [1/m]   per metre of progress toward the current goal
    arrival   [-]     per goal reached
    safety    [-]     per jackknife, footprint or chain-collision onset the HAV takes part in
    time      [-]     per control step
    """

    progress: float = 1.0
    arrival: float = 10.0
    safety: float = -100.0
    time: float = -0.01

    def __call__(self, step: HAVStep) -> float:
        return float(self.progress * step.progress_m + self.arrival * step.arrivals
                     + self.safety * len(step.safety_events) + self.time)


Reward = Callable[[HAVStep], float]


@dataclass
class Session:
    """One run of `simulator`, stepped with `step(speed, steering)`; `observation` is what the HAVs observe now.

    over: the run has ended (the judge's outcome, or the step cap: `truncated`); the last observation is then
    the final true state.
    """

    simulator: Any
    monitor: RunMonitor = field(init=False)
    observation: Observation = field(init=False)
    steps_done: int = field(init=False, default=0)
    over: bool = field(init=False, default=False)
    truncated: bool = field(init=False, default=False)
    result: RunResult | None = field(init=False, default=None)

    def __post_init__(self) -> None:
        sim = self.simulator
        self.monitor = RunMonitor(sim.scenario, sim.params, sim.run_params, record_trace=False)
        sim.controller.reset()
        self._steps = sim.steps(self.monitor)
        self.observation = next(self._steps)
        self.world = sim.scenario.world

    def step(self, speed: np.ndarray, steering: np.ndarray) -> list[HAVStep]:
        """Execute one control step's commands (H,) each; returns what it did for each HAV."""
        if self.over:
            raise RuntimeError("the run is over; reset the environment")
        before = self.observation
        goals = before.goals
        n_events = len(self.monitor.events)
        # The environments checked and clipped the actions into the action space (within the grid's limits).
        decision = command_decision(Command(speed=speed, steering=steering, moving_blocked=speed == 0), before.active)
        try:
            self.observation = self._steps.send(decision)
        except StopIteration as stop:
            self.result, self.over = stop.value, True
            self.truncated = self.monitor.outcome == "livelock"
            self.observation = self.monitor.observe(self.monitor.final_state)
        self.steps_done += 1
        new = self.monitor.events[n_events:]
        outcome = self.monitor.outcome if self.over else None
        now = self.observation
        to_goal = self.world.displacement(np.concatenate([before.rear_axle, now.rear_axle, now.rear_axle]),
                                          np.concatenate([goals[:, :2], goals[:, :2], now.goals[:, :2]]))
        distance_before, after, distance = np.hypot(to_goal[:, 0], to_goal[:, 1]).reshape(3, -1)
        progress = distance_before - after
        n_goals = self.monitor.goals.shape[1]
        progress, distance, reached = progress.tolist(), distance.tolist(), self.monitor.reached.tolist()
        steps = []
        for i in range(len(progress)):
            mine = [event for event in new if event.involves(i)] if new else []
            steps.append(HAVStep(
                progress_m=progress[i], distance_m=distance[i],
                arrivals=sum(event.kind is EventKind.ARRIVAL for event in mine),
                safety_events=tuple(event.kind.value for event in mine if event.kind.is_safety),
                reached=reached[i], n_goals=n_goals, outcome=outcome))
        return steps

    def close(self) -> None:
        """Stop the run's generator (an environment reset or closed before the run ended)."""
        self._steps.close()
