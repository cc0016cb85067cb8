"""Low-speed swept path of a baggage train on a 12.5 m-radius 90° turn: physics against the kinematic model.

The vehicle-dynamics field rates an articulated vehicle's low-speed turning by the paths its parts sweep when
the steer axle follows a 12.5 m-radius circle through 90° (the SAE J695 / Australian PBS low-speed turn):

    the manoeuvre   the tractor's front-axle centre follows the reference path: `TurnParams.entry` m straight
                    (+x), a left arc of `radius` R through `angle`, then straight on until the last axle has
                    left the arc; at a constant low speed (the preset's ramp from rest), steered by the Stanley law
                    on the front axle, φ = wrap(θ_ref − Θ0) − atan(k·e / v) (e: the front axle's signed offset to
                    the left of the path), clipped to ±φ_max: on the arc its fixed point is sin φ = l0 / R, the
                    front wheels tangent to the circle
    off_tracking    the largest distance of the last axle's centre from the reference path [m]: how far the
                    rearmost axle cuts inside the steer axle's path ("maximum low-speed off-tracking")
    swept_width     the largest radial width, in any 1° sector of the arc about its centre, between the outermost
                    body corner and the innermost wheel of the whole train [m]
    front_swing     how far the tractor body's outer front corner swings outside the outer front wheel's path,
                    radially in the same sector [m]
    rear_swing      how far a body's outer rear corner swings outward (to the right of the entry lane) beyond its
                    place on the entry straight (y = −width/2), the largest over the bodies [m] ("tail swing";
                    the tractor's 0.55 m rear overhang swings most, a cart's 0.3 m little)
    steady_state    the closed form of the chain on an endless arc: R_0 = sqrt(R² − l0²), R_j =
                    sqrt(R_{j−1}² + a_{j−1}² − l_j²) (a: hitch offsets, 0 on-axle); off-tracking R − R_N [m]

`swept_path_table` gives them per vehicle preset for the kinematic model (`pj_core.kinematics`, instant steering)
and for MuJoCo (the preset's actuators through the scene's command shaper), with the same controller and the
same geometry (bodies as boxes from the presets' dimensions, placed on the measured axles and headings).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from pj_core import kinematics
from pj_core.checks import require, require_positive
from pj_core.vehicle import wrap_angle
from pj_mujoco.model.vehicle_spec import VehicleSpec, hitch_offsets, kinematic_lengths, preset


@dataclass(frozen=True)
class TurnParams:
    """The low-speed turn.

    radius   R       [m]      radius of the front-axle path (12.5 m: the field's standard turn)
    angle    -       [rad]    turn angle (90°)
    speed    v       [m/s]    cruise speed (low: 1 m/s, no lateral dynamics to speak of)
    entry    -       [m]      straight before the arc (the train starts aligned on it, at rest)
    gain     k       [1/s]    Stanley cross-track gain
    spacing  -       [m]      resolution of the reference path
    dt       Δt      [s]      control step (the controller's 20 Hz)
    """

    radius: float = 12.5
    angle: float = math.pi / 2
    speed: float = 1.0
    entry: float = 20.0
    gain: float = 1.0
    spacing: float = 0.02
    dt: float = 0.05

    def __post_init__(self) -> None:
        require_positive("TurnParams", radius=self.radius, speed=self.speed, entry=self.entry, gain=self.gain,
                         spacing=self.spacing, dt=self.dt)
        require(0 < self.angle <= 1.5 * math.pi, "TurnParams", "angle", self.angle, "in (0, 3π/2] rad")


@dataclass(frozen=True)
class TurnTrace:
    """A train through the turn, sampled every control step.

    axles     (K, N+2, 2)  virtual axle centres, the tractor's front axle first [m]
    headings  (K, N+1)     segment headings Θ0..ΘN [rad]
    """

    axles: np.ndarray
    headings: np.ndarray


def reference_path(params: TurnParams, exit_length: float, behind: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """((M, 2) points, (M,) headings) of the front-axle path: straight to the origin along +x from `entry` + `behind`
    m before it (the train stands on the part behind), the left arc about (0, R), then `exit_length` m straight on."""
    r, angle = params.radius, params.angle
    entry = np.arange(-params.entry - behind, 0.0, params.spacing)
    arc = np.arange(0.0, r * angle, params.spacing) / r
    out = np.arange(0.0, exit_length + params.spacing, params.spacing)
    end = np.array([r * math.sin(angle), r * (1 - math.cos(angle))])
    points = np.vstack([np.column_stack([entry, np.zeros_like(entry)]),
                        np.column_stack([r * np.sin(arc), r * (1 - np.cos(arc))]),
                        end + out[:, None] * np.array([math.cos(angle), math.sin(angle)])])
    headings = np.concatenate([np.zeros_like(entry), arc, np.full(len(out), angle)])
    return points, headings


def stanley_steering(front_axle: np.ndarray, heading: float, speed: float, path, params: TurnParams,
                     phi_max: float) -> float:
    """φ of the Stanley law on the front axle (module docstring) [rad]."""
    points, headings = path
    k = int(np.argmin(np.hypot(*(points - front_axle).T)))
    tangent = np.array([math.cos(headings[k]), math.sin(headings[k])])
    offset = front_axle - points[k]
    left = tangent[0] * offset[1] - tangent[1] * offset[0]
    phi = float(wrap_angle(headings[k] - heading)) - math.atan2(params.gain * left, max(speed, 0.1))
    return float(np.clip(phi, -phi_max, phi_max))


def chain_axles(rear_axle: np.ndarray, headings: np.ndarray, lengths) -> np.ndarray:
    """(N+2, 2) axle centres of an on-axle chain (front axle first) from its rear axle and headings."""
    axles = [rear_axle + lengths[0] * np.array([math.cos(headings[0]), math.sin(headings[0])]), rear_axle]
    for j, length in enumerate(lengths[1:], start=1):
        axles.append(axles[-1] - length * np.array([math.cos(headings[j]), math.sin(headings[j])]))
    return np.array(axles)


def _train_length(spec: VehicleSpec) -> float:
    return float(sum(kinematic_lengths(spec)))


def _exit_length(spec: VehicleSpec) -> float:
    return _train_length(spec) + 5.0


PATH_MARGIN = 5.0
"""Reference path behind the start, beyond the train's kinematic length [m]: room for off-axle hitches (at most
1 m each, `pj_studies.validation.VALIDITY_PARAMETERS`) that make the physical train longer."""


def _path(spec: VehicleSpec, params: TurnParams):
    return reference_path(params, _exit_length(spec), behind=_train_length(spec) + PATH_MARGIN)


def _done(front_axle: np.ndarray, path_end: np.ndarray) -> bool:
    return float(np.hypot(*(front_axle - path_end))) < 0.5


def kinematic_turn(spec: VehicleSpec, params: TurnParams = TurnParams()) -> TurnTrace:
    """The kinematic model (eq. 1-2, instant speed and steering) through the turn."""
    lengths = np.array(kinematic_lengths(spec))
    path = _path(spec, params)
    rear = np.array([-params.entry - lengths[0], 0.0])
    headings = np.zeros(len(lengths))
    axles, all_headings = [], []
    phi_max = spec.tractor.steering_range
    for _ in range(_max_steps(spec, params)):
        front = chain_axles(rear, headings, lengths)
        axles.append(front)
        all_headings.append(headings.copy())
        if _done(front[0], path[0][-1]):
            break
        phi = stanley_steering(front[0], headings[0], params.speed, path, params, phi_max)
        rear, headings = kinematics.step(rear, headings, lengths, params.speed, phi, params.dt)
    return TurnTrace(np.array(axles), np.array(all_headings))


def _max_steps(spec: VehicleSpec, params: TurnParams) -> int:
    distance = params.entry + params.radius * params.angle + _exit_length(spec)
    return int(3 * distance / (params.speed * params.dt)) + 200


def physics_turn(spec: VehicleSpec, params: TurnParams = TurnParams(), timestep: float | None = None) -> TurnTrace:
    """MuJoCo through the turn: the same Stanley law on the measured state, through the preset's command shaper."""
    import mujoco

    from pj_core.actuation import CommandShaper
    from pj_mujoco.model.mjcf import fleet_spec
    from pj_mujoco.params import PhysicsParams
    from pj_mujoco.sim.state import FleetIndex, fleet_handles, segment_headings

    timestep = timestep or PhysicsParams().timestep
    lengths = kinematic_lengths(spec)
    path = _path(spec, params)
    start = (-params.entry - lengths[0], 0.0, 0.0)
    model = fleet_spec([spec], [start], timestep=timestep, name="turn").compile()
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    handles = fleet_handles(model)
    index = FleetIndex.of(handles)
    sites = list(handles[0].axle_sites)
    shaper = CommandShaper([spec.actuators], spec.tractor.steering_range)
    substeps = round(params.dt / timestep)
    axles, all_headings = [], []
    unwrapped = None
    for _ in range(_max_steps(spec, params)):
        mujoco.mj_kinematics(model, data)
        measured = data.site_xpos[sites, :2].copy()
        yaws = segment_headings(data, handles[0])
        unwrapped = yaws if unwrapped is None else unwrapped + wrap_angle(yaws - unwrapped)
        axles.append(measured)
        all_headings.append(unwrapped.copy())
        if _done(measured[0], path[0][-1]):
            break
        phi = stanley_steering(measured[0], unwrapped[0], params.speed, path, params, spec.tractor.steering_range)
        for _ in range(substeps):
            speed, steering = shaper.step(np.array([params.speed]), np.array([phi]), timestep)
            index.write(data, speed, steering, 0.0)
            mujoco.mj_step(model, data)
    return TurnTrace(np.array(axles), np.array(all_headings))


# --- the measures ------------------------------------------------------------------------------------------------


def _box_corners(centre: np.ndarray, heading: np.ndarray, length: float, width: float) -> np.ndarray:
    """(K, 4, 2) corners front-left, front-right, rear-right, rear-left of boxes centred at (K, 2), headings (K,)."""
    forward = np.stack([np.cos(heading), np.sin(heading)], axis=-1)
    left = np.stack([-np.sin(heading), np.cos(heading)], axis=-1)
    signs = ((1, 1), (1, -1), (-1, -1), (-1, 1))
    return np.stack([centre + a * length / 2 * forward + b * width / 2 * left for a, b in signs], axis=1)


def body_corners(spec: VehicleSpec, trace: TurnTrace) -> list[np.ndarray]:
    """Per body (tractor, then each cart body) its (K, 4, 2) corners, boxes as `pj_mujoco.model.mjcf` draws them."""
    length, width, _ = spec.tractor.body_size
    rear = trace.axles[:, 1]
    forward = np.stack([np.cos(trace.headings[:, 0]), np.sin(trace.headings[:, 0])], axis=-1)
    boxes = [_box_corners(rear + (length / 2 - spec.tractor.body_rear) * forward[:, :], trace.headings[:, 0],
                          length, width)]
    for k, cart in enumerate(spec.carts):
        j = 2 * k + 2  # the body segment of cart k; its rear axle is axle j + 1
        heading = trace.headings[:, j]
        ahead = np.stack([np.cos(heading), np.sin(heading)], axis=-1)
        centre = trace.axles[:, j + 1] + cart.wheelbase / 2 * ahead
        boxes.append(_box_corners(centre, heading, cart.body_size[0], cart.body_size[1]))
    return boxes


def wheel_points(spec: VehicleSpec, trace: TurnTrace) -> np.ndarray:
    """(K, 2·(N+2), 2) wheel centres of every axle: the axle centre ± track/2 across the segment's heading (the
    tractor's front wheels across the tractor's)."""
    tracks = [spec.tractor.track, spec.tractor.track]
    segment = [0, 0]
    for k, cart in enumerate(spec.carts):
        tracks += [cart.track, cart.track]
        segment += [2 * k + 1, 2 * k + 2]
    points = []
    for a, (track, j) in enumerate(zip(tracks, segment, strict=True)):
        left = np.stack([-np.sin(trace.headings[:, j]), np.cos(trace.headings[:, j])], axis=-1)
        points += [trace.axles[:, a] + track / 2 * left, trace.axles[:, a] - track / 2 * left]
    return np.stack(points, axis=1)


def _polar(points: np.ndarray, params: TurnParams) -> tuple[np.ndarray, np.ndarray]:
    """(radius from the arc's centre, angle swept from the arc's start [rad]) of (..., 2) points."""
    relative = points - np.array([0.0, params.radius])
    return np.hypot(relative[..., 0], relative[..., 1]), np.arctan2(relative[..., 0], -relative[..., 1])


def steady_state_offtracking(spec: VehicleSpec, radius: float) -> float:
    """R − R_N of the chain on an endless arc whose front axle runs on `radius` [m] (module docstring).

    R_0 = sqrt(R² − l0²); each hitch a_j behind its axle runs on sqrt(R_j² + a_j²) and the next axle l_{j+1}
    inside that: R_{j+1} = sqrt(R_j² + a_j² − l_{j+1}²) (`vehicle_spec.hitch_offsets`; on-axle: a_j = 0).
    """
    lengths, offsets = kinematic_lengths(spec), hitch_offsets(spec)
    r_squared = radius**2 - lengths[0] ** 2
    for j, length in enumerate(lengths[1:]):
        r_squared += offsets[j] ** 2 - length**2
        if r_squared <= 0:
            raise ValueError(f"no steady state on a {radius} m arc: the train is longer than the turn allows")
    return radius - math.sqrt(r_squared)


def turn_measures(spec: VehicleSpec, trace: TurnTrace, params: TurnParams = TurnParams()) -> dict[str, float]:
    """off_tracking, swept_width, front_swing, rear_swing [m] of one trace (module docstring)."""
    path, _ = _path(spec, params)
    last = trace.axles[:, -1]
    distance = np.min(np.hypot(last[:, None, 0] - path[None, ::5, 0], last[:, None, 1] - path[None, ::5, 1]), axis=1)
    boxes = body_corners(spec, trace)
    corners = np.concatenate(boxes, axis=1)
    wheels = wheel_points(spec, trace)
    r_corner, a_corner = _polar(corners, params)
    r_wheel, a_wheel = _polar(wheels, params)
    sectors = np.arange(0.0, params.angle, math.radians(1.0))
    width, front = 0.0, 0.0
    # the tractor's outer (right) front corner is box 0 corner 1; the outer front wheel is wheel 1 (front right)
    r_front_corner, a_front_corner = r_corner[:, 1], a_corner[:, 1]
    r_front_wheel, a_front_wheel = r_wheel[:, 1], a_wheel[:, 1]
    for low in sectors:
        high = low + math.radians(1.0)
        outer = r_corner[(a_corner >= low) & (a_corner < high)]
        inner = r_wheel[(a_wheel >= low) & (a_wheel < high)]
        if outer.size and inner.size:
            width = max(width, float(outer.max() - inner.min()))
        corner = r_front_corner[(a_front_corner >= low) & (a_front_corner < high)]
        wheel = r_front_wheel[(a_front_wheel >= low) & (a_front_wheel < high)]
        if corner.size and wheel.size:
            front = max(front, float(corner.max() - wheel.max()))
    widths = [spec.tractor.body_size[1], *(cart.body_size[1] for cart in spec.carts)]
    rear_swing = max(max(0.0, float(-box[:, 2, 1].min() - w / 2)) for box, w in zip(boxes, widths, strict=True))
    return {"off_tracking": float(distance.max()), "swept_width": width, "front_swing": front,
            "rear_swing": rear_swing}


def swept_path_table(presets=("baggage-1cart", "baggage-2cart", "baggage-3cart", "baggage-4cart"),
                     params: TurnParams = TurnParams(), timestep: float | None = None, physical=None):
    """One row per vehicle preset: the measures of the kinematic model and of MuJoCo, their differences, and the
    steady-state off-tracking of the on-axle chain (a pandas DataFrame).

    physical: VehicleSpec -> VehicleSpec, the MuJoCo vehicle made from the preset (default: the preset itself);
    the kinematic model and the measures' geometry keep the preset (a real vehicle that differs from the nominal).
    """
    import pandas as pd

    rows = []
    for name in presets:
        spec = preset(name)
        kinematic = turn_measures(spec, kinematic_turn(spec, params), params)
        real = spec if physical is None else physical(spec)
        physics = turn_measures(spec, physics_turn(real, params, timestep), params)
        row = {"preset": name, "carts": spec.n_carts,
               "steady_state_off_tracking": steady_state_offtracking(spec, params.radius)}
        for key in kinematic:
            row[f"kinematic_{key}"] = kinematic[key]
            row[f"physics_{key}"] = physics[key]
            row[f"difference_{key}"] = physics[key] - kinematic[key]
        rows.append(row)
    return pd.DataFrame(rows)
