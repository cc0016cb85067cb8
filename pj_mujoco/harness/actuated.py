"""The actuated twin of a physics scene: the same scenario, clocks and limit overrides, each HAV with its
vehicle's identified actuators (`pj_mujoco.identify.actuators`) and, for the physical controller, its own limits
(`pj_mujoco.model.limits`)."""

from __future__ import annotations

from dataclasses import replace

from pj_core.actuated_twin import ActuatedTwin
from pj_core.params import ControllerParams
from pj_core.protocol import Controller, ControllerSpec
from pj_core.run import RunParams
from pj_core.scenario import Scenario
from pj_mujoco.model.identified import actuator_model
from pj_mujoco.model.limits import fleet_limits
from pj_mujoco.model.vehicle_spec import DEFAULT_PRESET
from pj_mujoco.params import PhysicsParams


def actuated_twin(scenario: Scenario, params: ControllerParams | None = None, run: RunParams | None = None,
                  physics: PhysicsParams | None = None, default: str = DEFAULT_PRESET,
                  controller: ControllerSpec | type | Controller | None = None) -> ActuatedTwin:
    """The actuated twin of a physics scene: each HAV's identified actuators (its `preset`, else `default`),
    PhysicsParams' acceleration, deceleration and steering-rate overrides as the scene applies them, its timestep and
    sampling rate; controller: None = PreventJack, or any controller of `pj_core.protocol`."""
    physics = physics or PhysicsParams()
    overrides = {name: getattr(physics, name) for name in ("acceleration", "deceleration", "steering_rate")
                 if getattr(physics, name)}
    models = [replace(actuator_model(hav.preset or default), **overrides) for hav in scenario.havs]
    params = params or ControllerParams()
    limits = fleet_limits([hav.preset or default for hav in scenario.havs], params, physics)
    return ActuatedTwin(scenario, params, run, actuators=models, substep=physics.timestep,
                        sample_rate=physics.sample_rate, limits=limits, controller=controller)
