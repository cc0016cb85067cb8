"""Path following for the Dubins goal attraction: pure pursuit + Stanley (paper 4.1, eq. 7-11).

Symbols (paper -> code), all in the path's frame:
    (x_i^1, y_i^1)  rear_axle_xy         truck rear axle [m]
    Θ_i^0           heading              truck heading [rad]
    l_i^0           truck_wheelbase      [m]
    p_C, s_C        nearest_point, arc_length   nearest path point and its arc length [m]
    l_C             lookahead_distance   f_C · l0 [m]
    p_P, Θ^P        lookahead_point      the path pose at s_C + l_C
    e_H             heading_error        Θ^P − Θ^0, wrapped to [−π, π) [rad], eq. 7
    e_P             cross_track_error    signed distance rear axle − p_C [m], eq. 8 (see below)
    φ_P             pure pursuit         atan(2 l0 e_H / l_C), eq. 9
    φ_S             Stanley              −atan(k_e e_P / v_max), eq. 10
    φ_C             steering             clip(φ_P + φ_S, ±φ_max), eq. 11

Sign conventions: φ > 0 turns left (counter-clockwise), like the heading. e_P > 0 when the rear axle is
LEFT of the path (on the side of the path's left normal n = (−sin Θ_C, cos Θ_C)); |e_P| is the paper's
e_P = ‖(x, y) − p_C‖. The paper writes eq. 10 with the unsigned e_P; a correcting term must steer
toward the path, so with this sign φ_S = −atan(k_e e_P / v_max): left of the path steers right.

Steps of `PathFollower.update` (marked in the code):
    1. nearest sample: search forward from the last nearest index within `search_window` metres of arc,
       so that p_C never jumps to another, far part of a path that passes near itself;
    2. p_C: refine to the foot point by projecting onto the tangent at the sample (the path is extended
       by straight rays beyond its ends); e_P = n · (rear axle − p_C);
    3. p_P at s_C + l_C (on the final heading's straight extension once beyond the end: the goal pose
       is approached straight, heading Θ_goal); e_H = wrap(Θ^P − Θ^0);
    4. φ_C = clip(φ_P + φ_S); replan flag |e_P| > e_P^max.

Heading reference (`heading_reference`): "lookahead" is the paper's eq. 7, e_H = Θ^P − Θ^0. On an arc
of radius R a vehicle on the path then gets φ_P = atan(2 l0 · (l_C/R) / l_C) = atan(2 l0 / R), twice the
tangent of the steering atan(l0 / R) the arc needs (classic pure pursuit uses the bearing of the chord
to p_P, which on an arc is half the heading change). The follower turns in too tightly until the Stanley
term balances it: a steady offset toward the inside of every arc, about 0.46 m for l0 = 3 m, R = 7.1 m
and 0.6 m for l0 = 10 m, R = 10.4 m (tests pin it). "chord" uses the path heading halfway to p_P,
Θ(s_C + l_C/2), which equals the chord's bearing on an arc and removes the offset (< 0.05 m); on a
straight both are the same.

The follower keeps the last nearest index: one follower per path and HAV, fed every control step.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from .dubins import DubinsPath, Pose
from .params import GoalParams


@dataclass(frozen=True, slots=True)
class FollowResult:
    """One step of the path follower.

    steering           φ_C [rad]      clipped to ±φ_max; > 0 turns left
    heading_error      e_H [rad]      Θ^P − Θ^0 wrapped to [−π, π) (Θ(s_C + l_C/2) − Θ^0 for "chord")
    cross_track_error  e_P [m]        signed: > 0 when the rear axle is left of the path
    nearest_index      -              index of the nearest path sample
    nearest_point      (x, y, Θ)      p_C, the foot point on the path (or its straight extensions)
    lookahead_point    (x, y, Θ)      p_P at arc length s_C + l_C
    needs_replan       bool           |e_P| > e_P^max
    remaining          [m]            arc length from p_C to the path end, >= 0
    arc_length         s_C [m]        arc length of p_C (< 0 or > length on the extensions)
    """

    steering: float
    heading_error: float
    cross_track_error: float
    nearest_index: int
    nearest_point: Pose
    lookahead_point: Pose
    needs_replan: bool
    remaining: float
    arc_length: float


class PathFollower:
    """Follow one Dubins path with pure pursuit + Stanley (eq. 9-11).

    path             the Dubins path, in the frame the rear axle is given in
    truck_wheelbase  l0 [m]
    params           GoalParams: f_C, k_e, e_P^max and the heading reference (see the module docstring)
    v_max            v^max [m/s], eq. 10
    phi_max          φ^max [rad], steering limit
    sample_step      spacing of the path samples [m] searched for p_C
    search_window    arc length [m] ahead of the last nearest sample searched for the next one
    """

    def __init__(self, path: DubinsPath, truck_wheelbase: float, params: GoalParams, v_max: float,
                 phi_max: float, sample_step: float = 0.1, search_window: float = 5.0) -> None:
        for name, value in (("truck_wheelbase", truck_wheelbase), ("v_max", v_max),
                            ("sample_step", sample_step), ("search_window", search_window)):
            if not (isinstance(value, int | float) and math.isfinite(value) and value > 0):
                raise ValueError(f"PathFollower {name} must be a finite number > 0; got {value!r}")
        if not (isinstance(phi_max, int | float) and 0 < phi_max < math.pi / 2):
            raise ValueError(f"PathFollower phi_max must be in (0, π/2) rad; got {phi_max!r}")
        self.heading_reference = params.heading_reference
        self.path = path
        self.truck_wheelbase = float(truck_wheelbase)
        self.params = params
        self.v_max = float(v_max)
        self.phi_max = float(phi_max)
        self.lookahead_distance = params.lookahead_factor * self.truck_wheelbase
        """l_C = f_C · l0 [m]."""
        self._pursuit_gain = 2 * self.truck_wheelbase / self.lookahead_distance  # 2 l0 / l_C, eq. 9
        self._stanley_gain = params.cross_track_gain / self.v_max  # k_e / v_max, eq. 10
        self._chord_offset = self.lookahead_distance / 2 if params.heading_reference == "chord" else None

        samples = path.sample(sample_step)
        self.samples = samples
        """(M, 4) path samples: x, y, Θ, s."""
        spacing = samples[1, 3] - samples[0, 3] if path.length > 0 else sample_step
        self._window = max(2, math.ceil(search_window / spacing) + 1)
        self._last = len(samples) - 1
        bounds = np.cumsum((0.0, *path.segment_lengths)).tolist()
        self._segments = [(bounds[k], bounds[k + 1], path.segment_starts[k], path.turn_signs[k])
                          for k in range(3)]
        self.index = 0
        """Index of the last nearest sample; the next search starts here."""
        self._nearest_xy = (float(samples[0, 0]), float(samples[0, 1]))

    # The samples as complex numbers (one subtraction, one abs) and as lists for the scalar steps: made on
    # the first `update`, not for a follower that only the compiled path reads (pj_kernels.compiled).
    @cached_property
    def _xy(self):
        return self.samples[:, 0] + 1j * self.samples[:, 1]

    @cached_property
    def _x_list(self):
        return self.samples[:, 0].tolist()

    @cached_property
    def _y_list(self):
        return self.samples[:, 1].tolist()

    @cached_property
    def _heading_list(self):
        return self.samples[:, 2].tolist()

    @cached_property
    def _s_list(self):
        return self.samples[:, 3].tolist()

    def reset(self, index: int = 0) -> None:
        """Restart the nearest-point search at sample `index`."""
        if not 0 <= index <= self._last:
            raise ValueError(f"index must be a sample index in [0, {self._last}]; got {index!r}")
        self.index = int(index)
        self._nearest_xy = (self._x_list[self.index], self._y_list[self.index])

    def localize(self, world, rear_axle_xy) -> tuple[float, float]:
        """The image of a (possibly wrapped) position closest to the last nearest point: (x, y) [m].

        On a torus the path is planned in one unwrapped frame; a controller calls
        ``follower.update(follower.localize(world, p), heading)``. On the plane it returns p.
        """
        x, y = float(rear_axle_xy[0]), float(rear_axle_xy[1])
        if not world.is_torus:
            return x, y
        size = world.size
        x_ref, y_ref = self._nearest_xy
        dx, dy = x - x_ref, y - y_ref
        return x_ref + dx - size * round(dx / size), y_ref + dy - size * round(dy / size)

    def pose_at(self, s: float) -> Pose:
        """The path pose at arc length s [m]; before 0 and beyond the end on straight extensions."""
        path = self.path
        if s <= 0.0:
            (x0, y0, heading0), u = path.start, s
            return (x0 + u * math.cos(heading0), y0 + u * math.sin(heading0), heading0)
        for begin, end, (x0, y0, heading0), sign in self._segments:
            if s <= end:
                u = s - begin
                if sign == 0.0:
                    return (x0 + u * math.cos(heading0), y0 + u * math.sin(heading0), heading0)
                radius = path.radius
                heading = heading0 + sign * u / radius
                return (x0 + sign * radius * (math.sin(heading) - math.sin(heading0)),
                        y0 - sign * radius * (math.cos(heading) - math.cos(heading0)), heading)
        (x0, y0, heading0), u = path.end, s - path.length
        return (x0 + u * math.cos(heading0), y0 + u * math.sin(heading0), heading0)

    def update(self, rear_axle_xy, heading: float) -> FollowResult:
        """Steering φ_C for the truck's rear axle (x, y) [m] and heading Θ^0 [rad], in the path's frame."""
        x, y = float(rear_axle_xy[0]), float(rear_axle_xy[1])
        heading = float(heading)

        # 1. nearest sample, forward from the last index within the window
        first = self.index
        stop = min(first + self._window, self._last + 1)
        k = first + int(np.argmin(np.abs(self._xy[first:stop] - complex(x, y))))
        self.index = k

        # 2. foot point p_C on the tangent at sample k, kept between the neighbouring samples
        theta_k = self._heading_list[k]
        along = math.cos(theta_k) * (x - self._x_list[k]) + math.sin(theta_k) * (y - self._y_list[k])
        s_k = self._s_list[k]
        s_low = self._s_list[k - 1] if k > 0 else -math.inf
        s_high = self._s_list[k + 1] if k < self._last else math.inf
        s_c = min(max(s_k + along, s_low), s_high)
        nearest = self.pose_at(s_c)
        x_c, y_c, theta_c = nearest
        self._nearest_xy = (x_c, y_c)
        cross_track = -math.sin(theta_c) * (x - x_c) + math.cos(theta_c) * (y - y_c)

        # 3. lookahead point p_P and the heading error
        lookahead = self.pose_at(s_c + self.lookahead_distance)
        reference = lookahead[2] if self._chord_offset is None else self.pose_at(s_c + self._chord_offset)[2]
        heading_error = (reference - heading + math.pi) % (2 * math.pi) - math.pi

        # 4. pure pursuit + Stanley, clipped
        pursuit = math.atan(self._pursuit_gain * heading_error)
        stanley = -math.atan(self._stanley_gain * cross_track)
        steering = min(max(pursuit + stanley, -self.phi_max), self.phi_max)
        return FollowResult(
            steering=steering,
            heading_error=heading_error,
            cross_track_error=cross_track,
            nearest_index=k,
            nearest_point=nearest,
            lookahead_point=lookahead,
            needs_replan=abs(cross_track) > self.params.replan_deviation,
            remaining=max(0.0, self.path.length - s_c),
            arc_length=s_c,
        )
