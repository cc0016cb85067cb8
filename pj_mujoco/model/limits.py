"""Each vehicle's physical limits as the physical controller assumes them (`pj_core.params.VehicleLimits`).

The physical controller (`--params physical`) checks every action as the escape it leaves: the speed held
for a latency, then braking at a deceleration, the steering ramping at a rate. In the physics scene and
the actuated twin those numbers are the vehicle's, not free ones:

    braking_deceleration  a_b  the speed ramp's downward limit (ActuatorLimits.deceleration), or what the
                               service brakes deliver from 4 m/s (identified, pj_mujoco.identify.braking) if less
    braking_latency       t_l  one control step (the decision acts from the next one) + one sensing period
                               (the state it decided on is that old) + the speed servo's dead time T_v + its
                               time constant τ_v (a first-order lag trails a ramp by exactly τ_v)
                               (identified, pj_mujoco.identify.actuators)
    steering_rate         φ̇    the vehicle's steering-rate limit (ActuatorLimits.steering_rate)
    lateral_acceleration  a_lat  the preset's share of μ·g (PhysicalParams.lateral_acceleration / (0.8 g))
                               times the vehicle's wheel–ground μ (FrictionSpec.sliding)
    articulation_limit    δ^max_p  the preset's, but never above the vehicle's lowest joint stop less 5°
"""

from __future__ import annotations

import math

from pj_core.params import ControllerParams, PhysicalParams, VehicleLimits
from pj_mujoco.model.identified import stored_braking, stored_identifications
from pj_mujoco.model.vehicle_spec import joint_stops, preset
from pj_mujoco.params import PhysicsParams

STOP_MARGIN = math.radians(5.0)
"""The predicted-articulation limit stays this far inside the lowest hitch or turntable stop [rad]."""

REFERENCE_FRICTION = 0.8
"""μ of the shipped presets, for which PhysicalParams.lateral_acceleration is stated."""


def vehicle_limits(preset_name: str, params: ControllerParams, physics: PhysicsParams | None = None) -> VehicleLimits:
    """The physical controller's limits for one vehicle preset (module docstring); params.physical must be set."""
    physical: PhysicalParams | None = params.physical
    if physical is None:
        raise ValueError("vehicle_limits needs a controller preset with a 'physical' section (e.g. --params physical)")
    physics = physics or PhysicsParams()
    spec = preset(preset_name)
    actuators = spec.actuators
    ramp = physics.deceleration or actuators.deceleration or physics.acceleration or actuators.acceleration
    deceleration = min(ramp, stored_braking(preset_name).deceleration)
    servo = stored_identifications()[preset_name]
    latency = params.dt + 1.0 / physics.sample_rate + servo.speed_delay + servo.speed_lag
    articulation = min([physical.articulation_limit] + [stop - STOP_MARGIN for _, stop in joint_stops(spec)])
    return VehicleLimits(
        braking_deceleration=deceleration,
        braking_latency=latency,
        steering_rate=physics.steering_rate or actuators.steering_rate,
        lateral_acceleration=physical.lateral_acceleration * spec.friction.sliding / REFERENCE_FRICTION,
        articulation_limit=articulation,
    )


def fleet_limits(presets, params: ControllerParams, physics: PhysicsParams | None = None):
    """One `VehicleLimits` per vehicle preset name, or None when the controller is not the physical one."""
    if params.physical is None:
        return None
    return [vehicle_limits(name, params, physics) for name in presets]
