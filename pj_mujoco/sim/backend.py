"""What the physics scene steps: the fleet in MuJoCo behind one small protocol, with two implementations.

    FleetBackend   the whole fleet in one MjModel, stepped by mj_step (the default; the goldens run it)
    SplitBackend   one MjModel per vehicle, stepped in C threads by `mujoco.batch` (`pj_mujoco.sim.split`,
                   opt-in with PhysicsParams.split_vehicles)

A backend is built from the vehicles' specs, start poses and first goals, and the physics clock; the scene
(`pj_mujoco.sim.scene`) owns the controller, the command shaper and the judge, and asks its backend to

    reset()                          put every vehicle at its start (mj_resetData + mj_forward)
    advance(speeds, steerings, samples)
                                     step K physics steps with the shaped commands (K, H) [m/s], [rad], the brake
                                     controller on the pedal every step; return the readings taken after the
                                     substeps j in `samples` (1..K)
    read()                           the reading now: rear axles (H, 2) [m] and segment yaws (S,) [rad] in
                                     `segment_slots` order
    problem()                        what went wrong in the physics, if anything (a NaN state, a MuJoCo warning)

as dm_control's Physics does with its physics steps per control step. A reading is the ground truth: the
virtual rear axles (midpoints of the wheel centres, sites v{i}/axle1) and the segment headings.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Protocol

import mujoco
import numpy as np

from pj_mujoco.model.mjcf import fleet_spec
from pj_mujoco.model.vehicle_spec import VehicleSpec
from pj_mujoco.sim.brakes import brake_pedal
from pj_mujoco.sim.state import FleetIndex, fleet_handles

Reading = tuple[np.ndarray, np.ndarray]
"""(rear axles (H, 2) [m], segment yaws (S,) in (−π, π] [rad])."""


class PhysicsBackend(Protocol):
    """The fleet in MuJoCo as the physics scene steps it (module docstring)."""

    segment_slots: tuple[np.ndarray, np.ndarray]
    """(vehicle, segment) of each of the (S,) segment yaws of a reading."""

    def reset(self) -> None: ...

    def advance(self, speeds: np.ndarray, steerings: np.ndarray, samples: Sequence[int]) -> list[Reading]: ...

    def read(self) -> Reading: ...

    def problem(self) -> str | None: ...


class FleetBackend:
    """The whole fleet in one MjModel and one MjData, stepped by mj_step.

    specs, poses, goals: as `mjcf.fleet_spec`; timestep [s]: the physics step; brake_saturation, brake_span: (H,)
    the brake controller's e_sat and Δv_b per vehicle (`pj_mujoco.sim.brakes`). `spec`, `model`, `data`, `handles`
    and `index` are open to a video or a viewer that films the run.
    """

    def __init__(self, specs: Sequence[VehicleSpec], poses, goals, *, timestep: float,
                 brake_saturation: np.ndarray, brake_span: np.ndarray, name: str = "scene"):
        self.spec = fleet_spec(specs, poses, goals, timestep=timestep, name=name)
        self.model = self.spec.compile()
        self.data = mujoco.MjData(self.model)
        self.handles = fleet_handles(self.model)
        self.index = FleetIndex.of(self.handles)
        self.segment_slots = self.index.segment_slots
        self.brake_saturation, self.brake_span = brake_saturation, brake_span

    def reset(self) -> None:
        mujoco.mj_resetData(self.model, self.data)
        mujoco.mj_forward(self.model, self.data)

    def read(self) -> Reading:
        """The reading now. mj_step leaves xmat and site_xpos at the kinematics of the step's start, one timestep
        behind qpos: mj_kinematics brings them to now (without it the articulation lags the hinge angles by ~0.3°
        in a turn)."""
        mujoco.mj_kinematics(self.model, self.data)
        return self.index.rear_axles(self.data), self.index.yaws(self.data)

    def advance(self, speeds: np.ndarray, steerings: np.ndarray, samples: Sequence[int]) -> list[Reading]:
        readings = []
        model, data, index = self.model, self.data, self.index
        for k in range(len(speeds)):
            pedal = brake_pedal(index.rim_speeds(data), speeds[k], self.brake_saturation, self.brake_span)
            index.write(data, speeds[k], steerings[k], pedal)
            mujoco.mj_step(model, data)
            if k + 1 in samples:
                readings.append(self.read())
        return readings

    def problem(self) -> str | None:
        data = self.data
        if not (np.isfinite(data.qpos).all() and np.isfinite(data.qvel).all()):
            return "NaN or inf in the MuJoCo state (qpos/qvel)"
        fired = np.flatnonzero(data.warning.number)
        if len(fired):
            warning = data.warning[int(fired[0])]
            return f"MuJoCo warning {mujoco.mjtWarning(int(fired[0])).name} (info {warning.lastinfo})"
        return None
