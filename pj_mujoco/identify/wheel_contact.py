"""Open-loop checks of a wheel collision shape (`VehicleSpec.wheel_shape`): what the no-slip model assumes, measured.

The kinematic model assumes wheels that roll without slip and steer without resistance. Each collision shape
breaks that in its own way; three open-loop experiments on one vehicle (`mjcf.vehicle_spec_model`, parked
`SETTLE` s first, commands through the preset's `CommandShaper` as in the scene) measure by how much:

    straight   v_ref = `SPEED`, φ = 0 for `STRAIGHT_S` s
               drive_slip     1 − (distance the rear axle covered) / (rim speed integrated) [-]
               crab_angle     the rear axle's side-slip angle atan(v_y / v_x) in the tractor frame, mean over the
                              last half [rad]: a vehicle that drives straight but moves sideways crabs
    turn       v_ref = `SPEED`, φ_ref = `TURN_STEERING` for `TURN_S` s
               slip_angle     the rear axle's side-slip angle in the settled turn (mean over the last half) [rad]:
                              the no-slip model has 0 (MuJoCo's soft contacts creep)
               steering_error (φ_ref − φ measured from the knuckles) / φ_ref in the settled turn [-]
    parked     v_ref = 0, φ_ref = `TURN_STEERING` steered at a standstill for `TURN_S` s
               scrub_error    (φ_ref − φ measured) / φ_ref at the end [-]: a contact patch that resists turning
                              about the kingpin (scrub) holds the knuckle servo off its target
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco
import numpy as np

from pj_core.actuation import CommandShaper
from pj_mujoco.model import mjcf
from pj_mujoco.model.vehicle_spec import VehicleSpec
from pj_mujoco.params import PhysicsParams
from pj_mujoco.sim.state import fleet_handles, read_state, rim_speed, write_command

SETTLE = 0.5
"""Seconds parked before an experiment (the wheels settle into their soft contacts)."""
SPEED = 2.0
"""Speed of the straight and the turn [m/s]."""
TURN_STEERING = math.radians(20.0)
"""Steering of the turn and of the parked steer [rad]."""
STRAIGHT_S = 12.0
TURN_S = 12.0


@dataclass(frozen=True)
class ContactChecks:
    """What the three experiments measured (module docstring): drive_slip, crab_angle [rad], slip_angle [rad],
    steering_error, scrub_error [-], and the solver's mean iterations per step."""

    drive_slip: float
    crab_angle: float
    slip_angle: float
    steering_error: float
    scrub_error: float
    solver_iterations: float


def _drive(spec: VehicleSpec, speed: float, steering: float, duration: float, timestep: float):
    """Run one experiment; per physics step after the settling: (rear-axle speed in the tractor frame (vx, vy),
    rim speed, measured φ, rear axle (x, y)) and the mean solver iterations."""
    model = mjcf.vehicle_spec_model(spec, timestep=timestep).compile()
    data = mujoco.MjData(model)
    handles = fleet_handles(model)[0]
    shaper = CommandShaper([spec.actuators], spec.tractor.steering_range)
    for _ in range(round(SETTLE / timestep)):
        write_command(data, handles, 0.0, 0.0)
        mujoco.mj_step(model, data)
    rows, iterations = [], []
    velocity = np.zeros(6)
    for _ in range(round(duration / timestep)):
        v, phi = shaper.step(np.array([speed]), np.array([steering]), timestep)
        write_command(data, handles, float(v[0]), float(phi[0]))
        mujoco.mj_step(model, data)
        iterations.append(int(data.solver_niter[0]))
        state = read_state(model, data, handles)
        mujoco.mj_objectVelocity(model, data, mujoco.mjtObj.mjOBJ_XBODY, handles.segment_bodies[0], velocity, 1)
        rows.append((velocity[3], velocity[4], float(rim_speed(data, handles.drive)), state.steering,
                     *state.rear_axle))
    return np.array(rows), float(np.mean(iterations))


def open_loop_checks(spec: VehicleSpec, timestep: float = PhysicsParams.timestep) -> ContactChecks:
    """The three experiments of the module docstring on `spec` (with its wheel_shape)."""
    straight, iters_straight = _drive(spec, SPEED, 0.0, STRAIGHT_S, timestep)
    distance = float(np.hypot(*np.diff(straight[:, 4:6], axis=0).T).sum())
    rolled = float(straight[:, 2].sum() * timestep)
    half = len(straight) // 2
    crab = float(np.mean(np.arctan2(straight[half:, 1], straight[half:, 0])))
    turn, iters_turn = _drive(spec, SPEED, TURN_STEERING, TURN_S, timestep)
    slip = float(np.mean(np.arctan2(turn[half:, 1], turn[half:, 0])))
    steering_error = float((TURN_STEERING - np.mean(turn[half:, 3])) / TURN_STEERING)
    parked, iters_parked = _drive(spec, 0.0, TURN_STEERING, TURN_S, timestep)
    scrub_error = float((TURN_STEERING - parked[-1, 3]) / TURN_STEERING)
    return ContactChecks(drive_slip=1.0 - distance / rolled, crab_angle=crab, slip_angle=slip,
                         steering_error=steering_error, scrub_error=scrub_error,
                         solver_iterations=(iters_straight + iters_turn + iters_parked) / 3)
