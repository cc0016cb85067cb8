"""Rerun recordings of twin and physics runs: every simulator overlaid and side by side, logged after the run.

The simulators produce traces (pj_core.run's trace format: one row per control step and HAV); this module
only reads them, logs static geometry once and everything that changes with `send_columns`, one call per
entity and component (STYLE 6), and declares the blueprint once. `<sim>` is the simulator ("twin",
"actuated", "physics"), `v<i>` the HAV (its scenario name, e.g. tug-a, is its label), `segment<j>` its
kinematic segment (0 = truck/tractor, j = trailer j: the trace's `theta_<j>`, pj_mujoco.model.mjcf's
`VehicleNames.segment_body`):

    world                                 static Transform3D   mirror y (Rerun's 2D views draw y down; the
                                                               scene's y points up)
    world/grid, world/scale, world/bounds static LineStrips2D  10 m grid and a 10 m scale bar over the scene;
                                                               the torus square (torus worlds only)
    world/goals/v<i>                      static Arrows2D      goal poses, labelled "<name> g<k>"
    world/<sim>/v<i>/segment<j>           Transform3D          the segment's frame: origin at its rear axle
                                                               (axle j+1), x along Θ_j; every step
                                          static LineStrips2D  its outline in that frame, to its real width
                                                               (`vehicle_shapes`: tractor body, thin drawbar,
                                                               cart bed; a paper truck/trailer 2.5 m wide)
    world/<sim>/v<i>/segment<j>/wheels    static LineStrips2D  its wheels (a line as long as the tyre's
                                                               diameter, as thick as its width)
    world/<sim>/v<i>/segment0/heading     static Arrows2D      the heading arrow ahead of the tractor
    world/<sim>/v<i>/path/driven          LineStrips2D         the rear axle's step-to-step increment; the
                                                               blueprint shows all of them up to the cursor
    world/<sim>/v<i>/path/planned         LineStrips2D         each Dubins path at the step it was planned
    world/<sim>/footprints/v<i>           Transform3D          at the rear axle (and mirrored, see below)
                                          static LineStrips2D  the footprint circle of radius d_i (eq. 5);
                                                               red while it overlaps another's (a collision)
    world/<sim>/footprints/v<i>/name      static Points2D      the scenario name above the circle
    world/<sim>/chains/v<i>               LineStrips2D         the polygonal chain through the axles (eq. 6)
    context/<sim>/v<i>/map                Image (RGB)          merged filtered interest C_F over (v, φ),
                                                               blocked cells red; rows = speeds (fastest at
                                                               the top), columns = steerings (left turn
                                                               left); a static scale: CONTEXT_CELL per cell
    context/<sim>/v<i>/axes               static Points2D      axis labels and legend of the map
    context/<sim>/v<i>/action             Points2D             the executed action (v, φ) on the map
    signals/v<i>/speed/<sim>              Scalars              v command and actual [m/s]
    signals/v<i>/steering/<sim>           Scalars              φ command and actual [deg]
    signals/v<i>/articulation/<sim>       Scalars              δ_j per joint [deg]
    signals/v<i>/articulation/limit       Scalars              ±δ^max, the jackknife limit [deg]
    signals/v<i>/events/<sim>/safety      Scalars (points)     jackknife and collision onsets of this HAV
    signals/v<i>/events/<sim>/outcome     Scalars (points)     its arrivals and the end of the run
    divergence/v<i>/<measure>/<pair>      Scalars              per pair (e.g. twin_physics) and measure
                                                               (position_error_m, heading_error_deg)
    divergence/v<i>/split/<pair>          Scalars (points)     the pair's first differing decision
    events/<sim>                          TextLog              "v0 tug-a collision (with v2 tug-c)", …,
                                                               "outcome deadlock after 869 steps"
    events/comparison                     TextLog              first differing decision per HAV and pair

The footprint and chain layers have their own subtrees (`world/<sim>/footprints`, `world/<sim>/chains`) so
that one click in the viewer's blueprint panel hides all of a simulator's footprints or chains.

"Actual" speed and steering come from the state, not from the actuators: over each control step, the arc
length of the rear axle's chord (s = c·(ΔΘ₀/2)/sin(ΔΘ₀/2), exact for a circular arc) divided by Δt, and
φ = atan(l0·ΔΘ₀/s) (eq. 1 solved for φ). For the ideal twin they equal the command; for the actuated twin
and MuJoCo they show the ramps, lags and slip.

Frames: the world's y is mirrored once at `world`; a footprint frame carries the mirror again, so that a
view whose origin is a footprint (the blueprint's "follow" view, which moves with one HAV without turning)
shows y up too. Timelines: `step` (sequence, the control step) and `sim_time` (duration, step · dt in s);
every temporal row carries both.

Positions are the trace's: on a torus the rear axle is wrapped into [0, size)², so a driven path would
jump across the square at the seam; its increments that cross the seam are left out, and planned paths
are wrapped and split there (`split_at_seam`). A vehicle is drawn from its wrapped rear axle, so near the
seam it pokes out of the square instead of reappearing on the far side.

Entry points: `log_run` (one simulator's run), `log_divergence`, `blueprint`, `write_recording` (a whole
.rrd with its default blueprint, and optionally a live viewer: `Viewer`), `write_twin_recording` (a
pj_core.run.RunResult alone) and `write_comparison_recording` (a pj_mujoco.harness.compare.Comparison). The pure
helpers `segment_frames`, `vehicle_shapes`, `actual_motion`, `overlap_intervals`, `split_at_seam`,
`driven_increments` and `context_image` build the arrays that are logged.
"""

from __future__ import annotations

import hashlib
import math
import uuid
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import rerun as rr
import rerun.blueprint as rrb

from pj_core.events import SAFETY_EVENTS, Event, EventKind, Outcome, hav_label
from pj_core.params import JackknifeParams
from pj_core.vehicle import HAVGeometry, axle_positions, wrap_angle
from pj_core.world import World
from pj_mujoco.harness.simulators import PAIR_NAMES, PAIRS

SIM_COLOURS: dict[str, tuple[int, int, int]] = {"twin": (66, 133, 244), "actuated": (40, 170, 90),
                                                 "physics": (234, 120, 20)}
"""Default colour per simulator (RGB); any other simulator name gets OTHER_COLOUR."""
OTHER_COLOUR = (170, 110, 200)
GOAL_COLOUR = (150, 150, 150)
BLOCKED_COLOUR = (210, 40, 40)
COLLISION_COLOUR = (235, 30, 30)
WHEEL_COLOUR = (40, 40, 40)
GRID_COLOUR = (60, 60, 60)
LIMIT_COLOUR = (220, 50, 50)

LINE_RADIUS = 0.08
"""Radius [m] of outline and path lines (scene units)."""
GOAL_ARROW = 4.0
"""Length [m] of the goal heading arrows."""
GRID_SPACING = 10.0
"""[m] between grid lines, and the length of the scale bar."""
CIRCLE_POINTS = 73
"""Points of a drawn footprint circle (72 chords)."""

_RESERVED = ("t", "hav", "step")
_MIRROR_Y = (1.0, -1.0, 1.0)
PLANE = World()


# --------------------------------------------------------------------------------------------- paths


def vehicle_path(sim: str, hav: int) -> str:
    return f"world/{sim}/v{hav}"


def segment_path(sim: str, hav: int, segment: int) -> str:
    return f"{vehicle_path(sim, hav)}/segment{segment}"


def driven_path(sim: str, hav: int) -> str:
    return f"{vehicle_path(sim, hav)}/path/driven"


def planned_path(sim: str, hav: int) -> str:
    return f"{vehicle_path(sim, hav)}/path/planned"


def footprint_path(sim: str, hav: int) -> str:
    return f"world/{sim}/footprints/v{hav}"


def chain_path(sim: str, hav: int) -> str:
    return f"world/{sim}/chains/v{hav}"


def goals_path(hav: int) -> str:
    return f"world/goals/v{hav}"


def context_path(sim: str, hav: int) -> str:
    return f"context/{sim}/v{hav}"


def signal_path(hav: int, signal: str, sim: str) -> str:
    """signal: "speed", "steering" or "articulation"."""
    return f"signals/v{hav}/{signal}/{sim}"


def marker_path(hav: int, sim: str, kind: str) -> str:
    """kind: "safety" or "outcome"."""
    return f"signals/v{hav}/events/{sim}/{kind}"


def divergence_path(hav: int, measure: str, pair: str) -> str:
    return f"divergence/v{hav}/{measure}/{pair}" if pair else f"divergence/v{hav}/{measure}"


def events_path(sim: str) -> str:
    return f"events/{sim}"


def expected_entity_paths(
    sim: str, lengths: Sequence[Sequence[float]], *, planned: Iterable[int] = (), context_havs: Iterable[int] = (),
    events: bool = True, safety_havs: Iterable[int] = (),
) -> set[str]:
    """The temporal entity paths `log_run` writes for one simulator: vehicles, footprints, chains, driven
    paths and signals of every HAV, planned paths of the HAVs in `planned`, context maps of `context_havs`,
    safety markers of `safety_havs`, the event log and outcome markers when `events` (static-only entities
    such as goals, grid, wheels and labels are not included)."""
    out = {events_path(sim)} if events else set()
    for i, hav_lengths in enumerate(lengths):
        out |= {segment_path(sim, i, j) for j in range(len(hav_lengths))}
        out |= {driven_path(sim, i), footprint_path(sim, i), chain_path(sim, i)}
        out |= {signal_path(i, name, sim) for name in ("speed", "steering", "articulation")}
        out.add(f"signals/v{i}/articulation/limit")
        if events:
            out.add(marker_path(i, sim, "outcome"))
    out |= {marker_path(int(i), sim, "safety") for i in safety_havs}
    out |= {planned_path(sim, int(i)) for i in planned}
    for i in context_havs:
        out |= {f"{context_path(sim, int(i))}/map", f"{context_path(sim, int(i))}/action"}
    return out


# ------------------------------------------------------------------------------------- pure helpers


def trace_columns(trace) -> dict[str, np.ndarray]:
    """A trace (dict of columns or pandas DataFrame) as a dict of numpy columns."""
    if hasattr(trace, "columns") and hasattr(trace, "to_numpy"):  # a DataFrame
        return {str(c): trace[c].to_numpy() for c in trace.columns}
    return {str(k): np.asarray(v) for k, v in trace.items()}


def time_step(columns: Mapping[str, np.ndarray]) -> float:
    """dt [s] of a trace: t / step over its rows with step > 0 (0.05 s if the trace has only step 0)."""
    step = np.asarray(columns["step"], dtype=float)
    moving = step > 0
    if not moving.any():
        return 0.05
    return float(np.median(np.asarray(columns["t"], dtype=float)[moving] / step[moving]))


def hav_rows(columns: Mapping[str, np.ndarray], hav: int) -> np.ndarray:
    """Row indices of one HAV, in step order."""
    rows = np.flatnonzero(np.asarray(columns["hav"]) == hav)
    return rows[np.argsort(np.asarray(columns["step"])[rows], kind="stable")]


def _state(columns: Mapping[str, np.ndarray], hav: int, n_segments: int):
    """(rows, rear (T, 2), headings (T, N+1)) of one HAV's finite rows, in step order."""
    rows = hav_rows(columns, hav)
    rear = np.stack([columns["x"][rows], columns["y"][rows]], axis=-1).astype(float)
    headings = np.stack([np.asarray(columns[f"theta_{j}"], dtype=float)[rows] for j in range(n_segments)], axis=-1)
    finite = np.isfinite(rear).all(axis=-1) & np.isfinite(headings).all(axis=-1)
    return rows[finite], rear[finite], headings[finite]


def segment_frames(columns: Mapping[str, np.ndarray], hav: int, lengths: Sequence[float]):
    """Per-step frames of one HAV's segments: origin (T, N+1, 2) [m] = each segment's rear axle (axle j+1
    of pj_core.vehicle.axle_positions), heading (T, N+1) [rad] = Θ_j. Rows with a non-finite position or
    heading are left out; the returned `rows` index the trace.
    returns (origin, heading, rows)
    """
    rows, rear, headings = _state(columns, hav, len(lengths))
    axles = axle_positions(rear, headings, lengths)  # (T, N+2, 2)
    return axles[:, 1:], headings, rows


def yaw_quaternions(heading) -> np.ndarray:
    """(..., 4) rotations about z by `heading` [rad], in Rerun's x-y-z-w order (MuJoCo's is w-x-y-z)."""
    heading = np.asarray(heading, dtype=float)
    zero = np.zeros_like(heading)
    return np.stack([zero, zero, np.sin(heading / 2), np.cos(heading / 2)], axis=-1)


def chain_points(columns: Mapping[str, np.ndarray], hav: int, lengths: Sequence[float]):
    """(T, N+2, 2) the polygonal chain through the axles (front axle first, eq. 6) and its trace rows."""
    rows, rear, headings = _state(columns, hav, len(lengths))
    return axle_positions(rear, headings, lengths), rows


def actual_motion(columns: Mapping[str, np.ndarray], hav: int, l0: float, world: World = PLANE):
    """(rows, speed [m/s], steering [rad]) actually driven over each control step, from the state alone.

    Over the step from row k to k+1 the rear axle moves along a chord c and the truck turns by ΔΘ₀; for a
    circular arc the arc length is s = c · (ΔΘ₀/2) / sin(ΔΘ₀/2), the speed s/Δt and the steering
    φ = atan(l0 · ΔΘ₀ / s) (eq. 1). Where the truck stood (s < 1 mm) φ is NaN. The last row has no
    next state: NaN. A step whose chord points backwards gets a negative speed.
    """
    rows, rear, headings = _state(columns, hav, 1)
    n = len(rows)
    speed, steering = np.full(n, np.nan), np.full(n, np.nan)
    if n < 2:
        return rows, speed, steering
    dt = time_step(columns)
    steps = np.asarray(columns["step"])[rows]
    delta = world.displacement(rear[:-1], rear[1:])
    chord = np.linalg.norm(delta, axis=-1)
    turn = wrap_angle(np.diff(headings[:, 0]))
    half = 0.5 * turn
    factor = np.where(np.abs(half) > 1e-9, half / np.where(np.abs(half) > 1e-9, np.sin(half), 1.0), 1.0)
    forward = np.sign(np.einsum("ij,ij->i", delta, np.stack([np.cos(headings[:-1, 0] + half),
                                                              np.sin(headings[:-1, 0] + half)], axis=-1)))
    arc = chord * factor * np.where(forward == 0, 1.0, forward)
    elapsed = np.diff(steps) * dt
    speed[:-1] = arc / elapsed
    moving = np.abs(arc) > 1e-3
    steering[:-1] = np.where(moving, np.arctan(l0 * turn / np.where(moving, arc, 1.0)), np.nan)
    return rows, speed, steering


def overlap_intervals(positions, radii, world: World = PLANE) -> np.ndarray:
    """(T, H) bool: HAV i's footprint overlaps another's at step t (‖p_i − p_h‖ ≤ d_i + d_h, eq. 5).

    positions: (T, H, 2) rear axles [m] (NaN: not present); radii: (H,) d_i [m].
    """
    positions = np.asarray(positions, dtype=float)
    radii = np.asarray(radii, dtype=float)
    distance = world.distance(positions[:, :, None, :], positions[:, None, :, :])  # (T, H, H)
    touching = distance <= radii[:, None] + radii[None, :]
    touching &= ~np.eye(len(radii), dtype=bool)
    return touching.any(axis=-1)


def seam_jumps(xy, world: World) -> np.ndarray:
    """(M−1,) bool: the step from point k to k+1 crosses the torus seam (always False on a plane)."""
    xy = np.asarray(xy, dtype=float)
    if not world.is_torus or len(xy) < 2:
        return np.zeros(max(len(xy) - 1, 0), dtype=bool)
    return (np.abs(np.diff(xy, axis=0)) > 0.5 * world.size).any(axis=-1)


def split_at_seam(xy, world: World) -> list[np.ndarray]:
    """A polyline (M, 2) cut into pieces wherever it jumps across the torus seam (one piece on a plane)."""
    xy = np.asarray(xy, dtype=float)
    if len(xy) == 0:
        return []
    cuts = np.flatnonzero(seam_jumps(xy, world)) + 1
    return [piece for piece in np.split(xy, cuts) if len(piece) > 0]


def driven_increments(xy, world: World):
    """The driven path as per-step line pieces: strips (K, 2, 2) from point k−1 to point k, and keep (K,).

    Row 0 is the degenerate piece [p0, p0]; pieces that cross the torus seam are left out, so a trail
    drawn from all pieces up to the time cursor breaks at the seam instead of crossing the square.
    returns (strips, keep): keep indexes the rows of xy that got a piece.
    """
    xy = np.asarray(xy, dtype=float)
    if len(xy) == 0:
        return np.zeros((0, 2, 2)), np.zeros(0, dtype=np.int64)
    previous = np.concatenate([xy[:1], xy[:-1]])
    keep = np.flatnonzero(np.concatenate([[False], seam_jumps(xy, world)]) == 0)
    return np.stack([previous[keep], xy[keep]], axis=1), keep


def context_image(filtered, blocked, speeds=None, steerings=None) -> np.ndarray:
    """(T, n_v, n_φ) context maps as (T, n_v, n_φ, 3) uint8 RGB frames.

    Filtered interest C_F is green, scaled by each frame's maximum (black = no interest); blocked cells
    are red. Rows are ordered by speed, fastest at the top; columns by steering, most positive (left turn)
    on the left, when the grids are given (otherwise the map's own order).
    """
    filtered = np.asarray(filtered, dtype=float)
    blocked = np.asarray(blocked, dtype=bool)
    if filtered.ndim == 2:
        filtered, blocked = filtered[None], blocked[None]
    if speeds is not None:
        order = np.argsort(np.asarray(speeds))[::-1]
        filtered, blocked = filtered[:, order], blocked[:, order]
    if steerings is not None:
        order = np.argsort(np.asarray(steerings))[::-1]
        filtered, blocked = filtered[:, :, order], blocked[:, :, order]
    values = np.where(np.isfinite(filtered), filtered, 0.0).clip(min=0.0)
    peak = values.max(axis=(1, 2), keepdims=True)
    level = np.divide(values, peak, out=np.zeros_like(values), where=peak > 0)
    image = np.zeros(filtered.shape + (3,), dtype=np.uint8)
    image[..., 1] = (40 + 215 * level).astype(np.uint8)
    image[..., 0] = image[..., 2] = (20 * level).astype(np.uint8)
    image[blocked] = BLOCKED_COLOUR
    return image


def action_pixels(speed, steering, speeds, steerings) -> np.ndarray:
    """(T, 2) image coordinates (column, row: pixel centres at +0.5) of actions (v, φ) on a `context_image`."""
    speeds, steerings = np.asarray(speeds, dtype=float), np.asarray(steerings, dtype=float)
    v_low, v_high = speeds.min(), speeds.max()
    p_low, p_high = steerings.min(), steerings.max()
    row = (v_high - np.asarray(speed, dtype=float)) / max(v_high - v_low, 1e-12) * (len(speeds) - 1)
    column = (p_high - np.asarray(steering, dtype=float)) / max(p_high - p_low, 1e-12) * (len(steerings) - 1)
    return np.stack([column + 0.5, row + 0.5], axis=-1)


_WARNINGS = (EventKind.BLOCKED, Outcome.DEADLOCK, Outcome.LIVELOCK)


def event_level(kind: EventKind | Outcome) -> str:
    """TextLog level of an event kind or outcome: ERROR for the safety events and a diverged or failed run, WARN
    for blocking, deadlocks and livelocks, INFO otherwise."""
    if kind in SAFETY_EVENTS or kind in (Outcome.DIVERGED, Outcome.ERROR):
        return rr.TextLogLevel.ERROR
    if kind in _WARNINGS:
        return rr.TextLogLevel.WARN
    return rr.TextLogLevel.INFO


# ------------------------------------------------------------------------------------- vehicle shapes


GENERIC_WIDTH = 2.5
"""[m] width of a paper HAV's truck and trailers (no vehicle preset): a road vehicle's (EU limit 2.55 m)."""


@dataclass(frozen=True)
class SegmentShape:
    """How one kinematic segment is drawn, in its frame: origin at its rear axle, x forward along Θ_j [m].

    kind       "tractor", "drawbar", "cart" (a baggage-train preset) or "truck", "trailer" (a paper HAV)
    outline    (P, 2) closed outline of the body, or the 2-point bar of a drawbar
    radius     [m] line radius of the outline (a drawbar is thin)
    wheels     (W, 2, 2) each wheel as a line along x, as long as the tyre's diameter
    wheel_radius  [m] half the tyre width (the wheel lines' radius)
    """

    kind: str
    outline: np.ndarray
    radius: float
    wheels: np.ndarray
    wheel_radius: float


def _box(x0: float, x1: float, width: float) -> np.ndarray:
    h = 0.5 * width
    return np.array([[x0, -h], [x1, -h], [x1, h], [x0, h], [x0, -h]])


def _wheels(xs: Sequence[float], track: float, radius: float) -> np.ndarray:
    return np.array([[[x - radius, side * track / 2], [x + radius, side * track / 2]] for x in xs for side in (-1, 1)])


def vehicle_shapes(lengths: Sequence[float], preset: str | None = None) -> list[SegmentShape]:
    """The drawing of every segment of a HAV with wheelbases `lengths` (SegmentShape, in segment frames).

    preset: a pj_mujoco vehicle preset (e.g. "baggage-4cart") whose kinematic lengths equal `lengths`: its
    real outline (tractor body_size and body_rear, cart bed centred between its axles, drawbars as bars,
    wheels at the axles with their radius, width and track). Otherwise (a paper HAV) boxes GENERIC_WIDTH wide:
    the truck from 0.5 m behind its rear axle to 1.2 m ahead of its front axle, each trailer from 0.5 m
    behind its axle to 0.8 m before its hitch (at most a fifth of its length), with a bar to the hitch.
    """
    lengths = [float(v) for v in lengths]
    spec = _preset_spec(preset, lengths)
    if spec is None:
        return _generic_shapes(lengths)
    tractor = spec.tractor
    length, width, _ = tractor.body_size
    shapes = [SegmentShape("tractor", _box(-tractor.body_rear, length - tractor.body_rear, width), LINE_RADIUS,
                           _wheels((0.0, tractor.wheelbase), tractor.track, tractor.wheel_radius),
                           tractor.wheel_width / 2)]
    for cart in spec.carts:
        bar = np.array([[0.0, 0.0], [cart.drawbar_length, 0.0]])
        shapes.append(SegmentShape("drawbar", bar, 0.05, _wheels((0.0,), cart.track, cart.wheel_radius),
                                   cart.wheel_width / 2))
        bed_length, bed_width, _ = cart.body_size
        centre = cart.wheelbase / 2
        shapes.append(SegmentShape("cart", _box(centre - bed_length / 2, centre + bed_length / 2, bed_width),
                                   LINE_RADIUS, _wheels((0.0,), cart.track, cart.wheel_radius), cart.wheel_width / 2))
    return shapes


def _preset_spec(preset: str | None, lengths: Sequence[float]):
    if not preset:
        return None
    from pj_mujoco.model.vehicle_spec import PRESETS, kinematic_lengths  # specs only: no MuJoCo import

    spec = PRESETS.get(preset)
    if spec is None or not np.allclose(kinematic_lengths(spec), lengths):
        return None
    return spec


def _generic_shapes(lengths: Sequence[float]) -> list[SegmentShape]:
    l0 = lengths[0]
    wheel, track = 0.5, GENERIC_WIDTH - 0.4
    shapes = [SegmentShape("truck", _box(-0.5, l0 + 1.2, GENERIC_WIDTH), LINE_RADIUS, _wheels((0.0, l0), track, wheel),
                           0.15)]
    for length in lengths[1:]:
        front = length - min(0.8, 0.2 * length)
        outline = np.concatenate([_box(-0.5, front, GENERIC_WIDTH), [[front, 0.0], [length, 0.0]]])
        shapes.append(SegmentShape("trailer", outline, LINE_RADIUS, _wheels((0.0,), track, wheel), 0.15))
    return shapes


def circle(radius: float, n: int = CIRCLE_POINTS) -> np.ndarray:
    angle = np.linspace(0.0, 2 * np.pi, n)
    return radius * np.stack([np.cos(angle), np.sin(angle)], axis=-1)


# -------------------------------------------------------------------------------------------- logging


def _indexes(steps, dt: float) -> list[rr.TimeColumn]:
    steps = np.asarray(steps, dtype=np.int64)
    return [rr.TimeColumn("step", sequence=steps), rr.TimeColumn("sim_time", duration=steps * dt)]


def _colour(sim: str, colour) -> tuple[int, ...]:
    if colour is not None:
        return tuple(int(c) for c in colour)
    return SIM_COLOURS.get(sim, OTHER_COLOUR)


def _shade(colour, amount: float) -> tuple[int, ...]:
    """amount > 0 toward white, < 0 toward black."""
    rgb = np.asarray(colour[:3], dtype=float)
    target = 255.0 if amount > 0 else 0.0
    return tuple(int(c) for c in rgb + (target - rgb) * abs(amount))


def _map_list(maps) -> list[Mapping[str, Any]]:
    """Context maps as a list of one-HAV dicts; a fleet dict ("fleet_filtered") becomes one dict per HAV."""
    if maps is None:
        return []
    if isinstance(maps, Mapping):
        if "fleet_filtered" in maps:
            fleet_f, fleet_b = np.asarray(maps["fleet_filtered"]), np.asarray(maps["fleet_blocked"])
            common = {k: maps[k] for k in ("steps", "speeds", "steerings")}
            return [{**common, "hav": i, "filtered": fleet_f[:, i], "blocked": fleet_b[:, i]}
                    for i in range(fleet_f.shape[1])]
        return [maps]
    return [m for item in maps for m in _map_list(item)]


def _scene_box(runs: Sequence[Mapping[str, Any]]):
    """((x0, x1), (y0, y1)) [m] around every position and goal of the runs (the torus square on a torus)."""
    world = runs[0]["world"]
    if world.is_torus:
        return (0.0, float(world.size)), (0.0, float(world.size))
    xs, ys = [], []
    for run in runs:
        columns = trace_columns(run["trace"])
        xs.append(np.asarray(columns["x"], dtype=float))
        ys.append(np.asarray(columns["y"], dtype=float))
        for hav_goals in run["goals"]:
            poses = np.asarray(hav_goals, dtype=float).reshape(-1, 3)
            xs.append(poses[:, 0])
            ys.append(poses[:, 1])
    x, y = np.concatenate(xs), np.concatenate(ys)
    x, y = x[np.isfinite(x)], y[np.isfinite(y)]
    if len(x) == 0 or len(y) == 0:
        return None
    margin = 0.05 * max(np.ptp(x), np.ptp(y)) + 10.0
    return (float(x.min() - margin), float(x.max() + margin)), (float(y.min() - margin), float(y.max() + margin))


def log_static_world(rec: rr.RecordingStream, world: World, goals: Sequence[Sequence[Sequence[float]]],
                     box=None, names: Sequence[str] | None = None) -> None:
    """The y mirror, the grid and scale bar over `box`, the torus square (if any) and every goal pose, once."""
    rec.log("world", rr.Transform3D(scale=_MIRROR_Y), static=True)
    if box is not None:
        (x0, x1), (y0, y1) = box
        gx = np.arange(math.floor(x0 / GRID_SPACING), math.ceil(x1 / GRID_SPACING) + 1) * GRID_SPACING
        gy = np.arange(math.floor(y0 / GRID_SPACING), math.ceil(y1 / GRID_SPACING) + 1) * GRID_SPACING
        lines = [[[x, gy[0]], [x, gy[-1]]] for x in gx] + [[[gx[0], y], [gx[-1], y]] for y in gy]
        rec.log("world/grid", rr.LineStrips2D(lines, colors=[GRID_COLOUR], radii=[0.03], draw_order=-10.0),
                static=True)
        corner = np.array([gx[0] + GRID_SPACING, gy[0] + GRID_SPACING])
        rec.log("world/scale", rr.LineStrips2D([[corner, corner + (GRID_SPACING, 0.0)]], colors=[(230, 230, 230)],
                                               radii=[0.25], labels=[f"{GRID_SPACING:g} m"], show_labels=True),
                static=True)
    if world.is_torus:
        s = float(world.size)
        square = np.array([[0.0, 0.0], [s, 0.0], [s, s], [0.0, s], [0.0, 0.0]])
        rec.log("world/bounds", rr.LineStrips2D([square], colors=[GOAL_COLOUR], radii=[LINE_RADIUS]), static=True)
    for i, hav_goals in enumerate(goals):
        poses = np.asarray(hav_goals, dtype=float).reshape(-1, 3)
        if len(poses) == 0:
            continue
        vectors = GOAL_ARROW * np.stack([np.cos(poses[:, 2]), np.sin(poses[:, 2])], axis=-1)
        rec.log(
            goals_path(i),
            rr.Arrows2D(origins=poses[:, :2], vectors=vectors, colors=[GOAL_COLOUR], radii=[LINE_RADIUS * 2],
                        labels=[f"{hav_label(i, names)} g{k}" for k in range(len(poses))]),
            static=True,
        )


def log_run(
    rec: rr.RecordingStream,
    sim: str,
    trace,
    lengths: Sequence[Sequence[float]],
    goals: Sequence[Sequence[Sequence[float]]],
    world: World,
    events: Iterable[Event] = (),
    paths: Iterable[Mapping[str, Any]] = (),
    maps=None,
    colour=None,
    names: Sequence[str] | None = None,
    presets: Sequence[str | None] | None = None,
    summary: Mapping[str, Any] | None = None,
    limit: float | None = None,
    error: str | None = None,
) -> None:
    """Log one simulator's run: static geometry once, then every per-step entity with one send_columns.

    sim: "twin", "actuated", "physics" (any name works; it becomes the `<sim>` of the entity paths);
    trace: the trace columns (dict or DataFrame); lengths: per HAV (l0, ..., lN) [m]; goals: per HAV its
    (x, y, heading) goal poses; world: pj_core.world.World; events: the run's `pj_core.events.Event`s;
    paths: {"step", "hav", "xy": (M, 2)} planned paths; maps: context maps (one HAV's dict
    {"hav", "steps", "speeds", "steerings", "filtered", "blocked"}, a list of them, or a fleet dict with
    "fleet_filtered"/"fleet_blocked" (T, H, n_v, n_φ)); colour: RGB (default SIM_COLOURS[sim]); names,
    presets: per HAV its scenario name and vehicle preset; summary: the run's summary (its outcome and
    steps become the closing event); limit: δ^max [rad] drawn on the articulation plots (default
    JackknifeParams().limit); error: why the run stopped early (a physics blow-up), the outcome then.
    """
    columns = trace_columns(trace)
    dt = time_step(columns)
    rgb = _colour(sim, colour)
    limit = JackknifeParams().limit if limit is None else float(limit)
    presets = presets or [None] * len(lengths)
    events = sorted(events, key=lambda event: event.step)
    radii = [HAVGeometry(tuple(hav_lengths)).collision_radius for hav_lengths in lengths]

    positions = _fleet_positions(columns, len(lengths))  # (T, H, 2), T = steps in the trace
    overlapping = overlap_intervals(positions, radii, world)
    for i, hav_lengths in enumerate(lengths):
        _log_vehicle(rec, sim, i, columns, hav_lengths, presets[i], rgb, dt, world, names)
        _log_footprint(rec, sim, i, columns, radii[i], overlapping[:, i], rgb, dt, names)
        _log_signals(rec, sim, i, columns, hav_lengths, dt, world, limit, rgb, names)
        _log_markers(rec, sim, i, events, summary, rgb, dt, error)

    _log_planned_paths(rec, sim, paths, world, dt, _shade(rgb, 0.5))
    for context in _map_list(maps):
        log_context_maps(rec, sim, context, dt, columns)
    log_events(rec, sim, events, dt, names, summary, error)


def _fleet_positions(columns: Mapping[str, np.ndarray], n_havs: int) -> np.ndarray:
    steps = np.asarray(columns["step"], dtype=np.int64)
    positions = np.full((int(steps.max()) + 1 if len(steps) else 0, n_havs, 2), np.nan)
    hav = np.asarray(columns["hav"], dtype=np.int64)
    inside = hav < n_havs
    positions[steps[inside], hav[inside]] = np.stack([columns["x"], columns["y"]], axis=-1)[inside]
    return positions


def _log_vehicle(rec, sim, i, columns, hav_lengths, preset, rgb, dt, world, names) -> None:
    origin, heading, rows = segment_frames(columns, i, hav_lengths)
    if len(rows) == 0:
        return
    indexes = _indexes(columns["step"][rows], dt)
    shapes = vehicle_shapes(hav_lengths, preset)
    tones = {"tractor": rgb, "truck": rgb, "cart": _shade(rgb, 0.45), "trailer": _shade(rgb, 0.45),
             "drawbar": _shade(rgb, -0.35)}
    for j, shape in enumerate(shapes):
        path = segment_path(sim, i, j)
        rec.log(path, rr.LineStrips2D([shape.outline], colors=[tones[shape.kind]], radii=[shape.radius]), static=True)
        rec.log(f"{path}/wheels", rr.LineStrips2D(list(shape.wheels), colors=[WHEEL_COLOUR],
                                                  radii=[shape.wheel_radius]), static=True)
        translation = np.concatenate([origin[:, j], np.zeros((len(rows), 1))], axis=-1)
        rotation = yaw_quaternions(heading[:, j])
        rec.send_columns(path, indexes=indexes,
                         columns=rr.Transform3D.columns(translation=translation, quaternion=rotation))
    front = float(shapes[0].outline[:, 0].max())
    arrow = max(1.0, 0.4 * float(np.ptp(shapes[0].outline[:, 1])))
    rec.log(f"{segment_path(sim, i, 0)}/heading",
            rr.Arrows2D(origins=[[front, 0.0]], vectors=[[arrow, 0.0]], colors=[rgb], radii=[0.12]), static=True)

    chain, chain_rows = chain_points(columns, i, hav_lengths)
    rec.log(chain_path(sim, i), rr.LineStrips2D.from_fields(colors=[(235, 235, 235)], radii=[0.04]), static=True)
    rec.send_columns(chain_path(sim, i), indexes=_indexes(columns["step"][chain_rows], dt),
                     columns=rr.LineStrips2D.columns(strips=chain))

    xy = np.stack([columns["x"][rows], columns["y"][rows]], axis=-1).astype(float)
    pieces, keep = driven_increments(xy, world)
    rec.log(driven_path(sim, i), rr.LineStrips2D.from_fields(colors=[_shade(rgb, 0.2)], radii=[0.06]), static=True)
    rec.send_columns(driven_path(sim, i), indexes=_indexes(columns["step"][rows][keep], dt),
                     columns=rr.LineStrips2D.columns(strips=pieces))


def _log_footprint(rec, sim, i, columns, radius, overlapping, rgb, dt, names) -> None:
    rows = hav_rows(columns, i)
    xy = np.stack([columns["x"][rows], columns["y"][rows]], axis=-1).astype(float)
    finite = np.isfinite(xy).all(axis=-1)
    rows, xy = rows[finite], xy[finite]
    if len(rows) == 0:
        return
    path = footprint_path(sim, i)
    steps = np.asarray(columns["step"])[rows]
    rec.log(path, rr.LineStrips2D.from_fields(strips=[circle(radius)], radii=[0.06]), static=True)
    translation = np.concatenate([xy, np.zeros((len(rows), 1))], axis=-1)
    rec.send_columns(path, indexes=_indexes(steps, dt),
                     columns=rr.Transform3D.columns(translation=translation, scale=np.tile(_MIRROR_Y, (len(rows), 1))))
    # The colour only where it changes: the sim's colour, red while the footprint overlaps another's.
    hit = np.asarray(overlapping, dtype=bool)[steps]
    change = np.flatnonzero(np.r_[True, hit[1:] != hit[:-1]])
    colours = np.where(hit[change, None], COLLISION_COLOUR, _shade(rgb, 0.25)).astype(np.uint8)
    rec.send_columns(path, indexes=_indexes(steps[change], dt), columns=rr.LineStrips2D.columns(colors=colours))
    # In the mirrored footprint frame -radius is above the circle in every view.
    rec.log(f"{path}/name", rr.Points2D([[0.0, -radius]], radii=[0.05], colors=[rgb],
                                        labels=[hav_label(i, names)], show_labels=True), static=True)


def _log_signals(rec, sim, i, columns, hav_lengths, dt, world, limit, rgb, names) -> None:
    rows = hav_rows(columns, i)
    if len(rows) == 0:
        return
    steps = np.asarray(columns["step"])[rows]
    actual_rows, speed, steering = actual_motion(columns, i, hav_lengths[0], world)
    # Actual values on the command's rows (NaN where the state was not finite).
    position = {int(r): k for k, r in enumerate(actual_rows)}
    take = np.array([position.get(int(r), -1) for r in rows])
    actual_v = np.where(take >= 0, speed[np.maximum(take, 0)], np.nan)
    actual_phi = np.where(take >= 0, steering[np.maximum(take, 0)], np.nan)
    command_v = np.asarray(columns["v"], dtype=float)[rows]
    command_phi = np.asarray(columns["phi"], dtype=float)[rows]
    indexes = _indexes(steps, dt)
    light = _shade(rgb, 0.5)
    for name, command, actual, unit, scale in (("speed", command_v, actual_v, "m/s", 1.0),
                                              ("steering", command_phi, actual_phi, "deg", 180 / np.pi)):
        path = signal_path(i, name, sim)
        symbol = "v" if name == "speed" else "φ"
        rec.log(path, rr.SeriesLines(names=[f"{sim} {symbol} command [{unit}]", f"{sim} {symbol} actual [{unit}]"],
                                     colors=[light, rgb], widths=[1.0, 2.0]), static=True)
        values = np.stack([command, actual], axis=-1) * scale
        rec.send_columns(path, indexes=indexes, columns=rr.Scalars.columns(scalars=values))

    n = len(hav_lengths)
    if n > 1:
        headings = np.stack([np.asarray(columns[f"theta_{j}"], dtype=float)[rows] for j in range(n)], axis=-1)
        delta = np.degrees(wrap_angle(np.diff(headings, axis=-1)))  # δ_j = Θ_j − Θ_{j−1}, (T, N)
        path = signal_path(i, "articulation", sim)
        tones = [_shade(rgb, -0.4 + 0.8 * k / max(n - 2, 1)) for k in range(n - 1)]
        rec.log(path, rr.SeriesLines(names=[f"{sim} δ{j} [deg]" for j in range(1, n)], colors=tones,
                                     widths=[1.5]), static=True)
        rec.send_columns(path, indexes=indexes, columns=rr.Scalars.columns(scalars=delta))
        ends = np.array([steps.min(), steps.max()])
        limit_path = f"signals/v{i}/articulation/limit"
        rec.log(limit_path, rr.SeriesLines(names=["+δmax [deg]", "−δmax [deg]"], colors=[LIMIT_COLOUR] * 2,
                                           widths=[2.0]), static=True)
        bounds = np.degrees(limit) * np.array([[1.0, -1.0], [1.0, -1.0]])
        rec.send_columns(limit_path, indexes=_indexes(ends, dt), columns=rr.Scalars.columns(scalars=bounds))


def _outcome(summary: Mapping[str, Any] | None, error: str | None) -> tuple[Outcome, int] | None:
    if summary is None:
        return None
    return (Outcome.DIVERGED if error else Outcome.parse(summary["outcome"])), int(summary.get("steps", 0))


def _log_markers(rec, sim, i, events, summary, rgb, dt, error) -> None:
    """Points at y = 0 on the HAV's plots: its safety events, its arrivals and the end of the run."""
    safety = [e for e in events if e.kind.is_safety and e.involves(i)]
    if safety:
        path = marker_path(i, sim, "safety")
        rec.log(path, rr.SeriesPoints(names=f"{sim} collision/jackknife", colors=[COLLISION_COLOUR], markers="cross",
                                      marker_sizes=8.0), static=True)
        rec.send_columns(path, indexes=_indexes([e.step for e in safety], dt),
                         columns=rr.Scalars.columns(scalars=np.zeros(len(safety))))
    steps = [e.step for e in events if e.hav == i and e.kind is EventKind.ARRIVAL]
    outcome = _outcome(summary, error)
    if outcome is not None:
        steps.append(outcome[1])
    if steps:
        path = marker_path(i, sim, "outcome")
        rec.log(path, rr.SeriesPoints(names=f"{sim} arrival / end", colors=[rgb], markers="diamond",
                                      marker_sizes=6.0), static=True)
        steps = sorted(set(steps))
        rec.send_columns(path, indexes=_indexes(steps, dt), columns=rr.Scalars.columns(scalars=np.zeros(len(steps))))


def _log_planned_paths(rec, sim: str, paths, world: World, dt: float, rgb) -> None:
    by_hav: dict[int, list[Mapping[str, Any]]] = {}
    for plan in paths:
        by_hav.setdefault(int(plan["hav"]), []).append(plan)
    for hav, plans in by_hav.items():
        plans.sort(key=lambda plan: int(plan["step"]))
        strips, counts, steps = [], [], []
        for plan in plans:
            pieces = split_at_seam(world.wrap(np.asarray(plan["xy"], dtype=float).reshape(-1, 2)), world)
            strips.extend(pieces)
            counts.append(len(pieces))
            steps.append(int(plan["step"]))
        path = planned_path(sim, hav)
        rec.log(path, rr.LineStrips2D.from_fields(colors=[rgb], radii=[0.04]), static=True)
        rec.send_columns(
            path, indexes=_indexes(steps, dt), columns=rr.LineStrips2D.columns(strips=strips).partition(counts)
        )


CONTEXT_CELL = 10.0
"""Size of one context-map cell in its view's units (the image is scaled up so that labels fit around it)."""


def log_context_maps(rec: rr.RecordingStream, sim: str, maps: Mapping[str, Any], dt: float,
                     columns: Mapping[str, np.ndarray] | None = None) -> None:
    """One HAV's context maps over time as an RGB image per step (see `context_image`) with cells
    CONTEXT_CELL units wide, labelled axes (static), and the executed action (v, φ) of each step from the
    trace `columns` if given."""
    speeds, steerings = maps.get("speeds"), maps.get("steerings")
    frames = context_image(maps["filtered"], maps["blocked"], speeds, steerings)
    if len(frames) == 0:
        return
    height, width = frames.shape[1:3]
    hav = int(maps["hav"])
    base = context_path(sim, hav)
    steps = np.asarray(maps["steps"], dtype=np.int64)
    cell = CONTEXT_CELL
    image_format = rr.components.ImageFormat(width=width, height=height, color_model="RGB", channel_datatype="U8")
    rec.log(f"{base}/map", rr.Transform3D(scale=(cell, cell, 1.0)), static=True)
    rec.log(f"{base}/map", rr.Image.from_fields(format=image_format, magnification_filter="Nearest"), static=True)
    rec.send_columns(f"{base}/map", indexes=_indexes(steps, dt),
                     columns=rr.Image.columns(buffer=frames.reshape(len(frames), -1)))
    if speeds is None or steerings is None:
        return
    v_high, v_low = float(np.max(speeds)), float(np.min(speeds))
    phi_high, phi_low = np.degrees(float(np.max(steerings))), np.degrees(float(np.min(steerings)))
    positions = [[-0.9 * cell, 0.5 * cell], [-0.9 * cell, (height - 0.5) * cell],
                 [0.5 * cell, (height + 0.4) * cell], [(width - 0.5) * cell, (height + 0.4) * cell],
                 [0.5 * width * cell, (height + 0.4) * cell], [-0.9 * cell, 0.5 * height * cell]]
    labels = [f"{v_high:g} m/s", f"{v_low:g} m/s", f"{phi_high:+.0f}°", f"{phi_low:+.0f}°", "φ [deg] →", "v ↑"]
    rec.log(f"{base}/axes", rr.Points2D(positions, radii=[0.01], colors=[(200, 200, 200)], labels=labels,
                                        show_labels=True), static=True)
    if columns is None:
        return
    rows = hav_rows(columns, hav)
    by_step = dict(zip(np.asarray(columns["step"])[rows].tolist(), rows.tolist(), strict=True))
    chosen = [(s, by_step[s]) for s in steps.tolist() if s in by_step]
    if not chosen:
        return
    take = np.array([r for _, r in chosen])
    pixels = action_pixels(np.asarray(columns["v"], dtype=float)[take], np.asarray(columns["phi"], dtype=float)[take],
                           speeds, steerings) * cell
    finite = np.isfinite(pixels).all(axis=-1)
    if not finite.any():
        return
    rec.log(f"{base}/action", rr.Points2D.from_fields(radii=[0.15 * cell], colors=[(255, 255, 255)]), static=True)
    rec.send_columns(f"{base}/action", indexes=_indexes(np.array([s for s, _ in chosen])[finite], dt),
                     columns=rr.Points2D.columns(positions=pixels[finite]))


def log_events(rec: rr.RecordingStream, sim: str, events: Iterable[Event], dt: float,
               names: Sequence[str] | None = None, summary: Mapping[str, Any] | None = None,
               error: str | None = None) -> None:
    """Events as TextLog entries at their step, and the run's outcome as the last one."""
    events = sorted(events, key=lambda event: event.step)
    steps = [event.step for event in events]
    texts = [event.describe(names) for event in events]
    levels = [event_level(event.kind) for event in events]
    outcome = _outcome(summary, error)
    if outcome is not None:
        kind, last = outcome
        detail = f": {error}" if error else ""
        steps.append(last)
        texts.append(f"{sim} outcome {kind.value} after {last} steps ({last * dt:.2f} s){detail}")
        levels.append(event_level(kind))
    if not steps:
        return
    rec.send_columns(events_path(sim), indexes=_indexes(steps, dt),
                     columns=rr.TextLog.columns(text=texts, level=levels))





def divergence_columns(frame) -> list[str]:
    """The numeric columns of a divergence frame that become series (all but t, hav and step)."""
    return [
        str(c) for c in frame.columns if c not in _RESERVED and np.issubdtype(np.asarray(frame[c]).dtype, np.number)
    ]


def divergence_measure(column: str) -> tuple[str, str]:
    """(measure, pair) of a divergence column: "twin_physics_position_error_m" -> ("position_error_m",
    "twin_physics"); a column without a pair prefix -> (column, "")."""
    for pair in PAIR_NAMES:
        if column.startswith(pair + "_"):
            return column.removeprefix(pair + "_"), pair
    return column, ""


def log_divergence(rec: rr.RecordingStream, frame, dt: float | None = None, names: Sequence[str] | None = None,
                   colours: Mapping[str, Sequence[int]] | None = None) -> None:
    """Per HAV, measure and pair a time series at divergence/v<i>/<measure>/<pair>.

    frame: pandas DataFrame with `t` [s], `hav` and numeric columns ({pair}_{measure}). Rows go on
    `sim_time`, and on `step` too when the frame has a `step` column or dt [s] is given (step = round(t/dt)).
    colours: per pair its line colour (default: the colour of the pair's second simulator).
    """
    t = frame["t"].to_numpy(dtype=float)
    hav = frame["hav"].to_numpy()
    if "step" in frame.columns:
        steps = frame["step"].to_numpy(dtype=np.int64)
    elif dt:
        steps = np.round(t / dt).astype(np.int64)
    else:
        steps = None
    for i in np.unique(hav):
        rows = np.flatnonzero(hav == i)
        rows = rows[np.argsort(t[rows], kind="stable")]
        indexes = [rr.TimeColumn("sim_time", duration=t[rows])]
        if steps is not None:
            indexes.insert(0, rr.TimeColumn("step", sequence=steps[rows]))
        for column in divergence_columns(frame):
            measure, pair = divergence_measure(column)
            path = divergence_path(int(i), measure, pair)
            colour = (colours or {}).get(pair) or _pair_colour(pair)
            rec.log(path, rr.SeriesLines(names=f"{pair or hav_label(int(i), names)} {measure}", colors=[colour]),
                    static=True)
            rec.send_columns(
                path, indexes=indexes, columns=rr.Scalars.columns(scalars=frame[column].to_numpy(dtype=float)[rows])
            )


def _pair_colour(pair: str) -> tuple[int, ...]:
    """A pair's colour: the mix of its two simulators' colours."""
    if pair not in PAIR_NAMES:
        return OTHER_COLOUR
    a, b = (np.asarray(_colour(sim, None), dtype=float) for sim in PAIRS[PAIR_NAMES.index(pair)])
    return tuple(int(c) for c in 0.35 * a + 0.65 * b)


def log_splits(rec: rr.RecordingStream, per_pair, dt: float, names: Sequence[str] | None = None) -> None:
    """The first differing decision of every HAV and pair: a marker on its divergence plots at y = 0, and a
    TextLog entry in events/comparison. per_pair: the comparison's per_pair table (hav, pair, split_step)."""
    rows = [(int(h), str(p), int(s)) for h, p, s in zip(per_pair["hav"], per_pair["pair"], per_pair["split_step"],
                                                       strict=True) if int(s) >= 0]
    for hav, pair, step in rows:
        path = f"divergence/v{hav}/split/{pair}"
        rec.log(path, rr.SeriesPoints(names=f"{pair} first different decision", colors=[_pair_colour(pair)],
                                      markers="up", marker_sizes=7.0), static=True)
        rec.send_columns(path, indexes=_indexes([step], dt), columns=rr.Scalars.columns(scalars=[0.0]))
    if rows:
        rows.sort(key=lambda row: row[2])
        rec.send_columns("events/comparison", indexes=_indexes([r[2] for r in rows], dt), columns=rr.TextLog.columns(
            text=[f"{hav_label(h, names)} {p}: first different decision" for h, p, _ in rows],
            level=[rr.TextLogLevel.INFO] * len(rows)))


# ------------------------------------------------------------------------------------------ blueprint


def blueprint(
    sims: Sequence[str] = ("twin", "physics"),
    havs: int | Iterable[int] = 10,
    follow: int | None = 0,
    measures: Sequence[str] = ("position_error_m", "heading_error_deg"),
    bounds: tuple[tuple[float, float], tuple[float, float]] | None = None,
    context_sims: Sequence[str] | None = None,
    names: Sequence[str] | None = None,
    follow_radius: float = 25.0,
    articulated: Iterable[int] | None = None,
    context_shape: tuple[int, int] = (5, 5),
    layout: str = "default",
) -> rrb.Blueprint:
    """The default layout (`layout` "default"), or one part of it: "follow" (the follow view beside the
    event log) or "signals" (the followed HAV's plots and context maps).

    Top: tabs with the scene, all simulators overlaid (first), then one tab per simulator, opening on
    `bounds` ((x0, x1), (y0, y1)) [m]; beside them the "follow" view: every simulator overlaid in a square
    of ±`follow_radius` m that moves with HAV `follow` of the last simulator (which has not turned with it),
    so that the simulators' copies of that HAV are seen apart. Bottom: one tab per HAV (`follow`'s open) with
    its speed, steering and articulation plots (all simulators, command and actual, the limit), one plot
    per divergence measure (all pairs, first differing decisions), the context maps of `context_sims`
    (default: all) and, at the right, the event log. Time panel on `sim_time`, the other panels collapsed.

    havs: the HAV indices (or their count); names: their scenario names (tab titles); articulated: the HAVs
    that have joints (default all); context_shape: (n_v, n_φ) of the context maps (their views' bounds).
    """
    havs = list(range(havs)) if isinstance(havs, int) else [int(i) for i in havs]
    articulated = set(havs if articulated is None else articulated)
    n_v, n_phi = context_shape
    context_bounds = rrb.VisualBounds2D(x_range=(-2.0 * CONTEXT_CELL, (n_phi + 0.6) * CONTEXT_CELL),
                                        y_range=(-0.6 * CONTEXT_CELL, (n_v + 1.0) * CONTEXT_CELL))
    context_sims = list(sims if context_sims is None else context_sims)
    trail = rrb.VisibleTimeRanges(
        timeline="step", start=rrb.TimeRangeBoundary.infinite(), end=rrb.TimeRangeBoundary.cursor_relative()
    )
    visual_bounds = None if bounds is None else rrb.VisualBounds2D(x_range=bounds[0], y_range=bounds[1])

    def scene(name: str, shown: Sequence[str], origin: str = "world", view_bounds=visual_bounds):
        contents = ["+ world/grid", "+ world/scale", "+ world/goals/**", "+ world/bounds"]
        contents += [f"+ world/{sim}/**" for sim in shown]
        overrides = {driven_path(sim, i): trail for sim in shown for i in havs}
        return rrb.Spatial2DView(name=name, origin=origin, contents=contents, overrides=overrides,
                                 visual_bounds=view_bounds, background=(20, 22, 26))

    scenes = [scene("all simulators" if len(sims) > 1 else sims[0], sims)]
    if len(sims) > 1:
        scenes += [scene(sim, [sim]) for sim in sims]
    top: list = [rrb.Tabs(*scenes, active_tab=0)]
    if follow is not None and follow in havs:
        reference = sims[-1]
        box = rrb.VisualBounds2D(x_range=(-follow_radius, follow_radius), y_range=(-follow_radius, follow_radius))
        top.append(scene(f"follow {hav_label(follow, names)} ({reference})", sims,
                         origin=footprint_path(reference, follow), view_bounds=box))

    tabs = []
    for i in havs:
        markers = [f"+ signals/v{i}/events/**"]
        plots = [
            rrb.TimeSeriesView(name=f"{hav_label(i, names)} speed v [m/s]", origin=f"signals/v{i}",
                               contents=[f"+ signals/v{i}/speed/**", *markers]),
            rrb.TimeSeriesView(name=f"{hav_label(i, names)} steering φ [deg]", origin=f"signals/v{i}",
                               contents=[f"+ signals/v{i}/steering/**", *markers]),
        ]
        if i in articulated:
            plots.append(rrb.TimeSeriesView(name=f"{hav_label(i, names)} articulation δ_j [deg]",
                                            origin=f"signals/v{i}",
                                            contents=[f"+ signals/v{i}/articulation/**", *markers]))
        for measure in measures:
            plots.append(rrb.TimeSeriesView(
                name=f"{hav_label(i, names)} {_measure_title(measure)}", origin=f"divergence/v{i}",
                contents=[f"+ divergence/v{i}/{measure}/**", f"+ divergence/v{i}/split/**", *markers]))
        maps = [rrb.Spatial2DView(name=f"context map {sim} (green: interest C_F, red: blocked, ○ executed)",
                                  origin=context_path(sim, i), visual_bounds=context_bounds) for sim in context_sims]
        rows = [rrb.Grid(*plots, grid_columns=2 if len(plots) > 3 else len(plots))]
        if maps:
            rows.append(rrb.Horizontal(*maps))
        tabs.append(rrb.Vertical(*rows, row_shares=[3, 2] if maps else None, name=hav_label(i, names)))
    if layout not in LAYOUTS:
        raise ValueError(f"blueprint layout must be one of {LAYOUTS}; got {layout!r}")
    events = rrb.TextLogView(name="events", origin="events")
    chosen = havs.index(follow) if follow in havs else 0
    if layout == "follow" and len(top) > 1:
        root = rrb.Horizontal(top[-1], events, column_shares=[3, 1])
    elif layout == "signals" and tabs:
        root = tabs[chosen]
    else:
        bottom: list = [rrb.Tabs(*tabs, active_tab=chosen)] if tabs else []
        bottom.append(events)
        root = rrb.Vertical(rrb.Horizontal(*top, column_shares=[3, 2] if len(top) > 1 else None),
                            rrb.Horizontal(*bottom, column_shares=[3, 1]), row_shares=[1, 1])
    return rrb.Blueprint(
        root,
        rrb.BlueprintPanel(state="collapsed"),
        rrb.SelectionPanel(state="collapsed"),
        rrb.TimePanel(state="collapsed", timeline="sim_time"),
    )


LAYOUTS = ("default", "follow", "signals")
"""The layouts `blueprint` builds."""


def _measure_title(measure: str) -> str:
    """"position_error_m" -> "position error [m]", "heading_error_deg" -> "heading error [deg]"."""
    for suffix, unit in (("_m", "m"), ("_deg", "deg"), ("_s", "s")):
        if measure.endswith(suffix):
            return f"{measure.removesuffix(suffix).replace('_', ' ')} [{unit}]"
    return measure.replace("_", " ")


# ----------------------------------------------------------------------------------------- live viewing


@dataclass(frozen=True)
class Viewer:
    """Where a recording goes besides its .rrd file, as `rr.script_add_args`/`rr.script_setup` name them.

    spawn    start a native viewer (`rerun`) and stream to it
    connect  stream to a running viewer or server at this URL ("" = rerun+http://127.0.0.1:9876/proxy)
    serve    host a gRPC server and a web viewer and open it in a browser (the process then waits)
    """

    spawn: bool = False
    connect: str | None = None
    serve: bool = False

    def __post_init__(self) -> None:
        chosen = [self.spawn, self.connect is not None, self.serve]
        if sum(chosen) > 1:
            raise ValueError("Viewer: choose one of spawn, connect and serve")

    @property
    def live(self) -> bool:
        return self.spawn or self.connect is not None or self.serve


DEFAULT_VIEWER_URL = "rerun+http://127.0.0.1:9876/proxy"


def _sinks(path: Path, viewer: Viewer | None) -> tuple[list, str | None]:
    """(sinks, the URL a browser opens for --serve)."""
    sinks: list = [rr.FileSink(path)]
    if viewer is None or not viewer.live:
        return sinks, None
    if viewer.spawn:
        rr.spawn(connect=False)
        sinks.append(rr.GrpcSink(DEFAULT_VIEWER_URL))
    elif viewer.connect is not None:
        sinks.append(rr.GrpcSink(viewer.connect or DEFAULT_VIEWER_URL))
    else:
        server = rr.GrpcServerSink()
        sinks.append(server)
        return sinks, server.uri
    return sinks, None


# ---------------------------------------------------------------------------------------- recordings


def recording_id(app_id: str, runs: Sequence[Mapping[str, Any]]) -> str:
    """A recording id derived from the content (app id, simulators, positions): the same runs give the
    same id, different runs different ids (the viewer merges recordings that share an id)."""
    digest = hashlib.sha1(app_id.encode())
    for run in runs:
        columns = trace_columns(run["trace"])
        digest.update(str(run["sim"]).encode())
        for name in ("step", "hav", "x", "y"):
            digest.update(np.ascontiguousarray(columns[name], dtype=float).tobytes())
    return str(uuid.uuid5(uuid.NAMESPACE_URL, f"prevent-jack/{digest.hexdigest()}"))


def write_recording(
    path: str | Path,
    runs: Sequence[Mapping[str, Any]],
    divergence=None,
    follow: int | None = 0,
    app_id: str = "prevent-jack",
    per_pair=None,
    viewer: Viewer | None = None,
) -> Path:
    """Log every run (dicts of `log_run`'s keyword arguments, `sim` first), the divergence frame and the
    first differing decisions (`per_pair`) into one .rrd at `path`, with `blueprint(...)` as its default
    blueprint; with a live `viewer`, to that viewer as well. Returns the path.

    follow: the HAV the blueprint's follow view moves with and whose tab it opens (None: no follow view).
    """
    if not runs:
        raise ValueError("write_recording needs at least one run")
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    columns = divergence_columns(divergence) if divergence is not None and len(divergence) > 0 else []
    names = runs[0].get("names")
    box = _scene_box(runs)
    bp = recording_blueprint(runs, divergence, follow)
    rec = rr.RecordingStream(app_id, recording_id=recording_id(app_id, runs))
    sinks, web_url = _sinks(path, viewer)
    rec.set_sinks(*sinks, default_blueprint=bp)  # stream to the file (and a viewer) from here on
    rec.send_recording_name(path.stem)
    dt = time_step(trace_columns(runs[0]["trace"]))
    log_static_world(rec, runs[0]["world"], runs[0]["goals"], box, names)
    for run in runs:
        log_run(rec, **run)
    if columns:
        log_divergence(rec, divergence, dt=dt, names=names)
    if per_pair is not None and len(per_pair) > 0:
        log_splits(rec, per_pair, dt, names)
    rec.flush()
    if web_url is not None:
        web_url = web_url.replace("0.0.0.0", "127.0.0.1")  # the server binds every interface; browse locally
        rr.serve_web_viewer(open_browser=True, connect_to=web_url)
        print(f"serving the recording at {web_url}, web viewer http://127.0.0.1:9090/?url="
              f"{web_url.replace(':', '%3A').replace('/', '%2F').replace('+', '%2B')}; Ctrl-C to stop")
        _wait_until_interrupted()
    rec.disconnect()
    return path


def _context_shape(runs: Sequence[Mapping[str, Any]]) -> tuple[int, int]:
    for run in runs:
        for maps in _map_list(run.get("maps")):
            shape = np.shape(maps["filtered"])
            return int(shape[-2]), int(shape[-1])
    return 5, 5


def _wait_until_interrupted() -> None:
    import time

    try:
        while True:
            time.sleep(1.0)
    except KeyboardInterrupt:
        pass


def recording_blueprint(runs: Sequence[Mapping[str, Any]], divergence=None, follow: int | None = 0,
                        layout: str = "default") -> rrb.Blueprint:
    """`blueprint(...)` for these runs (`write_recording`'s arguments): their simulators, HAVs, names,
    divergence measures, scene bounds and context maps."""
    columns = divergence_columns(divergence) if divergence is not None and len(divergence) > 0 else []
    n_havs = max(len(run["lengths"]) for run in runs)
    mapped = {str(run["sim"]) for run in runs if _map_list(run.get("maps"))}
    return blueprint(
        sims=[str(run["sim"]) for run in runs],
        havs=n_havs,
        follow=follow if follow is not None and 0 <= follow < n_havs else None,
        measures=list(dict.fromkeys(divergence_measure(c)[0] for c in columns)),
        bounds=_scene_box(runs),
        context_sims=[str(run["sim"]) for run in runs if str(run["sim"]) in mapped],
        names=runs[0].get("names"),
        articulated=[i for i in range(n_havs) if any(i < len(r["lengths"]) and len(r["lengths"][i]) > 1
                                                     for r in runs)],
        context_shape=_context_shape(runs),
        layout=layout,
    )


def twin_run(scenario, result, sim: str = "twin", limit: float | None = None, error: str | None = None) -> dict:
    """`log_run` arguments for a pj_core.run.RunResult of `scenario` (paths and context maps if present)."""
    return {
        "sim": sim,
        "trace": result.trace,
        "lengths": [hav.geometry.lengths for hav in scenario.havs],
        "goals": [hav.goals for hav in scenario.havs],
        "world": scenario.world,
        "events": getattr(result, "events", ()) or (),
        "paths": getattr(result, "paths", ()) or (),
        "maps": getattr(result, "context_maps", None),
        "names": [hav.name for hav in scenario.havs],
        "presets": [hav.preset for hav in scenario.havs],
        "summary": getattr(result, "summary", None),
        "limit": limit,
        "error": error,
    }


def write_twin_recording(path: str | Path, scenario, result, app_id: str = "prevent-jack", follow: int | None = 0,
                         limit: float | None = None, viewer: Viewer | None = None) -> Path:
    """A twin run alone (`pj twin ... --rrd FILE`): its scene, the follow view, its signals and context maps."""
    return write_recording(path, [twin_run(scenario, result, limit=limit)], follow=follow, app_id=app_id,
                           viewer=viewer)


def comparison_runs(comparison, limit: float | None = None) -> list[dict[str, Any]]:
    """`log_run` arguments of every run of a pj_mujoco.harness.compare.Comparison (a stopped run's error with it)."""
    errors = getattr(comparison, "errors", {}) or {}
    return [twin_run(comparison.scenario, result, sim, limit=limit, error=errors.get(sim))
            for sim, result in comparison.runs.items()]


def write_comparison_recording(path: str | Path, comparison, app_id: str = "prevent-jack", follow: int | None = 0,
                               limit: float | None = None, viewer: Viewer | None = None) -> Path:
    """Every run of a pj_mujoco.harness.compare.Comparison (`runs`: simulator name -> RunResult of `scenario`), its
    `divergence` time series and first differing decisions in one recording, the simulators overlaid."""
    return write_recording(path, comparison_runs(comparison, limit), divergence=getattr(comparison, "divergence", None),
                           follow=follow, app_id=app_id, per_pair=getattr(comparison, "per_pair", None),
                           viewer=viewer)
