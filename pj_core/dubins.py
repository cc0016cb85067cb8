"""Dubins paths: the shortest forward-only path between two poses with a bounded turning radius.

Used by the Dubins goal attraction (paper 4.1): the arc radius is the HAV's minimum stable turning
radius R_min (``HAVGeometry.min_turning_radius``). A Dubins path (Dubins 1957) is three segments, each a
left arc (L), a right arc (R) or a straight (S), in one of six words: LSL, RSR, LSR, RSL, LRL, RLR.

The math (Shkel & Lumelsky 2001, as in PythonRobotics ``PathPlanning/DubinsPath``)
-------------------------------------------------------------------------------------
Scale lengths by R and turn the frame so that the start sits at the origin and the goal on the +x axis:

    D = ‖goal_xy − start_xy‖,   d = D / R,   θ = atan2(Δy, Δx)
    α = mod(Θ_start − θ),       β = mod(Θ_goal − θ)            (mod: into [0, 2π))

Each word then has closed-form normalized lengths (t, p, q) [-] (arc angles for C, distance / R for S).
With unit circles, the left circle at the start has its centre at (−sin α, cos α), the left and right
circles at the goal at (d − sin β, cos β) and (d + sin β, −cos β):

    LSL: the straight joins the two left circles; g = (d + sin α − sin β, cos β − cos α) between centres
         p = ‖g‖,  τ = atan2(g_y, g_x);  t = mod(−α + τ),  q = mod(β − τ)
    LSR: an inner tangent; h = (d + sin α + sin β, −cos α − cos β) between centres   (needs ‖h‖ >= 2)
         p = √(‖h‖² − 4),  τ = atan2(h_y, h_x) − atan2(−2, p);  t = mod(−α + τ),  q = mod(−β + τ)
    LRL: a right circle touching both left circles                                 (needs ‖g‖ <= 4)
         p = mod(2π − 2 asin(‖g‖/4)),  t = mod(−α + τ + p/2),  q = mod(β − α − t + p)

These are Shkel & Lumelsky's formulas (p²_LSL = 2 + d² − 2cos(α−β) + 2d(sin α − sin β), etc.) written
with the centre distances, which keeps p accurate where it is close to 0 (the expanded p² loses √ε).
The other three words are mirror images: reflecting the problem across the start→goal line swaps L and
R and negates α and β, so RSR(α, β) = LSL(−α, −β), RSL(α, β) = LSR(−α, −β), RLR(α, β) = LRL(−α, −β).
The code evaluates the three formulas above once on the arrays (α, −α), (β, −β) and gets all six words.
Metric segment lengths are R·(t, p, q); the path length is R·(t + p + q).

A pose along a segment with curvature sign σ (+1 for L, −1 for R, 0 for S), starting at (x0, y0, Θ0),
after arc length u [m]:

    arc:       Θ = Θ0 + σu/R,  x = x0 + σR(sin Θ − sin Θ0),  y = y0 − σR(cos Θ − cos Θ0)
    straight:  Θ = Θ0,         x = x0 + u cos Θ0,            y = y0 + u sin Θ0

Conventions: headings [rad] counter-clockwise from +x; L turns counter-clockwise. Headings along a path
are continuous (not wrapped): they start at the start heading as given and change by ±u/R on arcs.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from pj_core import kernel_seam

WORDS: tuple[str, ...] = ("LSL", "RSR", "LSR", "RSL", "LRL", "RLR")
"""The six Dubins words, in the order `plan_all` evaluates them."""

_TURN_SIGN = {"L": 1.0, "S": 0.0, "R": -1.0}
"""Curvature sign σ of each segment letter (left = counter-clockwise = +)."""

_FULL_TURN_SNAP = 1e-12
"""An arc within this [rad] of a full turn 2π is rounding error around 0: take it as 0."""

Pose = tuple[float, float, float]


def _mod2pi(angle: np.ndarray) -> np.ndarray:
    """Angles into [0, 2π); values a rounding error below 2π become 0 (no spurious full loops)."""
    wrapped = np.mod(angle, 2 * np.pi)
    return np.where(wrapped > 2 * np.pi - _FULL_TURN_SNAP, 0.0, wrapped)


def _check_pose(name: str, pose) -> Pose:
    try:
        values = tuple(float(v) for v in pose)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a pose (x [m], y [m], heading [rad]); got {pose!r}") from None
    if len(values) != 3 or not all(math.isfinite(v) for v in values):
        raise ValueError(f"{name} must be three finite numbers (x [m], y [m], heading [rad]); got {pose!r}")
    return values


def _check_radius(radius) -> float:
    try:
        value = float(radius)
    except (TypeError, ValueError):
        raise ValueError(f"radius must be a finite turning radius > 0 m; got {radius!r}") from None
    if not (math.isfinite(value) and value > 0):
        raise ValueError(f"radius must be a finite turning radius > 0 m; got {radius!r}")
    return value


@dataclass(frozen=True)
class DubinsPath:
    """One Dubins path.

    start            (x [m], y [m], Θ [rad])  start pose
    radius           R [m]                    radius of the arcs
    word             e.g. "LSR"               segment kinds, first to last
    segment_lengths  (L1, L2, L3) [m]         arc length of each segment along the path
    """

    start: Pose
    radius: float
    word: str
    segment_lengths: tuple[float, float, float]

    def __post_init__(self) -> None:
        object.__setattr__(self, "start", _check_pose("DubinsPath.start", self.start))
        object.__setattr__(self, "radius", _check_radius(self.radius))
        if self.word not in WORDS:
            raise ValueError(f"DubinsPath.word must be one of {WORDS}; got {self.word!r}")
        lengths = tuple(float(v) for v in self.segment_lengths)
        if len(lengths) != 3 or not all(math.isfinite(v) and v >= 0 for v in lengths):
            raise ValueError(f"DubinsPath.segment_lengths must be three finite lengths >= 0 m; "
                             f"got {self.segment_lengths!r}")
        object.__setattr__(self, "segment_lengths", lengths)

    @property
    def length(self) -> float:
        """Total arc length [m]."""
        return sum(self.segment_lengths)

    @cached_property
    def turn_signs(self) -> tuple[float, float, float]:
        """Curvature sign σ of each segment: +1 left, 0 straight, −1 right."""
        return tuple(_TURN_SIGN[letter] for letter in self.word)

    @cached_property
    def segment_starts(self) -> tuple[Pose, Pose, Pose, Pose]:
        """Pose at the start of each segment, then the end pose: four (x, y, Θ)."""
        poses = [self.start]
        for sign, length in zip(self.turn_signs, self.segment_lengths, strict=True):
            poses.append(_advance(poses[-1], sign, length, self.radius))
        return tuple(poses)

    @property
    def end(self) -> Pose:
        """End pose (x, y, Θ); Θ continuous from the start heading (not wrapped)."""
        return self.segment_starts[3]

    def pose_at(self, s) -> np.ndarray:
        """Poses at arc lengths s [m] in [0, length]; s: scalar or (...,) array -> (..., 3) (x, y, Θ)."""
        s = np.asarray(s, dtype=float)
        tolerance = 1e-9 * max(1.0, self.length)
        outside = s.size and (not np.all(np.isfinite(s)) or s.min() < -tolerance
                              or s.max() > self.length + tolerance)
        if outside:
            raise ValueError(f"s must lie in [0, {self.length!r}] m (the path length); "
                             f"got values in [{s.min()!r}, {s.max()!r}]")
        bounds = np.cumsum((0.0, *self.segment_lengths))
        segment = np.clip(np.searchsorted(bounds[1:3], s, side="right"), 0, 2)
        starts = np.asarray(self.segment_starts[:3])[segment]
        u = np.clip(s, 0.0, self.length) - bounds[segment]
        sign = np.asarray(self.turn_signs)[segment]
        x0, y0, heading0 = starts[..., 0], starts[..., 1], starts[..., 2]
        heading = heading0 + sign * u / self.radius
        on_arc = sign != 0
        x = np.where(on_arc, x0 + sign * self.radius * (np.sin(heading) - np.sin(heading0)),
                     x0 + u * np.cos(heading0))
        y = np.where(on_arc, y0 - sign * self.radius * (np.cos(heading) - np.cos(heading0)),
                     y0 + u * np.sin(heading0))
        return np.stack([x, y, heading], axis=-1)

    def sample(self, step: float) -> np.ndarray:
        """Evenly spaced samples from s = 0 to s = length inclusive, spacing <= step.

        returns: (M, 4) columns x [m], y [m], Θ [rad] (continuous), s [m]; M >= 2, the last row is exactly
        the end pose (s = length).
        """
        if not (isinstance(step, int | float) and math.isfinite(step) and step > 0):
            raise ValueError(f"step must be a finite sample spacing > 0 m; got {step!r}")
        n = max(1, math.ceil(self.length / step - 1e-9))
        kernels = kernel_seam.kernels()
        if kernels is not None:  # the same samples, compiled (pj_kernels.kernels.sample_path)
            return kernels.sample_path(np.asarray(self.segment_starts, dtype=float), np.asarray(self.turn_signs),
                                       np.cumsum((0.0, *self.segment_lengths)), self.radius, self.length, n)
        s = np.linspace(0.0, self.length, n + 1)
        return np.column_stack([self.pose_at(s), s])


def _advance(pose: Pose, sign: float, u: float, radius: float) -> Pose:
    """The pose after arc length u [m] on a segment of curvature sign σ (scalar closed form above)."""
    x0, y0, heading0 = pose
    if sign == 0:
        return (x0 + u * math.cos(heading0), y0 + u * math.sin(heading0), heading0)
    heading = heading0 + sign * u / radius
    return (x0 + sign * radius * (math.sin(heading) - math.sin(heading0)),
            y0 - sign * radius * (math.cos(heading) - math.cos(heading0)),
            heading)


def _normalized_lengths(alpha: float, beta: float, d: float) -> np.ndarray:
    """(t, p, q) of every word, in `WORDS` order: (6, 3), NaN rows where a word is infeasible.

    Two elements per word (the problem and its mirror image), so the trigonometry runs on Python floats
    through the C library (`math`; `abs(complex(x, y))` is its hypot), not numpy's ufuncs: on CPUs with
    AVX-512 numpy's own SIMD arctan2, arcsin and hypot differ from the C library's in the last bit, and the
    planner's result would then depend on the machine (the compiled planner calls the C library too).
    """
    lengths = np.full((6, 3), np.nan)
    for mirror, (a, b) in enumerate(((alpha, beta), (-alpha, -beta))):
        sa, ca, sb, cb = math.sin(a), math.cos(a), math.sin(b), math.cos(b)
        # LSL (RSR mirrored): the straight joins the two left circles, length = their distance
        gap_x, gap_y = d + sa - sb, cb - ca
        centres_ll = abs(complex(gap_x, gap_y))
        tau_ll = math.atan2(gap_y, gap_x)
        lengths[mirror] = (_mod2pi(-a + tau_ll), centres_ll, _mod2pi(b - tau_ll))
        # LSR (RSL mirrored): an inner tangent of the left start circle and the right goal circle
        gap_x, gap_y = d + sa + sb, -ca - cb
        centres_lr = abs(complex(gap_x, gap_y))
        if centres_lr >= 2 - 1e-12:
            centres_lr = max(centres_lr, 2.0)
            p = math.sqrt((centres_lr - 2) * (centres_lr + 2))
            tau = math.atan2(gap_y, gap_x) - math.atan2(-2.0, p)
            lengths[2 + mirror] = (_mod2pi(-a + tau), p, _mod2pi(-b + tau))
        # LRL (RLR mirrored): a right circle touching both left circles
        if centres_ll <= 4 + 1e-12:
            p = _mod2pi(2 * np.pi - 2 * math.asin(min(centres_ll / 4, 1.0)))
            t = _mod2pi(-a + tau_ll + p / 2)
            lengths[4 + mirror] = (t, p, _mod2pi(b - a - t + p))
    return lengths  # rows: LSL, RSR, LSR, RSL, LRL, RLR


def plan_all(start, goal, radius) -> dict[str, DubinsPath]:
    """Every feasible Dubins path from start to goal (x [m], y [m], Θ [rad]) with arc radius R [m].

    Returns {word: path} in `WORDS` order. LSL and RSR always exist; LSR/RSL need the start and goal
    circles they join at least 2R apart, LRL/RLR the two circles they join at most 4R apart.
    """
    start = _check_pose("start", start)
    goal = _check_pose("goal", goal)
    radius = _check_radius(radius)
    dx, dy = goal[0] - start[0], goal[1] - start[1]
    theta = math.atan2(dy, dx)
    alpha = float(_mod2pi(start[2] - theta))
    beta = float(_mod2pi(goal[2] - theta))
    lengths = radius * _normalized_lengths(alpha, beta, math.hypot(dx, dy) / radius)
    return {word: DubinsPath(start, radius, word, tuple(row))
            for word, row in zip(WORDS, lengths.tolist(), strict=True) if all(map(math.isfinite, row))}


def plan(start, goal, radius) -> DubinsPath:
    """The shortest Dubins path from start to goal (x [m], y [m], Θ [rad]) with arc radius R [m]."""
    kernels = kernel_seam.kernels()
    if kernels is not None:  # the same path, compiled (pj_kernels.kernels.dubins_plan)
        start, goal, radius = _check_pose("start", start), _check_pose("goal", goal), _check_radius(radius)
        word, *lengths = kernels.dubins_plan(*start, *goal, radius)
        return DubinsPath(start, radius, WORDS[word], tuple(lengths))
    return min(plan_all(start, goal, radius).values(), key=lambda path: path.length)
