"""`pj/BaggageTrain-v0`: one baggage train (a tractor towing carts) driven to its goal in any of the simulators.

    import gymnasium as gym
    import pj_envs  # registers pj/BaggageTrain-v0

    env = gym.make("pj/BaggageTrain-v0", simulator="physics")    # or "twin" (default), "actuated"
    observation, info = env.reset(seed=7)
    observation, reward, terminated, truncated, info = env.step(env.action_space.sample())

One step is one control step (Δt of the controller parameters, 50 ms): the action (v0 [m/s], φ [rad]) is held
for it, through the simulator's own actuators and clocks (the actuated twin and MuJoCo: ramps, servo lags,
50 Hz sensing). Spaces: `pj_envs.spaces`. At every reset the scenario is drawn from the environment's
generator (`reset(seed=…)`: the same seed, the same scenario and the same run): by default one
`baggage-2cart` train with a start and a goal on a plane (`pj_envs.scenarios.FleetDraw`); pass `scenario` (a
one-HAV `Scenario`, or a function of a numpy Generator returning one) for your own.

Episode end, from the run judge (`pj_core.run.RunMonitor`):

    terminated  success (every goal reached), deadlock (nobody moved and every HAV that has not arrived
                commanded v = 0: `pj_envs.session`), or with terminate_on_safety (the default) a jackknife,
                footprint or chain-collision onset
    truncated   the judge's step cap (`RunParams.max_steps`: a livelock)

Reward: `reward(step: pj_envs.session.HAVStep) -> float`; the default is `RewardParams()` (progress toward the
goal, a bonus per goal reached, a penalty per safety event, a small cost per step). info: the HAVStep's fields
and, once the run is over, "result" (the judge's RunResult summary). render(): rgb_array, MuJoCo's renderer for
the physics scene (offscreen GL: MUJOCO_GL=egl or osmesa before mujoco is imported), a top view for the twins.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import gymnasium as gym
import numpy as np

from pj_core.params import ControllerParams
from pj_core.run import RunParams
from pj_core.scenario import Scenario
from pj_envs.render import EpisodeView
from pj_envs.scenarios import FleetDraw
from pj_envs.session import Reward, RewardParams, Session, command_limits, default_params, make_simulator
from pj_envs.spaces import action_space, checked_action, observation_space, observations
from pj_mujoco.harness import simulators as registry
from pj_mujoco.params import PhysicsParams

ScenarioSource = Scenario | Callable[[np.random.Generator], Scenario]


class Episodes:
    """What both environments share: the scenario source, the simulator of the current scenario, the session."""

    def __init__(self, simulator: str, scenario: ScenarioSource | None, params: ControllerParams | None,
                 run: RunParams | None, physics: PhysicsParams | None, default: FleetDraw):
        self.simulator_name = registry.simulator(simulator).name  # ValueError naming the known ones
        self.source = default if scenario is None else scenario
        if not (isinstance(self.source, Scenario) or callable(self.source)):
            raise ValueError(f"scenario must be a Scenario or a function of a numpy Generator; got {scenario!r}")
        self.params = params or default_params()
        self.run = run or RunParams()
        self.physics = physics or PhysicsParams()
        self.scenario = self._draw(np.random.default_rng(0))  # the shapes of the spaces
        self.simulator = None
        self.session: Session | None = None

    def _draw(self, rng: np.random.Generator) -> Scenario:
        scenario = self.source if isinstance(self.source, Scenario) else self.source(rng)
        if not isinstance(scenario, Scenario):
            raise ValueError(f"the scenario function returned {type(scenario).__name__}, not a Scenario")
        return scenario

    def start(self, rng: np.random.Generator) -> Session:
        """A new run of a freshly drawn scenario (the same Scenario object reuses its simulator)."""
        if self.session is not None and not self.session.over:
            self.session.close()
        scenario = self._draw(rng)
        if self.simulator is None or scenario is not self.simulator.scenario:
            previous = self.scenario
            if [h.geometry for h in scenario.havs] != [h.geometry for h in previous.havs]:
                raise ValueError("every scenario an environment draws must have the same HAVs (the spaces' shapes)")
            self.scenario = scenario
            self.simulator = make_simulator(self.simulator_name, scenario, self.params, self.run, self.physics)
        self.session = Session(self.simulator)
        return self.session

    def limits(self) -> tuple[float, float]:
        return command_limits(self.scenario, self.params)


class BaggageTrainEnv(gym.Env):
    """One train in the ideal twin, the actuated twin or MuJoCo (module docstring).

    simulator            "twin" | "actuated" | "physics"
    scenario             None (a random baggage-2cart start and goal each reset), a one-HAV Scenario, or a
                         function of a numpy Generator returning one
    params               controller parameters the simulators and the judge use (dt, jackknife limit, limits);
                         default the baggage-tractor preset
    run, physics         the judge's step cap and tolerances; the physics timestep and limit overrides
    reward               HAVStep -> float (default RewardParams())
    terminate_on_safety  end the episode at a safety event (default True)
    render_mode          None or "rgb_array"; width, height [px]
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 20}

    def __init__(self, simulator: str = "twin", scenario: ScenarioSource | None = None,
                 params: ControllerParams | None = None, run: RunParams | None = None,
                 physics: PhysicsParams | None = None, reward: Reward | None = None,
                 terminate_on_safety: bool = True, render_mode: str | None = None, width: int = 480,
                 height: int = 480):
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode must be None or 'rgb_array'; got {render_mode!r}")
        self.episodes = Episodes(simulator, scenario, params, run, physics, FleetDraw())
        if self.episodes.scenario.n_havs != 1:
            raise ValueError(f"BaggageTrainEnv drives one HAV; the scenario has {self.episodes.scenario.n_havs} "
                             "(pj_envs.fleet.BaggageFleetEnv drives a fleet)")
        self.reward = reward or RewardParams()
        self.terminate_on_safety = terminate_on_safety
        self.render_mode, self.width, self.height = render_mode, width, height
        v_max, phi_max = self.episodes.limits()
        self.n_segments = len(self.episodes.scenario.havs[0].geometry.lengths)
        self.action_space = action_space(v_max, phi_max)
        self.observation_space = observation_space(self.n_segments - 1, v_max, phi_max)
        self._command = np.zeros(2)
        self._done = True
        self._view = EpisodeView(width, height)

    @property
    def session(self) -> Session:
        return self.episodes.session

    def _observation(self) -> dict[str, np.ndarray]:
        return observations(self.session.observation, [self.n_segments], self.episodes.scenario.world,
                            self._command[None, :])[0]

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        super().reset(seed=seed)
        self.episodes.start(self.np_random)
        self._command = np.zeros(2)
        self._done = False
        return self._observation(), {"distance_m": float(self.episodes.scenario.world.distance(
            self.session.observation.rear_axle[0], self.session.observation.goals[0, :2]))}

    def step(self, action):
        if self._done:
            raise RuntimeError("BaggageTrainEnv.step after the episode ended; call reset()")
        command = checked_action(action, self.action_space, f"BaggageTrainEnv.step {self.session.steps_done}")
        hav = self.session.step(command[:1], command[1:])[0]
        self._command = command
        reward = float(self.reward(hav))
        safety = self.terminate_on_safety and bool(hav.safety_events)
        truncated = self.session.truncated
        terminated = (self.session.over and not truncated) or safety
        info = hav.as_info()
        if self.session.over:
            info["result"] = self.session.result.summary
        elif safety:
            self.session.close()
        self._done = terminated or truncated
        return self._observation(), reward, terminated, truncated, info

    def render(self):
        if self.render_mode != "rgb_array":
            return None
        if self.session is None:
            raise RuntimeError("BaggageTrainEnv.render before reset()")
        return self._view.draw(self.episodes, self.session.observation)

    def close(self):
        self._view.close()
