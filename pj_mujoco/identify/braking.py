"""What a vehicle's stop looks like in MuJoCo, measured on the model and stored with the vehicle presets
(`pj_mujoco.model.identified.stored_braking` reads it; the brake controller is `pj_mujoco.sim.brakes`).

A stop, measured (`identify_braking`): the vehicle runs straight at 4 m/s (reached through the command
ramp, then held), and at t = 0 the speed command steps to 0 without a ramp (what the vehicle can do, not
what the CommandShaper lets it do), the brake controller above on the pedal:

    deceleration        a_b  [m/s²]  mean fully developed deceleration, UNECE R13 Annex 4's definition:
                                     (v_b² − v_e²) / (2 (s_e − s_b)) between v_b = 0.8 v0 and v_e = 0.1 v0
    latency             t_b  [s]     from the command until the deceleration first reaches 10 % of a_b
    stopping_distance        [m]     from the command until the train is at rest (speed < 1 mm/s)
    stopping_time            [s]     from the command until the speed is below 1 % of v0
"""

from __future__ import annotations

import json
from dataclasses import asdict
from pathlib import Path

import mujoco
import numpy as np

from pj_core.actuation import CommandShaper
from pj_mujoco.model import mjcf
from pj_mujoco.model.identified import START_SPEED, BrakingResponse
from pj_mujoco.model.vehicle_spec import PRESETS, VehicleSpec
from pj_mujoco.params import PhysicsParams
from pj_mujoco.sim import state
from pj_mujoco.sim.brakes import brake_pedal, saturation_excess


def identify_braking(spec: VehicleSpec, *, timestep: float = PhysicsParams.timestep, speed: float = START_SPEED,
                     duration: float = 8.0) -> BrakingResponse:
    """Drive `spec` straight at `speed` [m/s] in MuJoCo, step the speed command to 0 and measure the stop.

    The approach goes through the CommandShaper's ramp and holds `speed` for 2 s; the stop is a raw step with
    the brake controller (`brake_pedal`) on the pedal where the vehicle has service brakes. duration [s]: how
    long the stop is simulated (the presets rest after 2-4 s).
    """
    if not 0 < speed <= spec.actuators.top_speed:
        raise ValueError(f"identify_braking speed must be in (0, {spec.actuators.top_speed}] m/s; got {speed!r}")
    model = mjcf.vehicle_spec_model(spec, timestep=timestep).compile()
    data = mujoco.MjData(model)
    handles = state.vehicle_handles(model, 0)
    shaper = CommandShaper(spec.actuators, spec.tractor.steering_range)
    mujoco.mj_forward(model, data)
    for _ in range(round((speed / spec.actuators.acceleration + 2.0) / timestep)):
        state.write_command(data, handles, shaper.step(speed, 0.0, timestep)[0], 0.0)
        mujoco.mj_step(model, data)
    saturation = saturation_excess(spec)
    full = spec.brakes.full_pedal_excess if spec.brakes is not None else 1.0
    start_x = state.read_state(model, data, handles).rear_axle[0]
    v0 = state.read_state(model, data, handles).speed
    speeds, positions = [v0], [0.0]
    for _ in range(round(duration / timestep)):
        pedal = float(brake_pedal(state.rim_speed(data, handles.drive), 0.0, saturation, full))
        state.write_command(data, handles, 0.0, 0.0, pedal)
        mujoco.mj_step(model, data)
        now = state.read_state(model, data, handles)
        speeds.append(now.speed)
        positions.append(now.rear_axle[0] - start_x)
    warnings = [mujoco.mjtWarning(i).name for i, w in enumerate(data.warning) if w.number]
    if warnings:
        raise RuntimeError(f"identify_braking: MuJoCo warned {warnings} during the stop")
    return _response(np.arange(len(speeds)) * timestep, np.array(speeds), np.array(positions), v0)


def _response(time: np.ndarray, speed: np.ndarray, position: np.ndarray, v0: float) -> BrakingResponse:
    """The stop's numbers from its trace (time [s] from the command, forward speed [m/s], distance [m])."""
    if not speed[-1] < 1e-3:
        raise RuntimeError(f"identify_braking: still at {speed[-1]:.4f} m/s at the end of the stop; simulate longer")
    # R13's MFDD from the distances at which the speed first falls through 0.8 v0 and 0.1 v0.
    v_b, v_e = 0.8 * v0, 0.1 * v0
    b, e = int(np.argmax(speed <= v_b)), int(np.argmax(speed <= v_e))
    deceleration = (speed[b] ** 2 - speed[e] ** 2) / (2 * (position[e] - position[b]))
    rate = -np.diff(speed) / np.diff(time)
    onset = int(np.argmax(rate >= 0.1 * deceleration))
    return BrakingResponse(
        deceleration=float(deceleration),
        latency=float(time[onset + 1]),
        stopping_distance=float(position[-1]),
        stopping_time=float(time[int(np.argmax(speed <= 0.01 * v0))]),
    )


def identify_presets(*, timestep: float = PhysicsParams.timestep) -> dict:
    """{preset: {"brakes": BrakingResponse dict, "drive_only": ...}} for every vehicle preset, at `timestep`."""
    return {
        "timestep": timestep,
        "start_speed": START_SPEED,
        "presets": {name: {"brakes": asdict(identify_braking(spec, timestep=timestep)),
                           "drive_only": asdict(identify_braking(spec.without_brakes(), timestep=timestep))}
                    for name, spec in PRESETS.items()},
    }


def write_identified(path: Path) -> Path:
    """(Re)identify every preset and write them to `path` (`pj mjcf --identify-braking FILE`; the shipped file,
    which `stored_braking` reads, is `BRAKING_FILE`)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(identify_presets(), indent=2) + "\n")
    return path


