"""The brake controller: when the service brakes come on.

It blends, as an electric tractor's does: the drive servo brakes first (its force kv·(v_cmd − v_rim) is
negative whenever the rim speed is above the command) and the friction brakes take what it cannot, beyond its
force limit:

    excess  e   = v_rim − v_cmd                [m/s]  rim speed (the drive servo's own reading) above the command
    e_sat       = F_max / kv                   [m/s]  where the drive servo's force saturates (`mjcf.drive_servo`)
    pedal       = clip((e − e_sat) / Δv_b, 0, 1)      full Δv_b = BrakeSpec.full_pedal_excess beyond e_sat

So a ramp that the drive follows by itself (the 1 m/s² CommandShaper ramp: e ≈ τ_v·a = 0.2 m/s below
e_sat = 0.29-0.40 m/s) never touches the brakes, and a step to v = 0 from 4 m/s is full pedal. A wheel that
locks reads a rim speed below the command and releases its brake. What a stop then looks like is measured in
`pj_mujoco.identify.braking`.
"""

from __future__ import annotations

import numpy as np

from pj_mujoco.model import mjcf
from pj_mujoco.model.vehicle_spec import VehicleSpec


def saturation_excess(spec: VehicleSpec) -> float:
    """e_sat [m/s]: the excess of rim speed over command at which the drive servo's force saturates."""
    gain, force = mjcf.drive_servo(spec)
    return force / gain


def brake_pedal(rim_speed, speed_command, saturation, full_excess):
    """Pedal ∈ [0, 1] = clip((v_rim − v_cmd − e_sat) / Δv_b, 0, 1) (module docstring); broadcasts over vehicles.

    rim_speed, speed_command [m/s]; saturation e_sat [m/s] (`saturation_excess`); full_excess Δv_b [m/s].
    """
    return np.clip((np.asarray(rim_speed) - speed_command - saturation) / full_excess, 0.0, 1.0)
