"""Read a vehicle's kinematic state from MjData, and write its commands (ground truth at 50 Hz).

Everything is found by name (`pj_mujoco.model.mjcf.VehicleNames`), nothing by geometry guesswork:

    rear axle (x1, y1)   site v{i}/axle1, world frame [m]
    axles                sites v{i}/axle0..axle{N+1}: the virtual axles of pj_core's `axle_positions` [m]
    headings Θ0..ΘN      yaw of the segment bodies: tractor, cart0/drawbar, cart0/body, ... [rad]
    speed v0             forward velocity of the tractor's rear-axle frame, mj_objectVelocity(mjOBJ_XBODY) [m/s]
    steering φ           bicycle angle from the two knuckle angles, `actuation.bicycle_angle` [rad]
    rim speed            the drive servo's own speed reading, actuator_velocity of v{i}/drive (gear r times
                         the rear wheels' mean spin) [m/s]: what the brake controller compares with the command

A segment's heading is the yaw of its body's x axis, atan2(R[1,0], R[0,0]) of the body's world rotation:
the body x axis of a drawbar points from its dolly axle to its hitch and that of a cart body from its rear
axle to its turntable, which is Θj of the kinematic model (paper 3, eq. 1-2). The hitch's small pitch does not change
the yaw.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from pj_mujoco.model.ackermann import ackermann_angles, bicycle_angle
from pj_mujoco.model.mjcf import VehicleNames


@dataclass(frozen=True)
class VehicleHandles:
    """Ids of one vehicle's named parts in a compiled model (`vehicle_handles`)."""

    index: int
    segment_bodies: tuple[int, ...]  # N+1 body ids, tractor first
    axle_sites: tuple[int, ...]  # N+2 site ids, front axle of the tractor first
    knuckle_qpos: tuple[int, int]  # qpos addresses of the left and right knuckle hinges
    drive: int  # actuator ids
    steer: tuple[int, int]
    brakes: tuple[int, ...]  # service-brake actuator ids of the braked wheels (front left first); () = none
    wheelbase: float  # l0 [m], from the axle sites
    track: float  # front track [m], from the knuckle bodies

    @property
    def n_trailers(self) -> int:
        return len(self.segment_bodies) - 1


def _id(model: mujoco.MjModel, kind: mujoco.mjtObj, name: str) -> int:
    index = mujoco.mj_name2id(model, kind, name)
    if index < 0:
        raise ValueError(f"the model has no {kind.name.removeprefix('mjOBJ_').lower()} named {name!r}")
    return index


def n_vehicles(model: mujoco.MjModel) -> int:
    """How many vehicles v0, v1, ... the model holds."""
    count = 0
    while mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, VehicleNames(count).tractor()) >= 0:
        count += 1
    return count


def vehicle_handles(model: mujoco.MjModel, index: int) -> VehicleHandles:
    """Look up vehicle `index`'s segments, axle sites, knuckles and actuators by name."""
    names = VehicleNames(index)
    body, site = mujoco.mjtObj.mjOBJ_BODY, mujoco.mjtObj.mjOBJ_SITE
    segments = [_id(model, body, names.segment_body(0))]
    while mujoco.mj_name2id(model, body, names.segment_body(len(segments))) >= 0:
        segments.append(mujoco.mj_name2id(model, body, names.segment_body(len(segments))))
    sites = tuple(_id(model, site, names.axle(j)) for j in range(len(segments) + 1))
    joint = mujoco.mjtObj.mjOBJ_JOINT
    knuckles = [_id(model, joint, names.tractor(f"knuckle_{side}")) for side in ("left", "right")]
    actuator = mujoco.mjtObj.mjOBJ_ACTUATOR
    wheelbase = float(np.linalg.norm(model.site_pos[sites[0]] - model.site_pos[sites[1]]))
    knuckle_bodies = [_id(model, body, names.tractor(f"knuckle_{side}")) for side in ("left", "right")]
    track = float(np.linalg.norm(model.body_pos[knuckle_bodies[0]] - model.body_pos[knuckle_bodies[1]]))
    return VehicleHandles(
        index=index,
        segment_bodies=tuple(segments),
        axle_sites=sites,
        knuckle_qpos=tuple(int(model.jnt_qposadr[j]) for j in knuckles),
        drive=_id(model, actuator, names.drive),
        steer=(_id(model, actuator, names.steer("left")), _id(model, actuator, names.steer("right"))),
        brakes=_brakes(model, names),
        wheelbase=wheelbase,
        track=track,
    )


def _brakes(model: mujoco.MjModel, names: VehicleNames) -> tuple[int, ...]:
    """Ids of the vehicle's service-brake actuators (front left, front right, rear left, rear right, those of
    its braked axles); () for a vehicle without service brakes."""
    ids = [mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, names.brake(axle, side))
           for axle in ("front", "rear") for side in ("left", "right")]
    return tuple(i for i in ids if i >= 0)


def fleet_handles(model: mujoco.MjModel) -> list[VehicleHandles]:
    return [vehicle_handles(model, i) for i in range(n_vehicles(model))]


@dataclass(frozen=True)
class KinematicState:
    """One vehicle's state in pj_core's terms (paper 3, eq. 1-2).

    rear_axle  (2,)      (x1, y1) [m]
    headings   (N+1,)    Θ0..ΘN [rad], each in (−π, π]
    axles      (N+2, 2)  virtual axle positions, front axle of the tractor first [m]
    speed      v0        [m/s] forward speed of the rear-axle centre
    steering   φ         [rad] bicycle steering angle of the front wheels
    """

    rear_axle: np.ndarray
    headings: np.ndarray
    axles: np.ndarray
    speed: float
    steering: float


def segment_yaws(data: mujoco.MjData, bodies) -> np.ndarray:
    """Yaw [rad] of the x axis of each body in `bodies` (ids), atan2(R[1,0], R[0,0]): the segment headings Θj."""
    rotations = data.xmat[bodies]
    return np.arctan2(rotations[:, 3], rotations[:, 0])


def segment_headings(data: mujoco.MjData, handles: VehicleHandles) -> np.ndarray:
    """Θ0..ΘN [rad] of one vehicle: `segment_yaws` of its segment bodies."""
    return segment_yaws(data, list(handles.segment_bodies))


def read_state(model: mujoco.MjModel, data: mujoco.MjData, handles: VehicleHandles) -> KinematicState:
    """The kinematic state after mj_forward / mj_step (positions are those of the last kinematics pass)."""
    axles = data.site_xpos[list(handles.axle_sites), :2].copy()
    velocity = np.zeros(6)
    # mjOBJ_XBODY: the body frame (rear-axle centre), not the COM; result is [angular, linear], local frame.
    mujoco.mj_objectVelocity(model, data, mujoco.mjtObj.mjOBJ_XBODY, handles.segment_bodies[0], velocity, 1)
    left, right = (data.qpos[a] for a in handles.knuckle_qpos)
    return KinematicState(
        rear_axle=axles[1].copy(),
        headings=segment_headings(data, handles),
        axles=axles,
        speed=float(velocity[3]),
        steering=float(bicycle_angle(left, right)),
    )


def write_commands(data: mujoco.MjData, drive, steer_left, steer_right, wheelbase, track, speed, steering,
                   brakes=(), pedal=0.0) -> None:
    """Set drive servos to `speed` [m/s], knuckle servos to the Ackermann split of `steering` φ [rad] and the
    service-brake actuators `brakes` to `pedal` ∈ [0, 1].

    Every argument after `data` is a scalar or an array over vehicles (actuator ids, l0 [m], front track [m],
    commands), so one call writes a whole fleet; `brakes` is an array of brake actuator ids and `pedal` a
    scalar or one pedal per id. The limits of the command (ramp, rate) belong to `pj_core.actuation.CommandShaper`,
    when to brake to `braking.brake_pedal`; MuJoCo clamps to ctrlrange.
    """
    left, right = ackermann_angles(steering, wheelbase=wheelbase, track=track)
    data.ctrl[drive] = speed
    data.ctrl[steer_left] = left
    data.ctrl[steer_right] = right
    data.ctrl[list(brakes) if isinstance(brakes, tuple) else brakes] = pedal


def write_command(data: mujoco.MjData, handles: VehicleHandles, speed: float, steering: float,
                  pedal: float = 0.0) -> None:
    """`write_commands` for one vehicle (`pedal` on all four service brakes, if it has them)."""
    write_commands(data, handles.drive, *handles.steer, handles.wheelbase, handles.track, speed, steering,
                   handles.brakes, pedal)


def rim_speed(data: mujoco.MjData, drive) -> np.ndarray:
    """The drive servos' speed readings [m/s] (actuator ids `drive`, scalar or (H,)): gear r times the rear wheels'
    mean spin, as of the last mj_step (actuator_velocity)."""
    return data.actuator_velocity[drive]


@dataclass(frozen=True)
class FleetIndex:
    """Index arrays that read and write a whole fleet in one numpy operation each (the physics scene's loop).

    segment_bodies  (S,)     body ids of every segment of every vehicle, vehicle by vehicle, tractor first
    segment_slots   2×(S,)   (vehicle, segment) of each of those bodies: where it goes in a padded (H, N+1) array
    rear_axle_sites (H,)     site ids of the rear axles v{i}/axle1
    drive, steer_left, steer_right  (H,)  actuator ids;  wheelbase, track  (H,) [m]
    brakes          (B,)     service-brake actuator ids of every braked wheel of every vehicle
    brake_owner     (B,)     the vehicle (0..H−1) of each of those brakes
    """

    segment_bodies: np.ndarray
    segment_slots: tuple[np.ndarray, np.ndarray]
    rear_axle_sites: np.ndarray
    drive: np.ndarray
    steer_left: np.ndarray
    steer_right: np.ndarray
    wheelbase: np.ndarray
    track: np.ndarray
    brakes: np.ndarray
    brake_owner: np.ndarray

    @classmethod
    def of(cls, handles: list[VehicleHandles]) -> FleetIndex:
        counts = [len(h.segment_bodies) for h in handles]
        return cls(
            segment_bodies=np.concatenate([h.segment_bodies for h in handles]),
            segment_slots=(np.repeat(np.arange(len(handles)), counts), np.concatenate([np.arange(c) for c in counts])),
            rear_axle_sites=np.array([h.axle_sites[1] for h in handles]),
            drive=np.array([h.drive for h in handles]),
            steer_left=np.array([h.steer[0] for h in handles]),
            steer_right=np.array([h.steer[1] for h in handles]),
            wheelbase=np.array([h.wheelbase for h in handles]),
            track=np.array([h.track for h in handles]),
            brakes=np.array([b for h in handles for b in h.brakes], dtype=int),
            brake_owner=np.array([i for i, h in enumerate(handles) for _ in h.brakes], dtype=int),
        )

    def rear_axles(self, data: mujoco.MjData) -> np.ndarray:
        """(H, 2) rear-axle positions (x1, y1) [m] of the last kinematics pass."""
        return data.site_xpos[self.rear_axle_sites, :2].copy()

    def yaws(self, data: mujoco.MjData) -> np.ndarray:
        """(S,) segment headings in (−π, π] [rad], to be placed at `segment_slots`."""
        return segment_yaws(data, self.segment_bodies)

    def rim_speeds(self, data: mujoco.MjData) -> np.ndarray:
        """(H,) the drive servos' speed readings [m/s] (`rim_speed`)."""
        return rim_speed(data, self.drive)

    def write(self, data: mujoco.MjData, speed, steering, pedal=0.0) -> None:
        """Command every vehicle: (H,) speeds [m/s], steering angles φ [rad] and brake pedals in [0, 1]
        (scalar or (H,); vehicles without service brakes ignore theirs)."""
        pedal = np.broadcast_to(np.asarray(pedal, dtype=float), self.drive.shape)
        write_commands(data, self.drive, self.steer_left, self.steer_right, self.wheelbase, self.track,
                       speed, steering, self.brakes, pedal[self.brake_owner])
