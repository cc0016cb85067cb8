"""`BaggageFleetEnv`: a fleet of baggage trains as a PettingZoo parallel environment, one agent per HAV.

    from pj_envs.fleet import BaggageFleetEnv

    env = BaggageFleetEnv(simulator="actuated")           # three baggage-2cart trains by default
    observations, infos = env.reset(seed=3)
    actions = {agent: env.action_space(agent).sample() for agent in env.agents}
    observations, rewards, terminations, truncations, infos = env.step(actions)

The agents are "hav0" … "hav{H−1}"; every agent observes its own state and goal and the others' positions and
radii (`pj_envs.spaces`, with `others`) and commands (v0, φ) for one control step, as in `pj_envs.train`. The
judge is the run's (`pj_core.run.RunMonitor`): when every HAV has reached its goal all get their next one.

    an agent terminates  when it has reached its last goal (its HAV then stands, an obstacle), and all do when
                         the run ends in success or deadlock, or (terminate_on_safety, the default) at a
                         jackknife, footprint or chain-collision onset of any HAV
    all truncate         at the judge's step cap

Rewards per agent from `reward(HAVStep)` (default `RewardParams()`); info per agent: its HAVStep.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from pettingzoo import ParallelEnv

from pj_core.params import ControllerParams
from pj_core.run import RunParams
from pj_envs.render import EpisodeView
from pj_envs.scenarios import FleetDraw
from pj_envs.session import Reward, RewardParams, Session
from pj_envs.spaces import action_space, checked_actions, observation_space, observations
from pj_envs.train import Episodes, ScenarioSource
from pj_mujoco.model.vehicle_spec import DEFAULT_PRESET
from pj_mujoco.params import PhysicsParams

DEFAULT_FLEET = FleetDraw(presets=(DEFAULT_PRESET,) * 3)
"""The fleet a BaggageFleetEnv draws without a scenario: three baggage-2cart trains at ρ = 5 %, one goal each."""


class BaggageFleetEnv(ParallelEnv):
    """A fleet in the ideal twin, the actuated twin or MuJoCo (module docstring); the arguments as for
    `pj_envs.train.BaggageTrainEnv`, the default scenario `DEFAULT_FLEET`."""

    metadata = {"name": "pj_baggage_fleet_v0", "render_modes": ["rgb_array"], "render_fps": 20}

    def __init__(self, simulator: str = "twin", scenario: ScenarioSource | None = None,
                 params: ControllerParams | None = None, run: RunParams | None = None,
                 physics: PhysicsParams | None = None, reward: Reward | None = None,
                 terminate_on_safety: bool = True, render_mode: str | None = None, width: int = 480,
                 height: int = 480):
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode must be None or 'rgb_array'; got {render_mode!r}")
        self.episodes = Episodes(simulator, scenario, params, run, physics, DEFAULT_FLEET)
        scenario_now = self.episodes.scenario
        self.possible_agents = [f"hav{i}" for i in range(scenario_now.n_havs)]
        self.agents: list[str] = []
        self.reward = reward or RewardParams()
        self.terminate_on_safety = terminate_on_safety
        self.render_mode, self.width, self.height = render_mode, width, height
        self.v_max, self.phi_max = self.episodes.limits()
        self.n_segments = [len(h.geometry.lengths) for h in scenario_now.havs]
        self.radii = scenario_now.radii
        self._commands = np.zeros((scenario_now.n_havs, 2))
        self._view = EpisodeView(width, height)
        self.rng = np.random.default_rng()
        # One space object per agent, the same at every call (PettingZoo's API test checks it).
        others = len(self.possible_agents) - 1
        self._observation_spaces = {agent: observation_space(self.n_segments[i] - 1, self.v_max, self.phi_max, others)
                                    for i, agent in enumerate(self.possible_agents)}
        self._action_spaces = {agent: action_space(self.v_max, self.phi_max) for agent in self.possible_agents}

    def observation_space(self, agent: str):
        return self._observation_spaces[agent]

    def action_space(self, agent: str):
        return self._action_spaces[agent]

    @property
    def session(self) -> Session:
        return self.episodes.session

    def _observations(self) -> dict[str, dict[str, np.ndarray]]:
        each = observations(self.session.observation, self.n_segments, self.episodes.scenario.world, self._commands,
                            self.radii)
        return {agent: each[i] for i, agent in enumerate(self.possible_agents) if agent in self.agents}

    def reset(self, seed: int | None = None, options: dict[str, Any] | None = None):
        if seed is not None or self.session is None:
            self.rng = np.random.default_rng(seed)
        self.episodes.start(self.rng)
        self.agents = list(self.possible_agents)
        self._commands = np.zeros((len(self.possible_agents), 2))
        return self._observations(), {agent: {} for agent in self.agents}

    def step(self, actions: dict[str, Any]):
        if not self.agents:
            raise RuntimeError("BaggageFleetEnv.step after every agent is done; call reset()")
        missing = [agent for agent in self.agents if agent not in actions]
        if missing:
            raise ValueError(f"BaggageFleetEnv.step {self.session.steps_done}: no action for {missing}")
        live = [agent in self.agents for agent in self.possible_agents]
        commands = checked_actions([actions[agent] if alive else (0.0, 0.0)
                                    for agent, alive in zip(self.possible_agents, live, strict=True)],
                                   self._action_spaces[self.possible_agents[0]],
                                   f"BaggageFleetEnv.step {self.session.steps_done}", self.possible_agents)
        steps = self.session.step(commands[:, 0], commands[:, 1])
        self._commands = commands
        live = [(i, agent) for i, agent in enumerate(self.possible_agents) if agent in self.agents]
        safety = self.terminate_on_safety and any(steps[i].safety_events for i, _ in live)
        truncated = self.session.truncated
        ended = (self.session.over and not truncated) or safety
        if safety and not self.session.over:
            self.session.close()
        rewards = {agent: float(self.reward(steps[i])) for i, agent in live}
        terminations = {agent: ended or steps[i].reached >= steps[i].n_goals for i, agent in live}
        truncations = {agent: truncated and not terminations[agent] for _, agent in live}
        infos = {agent: steps[i].as_info() for i, agent in live}
        observations = self._observations()
        self.agents = [agent for agent in self.agents if not (terminations[agent] or truncations[agent])]
        return observations, rewards, terminations, truncations, infos

    def render(self):
        if self.render_mode != "rgb_array":
            return None
        if self.session is None:
            raise RuntimeError("BaggageFleetEnv.render before reset()")
        return self._view.draw(self.episodes, self.session.observation)

    def close(self):
        self._view.close()
