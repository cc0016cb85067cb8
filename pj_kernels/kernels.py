"""Compiled kernels for the paper's baseline controller, the kinematic twin and the divergence measure (numba).

The numpy code (`controller.py`, `behaviors/`, `kinematics.py`, `path_follow.py`, `run.py`) is the
reference. Here the same arithmetic runs as loops compiled by numba (`njit(cache=True)`: compiled once,
then read from numba's cache beside this file), one call per part of a control step instead of ~100
small numpy calls:

    follow        localize + pure pursuit + Stanley for every HAV (PathFollower.update)
    sample_path   a Dubins path sampled every 0.1 m (DubinsPath.sample)
    maps          gaps, rollouts, jackknife / collision danger, goal / evade / progress interest, merge
    select        Algorithm 1's argmax, the danger re-check, the fallback grid action
    step          one exact step of eq. 1-2 (kinematics.step)
    judge         jackknife state, footprint overlaps, arrival (RunMonitor.judge)
    ramp_commands     the command shaper's rate limits over a control step's physics steps (CommandShaper.ramp)
    discrete_frechet   the discrete Fréchet distance (pj_core.divergence.discrete_frechet)

Bit for bit: every kernel does the reference's floating-point operations in the reference's order, so
that a compiled run gives the same decisions and the same positions as a numpy run. numba does not
contract a·b + c into a fused multiply-add (no fastmath), and its sin, cos, tan, exp, atan, atan2, hypot
and sqrt are the C library's, which numpy's float64 loops match on x86-64 (tests/test_kernels.py checks
it). Where numpy uses an implementation of its own, the numpy call stays: tanh (the straightening level),
and the upsampling matmul (BLAS). One more is mimicked: numpy's SIMD |z| of a complex number (the path
follower's nearest-sample search), `larger · sqrt(fma(ratio, ratio, 1))`; `cabs_variant()` finds which
form this numpy uses on this machine. Sums over the fleet use numpy's pairwise summation (`_pairwise`).

Which path runs is pj_core's choice (`pj_core.kernel_seam`, PJ_KERNELS: auto, compiled, numpy); this module only
supplies the kernels (`pj_kernels.plugin`). The compiled control step covers the paper's controller
(`ControllerParams.physical` None) without context maps (`decide(with_maps=False)`); everything else runs the
numpy code.
"""

from __future__ import annotations

import math

import numpy as np

try:
    import numba
except ImportError:  # the numpy path works without it
    numba = None

if numba is not None:
    from llvmlite import ir
    from numba import types
    from numba.extending import intrinsic

    _jit = numba.njit(cache=True)

    @intrinsic
    def _fma(typingctx, a, b, c):
        """a·b + c rounded once (llvm.fma), as numpy's SIMD loops compute it."""
        signature = types.float64(types.float64, types.float64, types.float64)

        def codegen(context, builder, sig, args):
            double = ir.DoubleType()
            function = builder.module.declare_intrinsic("llvm.fma", [double],
                                                        ir.FunctionType(double, [double, double, double]))
            return builder.call(function, args)

        return signature, codegen
else:  # never installed without numba (plugin.install); plain Python for tests that import it
    def _jit(function):
        return function

    def _fma(a, b, c):
        return a * b + c


_INF = math.inf
_TWO_PI = 2 * np.pi
_EPS = float(np.finfo(float).eps)


# -- elementary operations, as numpy does them --------------------------------------------------------
@_jit
def _wrap(angle):
    """(angle + π) % 2π − π, vehicle.wrap_angle."""
    return (angle + np.pi) % (2 * np.pi) - np.pi


@_jit
def _image(d, torus, size):
    """World.displacement's minimum image of one coordinate difference."""
    if torus:
        return d - size * np.rint(d / size)
    return d


@_jit
def _cabs(re, im, variant):
    """numpy's |re + i·im|: 0 = SIMD with fma, 1 = SIMD without fma, 2 = hypot."""
    if variant == 2:
        return math.hypot(re, im)
    re, im = abs(re), abs(im)
    if re == _INF or im == _INF:
        return _INF
    larger = re if re > im else im
    smaller = im if im < re else re
    ratio = 0.0 if (larger == 0.0 or smaller == _INF) else smaller / larger
    if variant == 0:
        return math.sqrt(_fma(ratio, ratio, 1.0)) * larger
    return math.sqrt(ratio * ratio + 1.0) * larger


@_jit
def _block(values, start, n):
    """numpy's pairwise sum of values[start:start + n] for n <= 128: eight running sums, then the rest."""
    if n < 8:
        total = 0.0
        for i in range(n):
            total += values[start + i]
        return total
    r0, r1, r2, r3 = values[start], values[start + 1], values[start + 2], values[start + 3]
    r4, r5, r6, r7 = values[start + 4], values[start + 5], values[start + 6], values[start + 7]
    i = 8
    while i < n - (n % 8):
        r0 += values[start + i]
        r1 += values[start + i + 1]
        r2 += values[start + i + 2]
        r3 += values[start + i + 3]
        r4 += values[start + i + 4]
        r5 += values[start + i + 5]
        r6 += values[start + i + 6]
        r7 += values[start + i + 7]
        i += 8
    total = ((r0 + r1) + (r2 + r3)) + ((r4 + r5) + (r6 + r7))
    while i < n:
        total += values[start + i]
        i += 1
    return total


@_jit
def _pairwise(values, start, n):
    """numpy's pairwise sum of values[start:start + n] (np.add.reduce over a contiguous axis).

    Above 128 values numpy sums two halves (the first a multiple of 8 long) recursively; the recursion
    is walked here with explicit stacks (numba's cache does not keep recursive functions).
    """
    if n <= 128:
        return _block(values, start, n)
    node_start = np.empty(64, dtype=np.int64)
    node_size = np.empty(64, dtype=np.int64)
    node_phase = np.zeros(64, dtype=np.int64)
    sums = np.empty(64)
    top, depth = 0, 0
    node_start[0], node_size[0] = start, n
    while top >= 0:
        first, size = node_start[top], node_size[top]
        half = size // 2
        half -= half % 8
        if size <= 128:
            sums[depth] = _block(values, first, size)
            depth += 1
            top -= 1
        elif node_phase[top] == 0:
            node_phase[top] = 1
            top += 1
            node_start[top], node_size[top], node_phase[top] = first, half, 0
        elif node_phase[top] == 1:
            node_phase[top] = 2
            top += 1
            node_start[top], node_size[top], node_phase[top] = first + half, size - half, 0
        else:
            depth -= 1
            sums[depth - 1] = sums[depth - 1] + sums[depth]
            top -= 1
    return sums[0]


@_jit
def _sinc_half(angle):
    """kinematics._sinc_half: np.sinc(angle / 2π) = sin(y) / y, y = π·(angle / 2π) (eps at 0)."""
    y = np.pi * (angle / (2 * np.pi))
    if y == 0.0:
        y = _EPS
    return math.sin(y) / y


# -- eq. 1-2: one step ---------------------------------------------------------------------------------
@_jit
def _trailer_rates(headings, speed, inverse_lengths, out):
    """kinematics._trailer_rates for one HAV: out[j-1] = Θ̇_j, j = 1..N."""
    n = headings.shape[0] - 1
    product = 1.0
    towing = speed
    for j in range(n):
        delta = headings[j + 1] - headings[j]
        if j > 0:
            towing = speed * product
        product = product * math.cos(delta) if j > 0 else math.cos(delta)
        out[j] = -towing * inverse_lengths[j] * math.sin(delta)


@_jit
def _headings_step(headings, lengths, speed, steering, dt, out, work):
    """Headings after one RK4 step of kinematics.step (one sub-step) for one HAV and action.

    headings, lengths, out: (N+1,); work: (6, N+1) scratch.
    """
    n = headings.shape[0] - 1
    curvature = math.tan(steering) / lengths[0]
    truck_rate = speed * curvature
    inverse = work[0]
    for j in range(n):
        inverse[j] = 1.0 / lengths[j + 1]
    k1, k2, k3, k4, state = work[1], work[2], work[3], work[4], work[5]
    h = dt / 1
    _trailer_rates(headings, speed, inverse, k1)
    half = h / 2
    state[0] = headings[0] + half * truck_rate
    for j in range(n):
        state[j + 1] = headings[j + 1] + half * k1[j]
    _trailer_rates(state, speed, inverse, k2)
    state[0] = headings[0] + half * truck_rate
    for j in range(n):
        state[j + 1] = headings[j + 1] + half * k2[j]
    _trailer_rates(state, speed, inverse, k3)
    state[0] = headings[0] + h * truck_rate
    for j in range(n):
        state[j + 1] = headings[j + 1] + h * k3[j]
    _trailer_rates(state, speed, inverse, k4)
    sixth = h / 6
    out[0] = headings[0] + sixth * (6 * truck_rate)
    for j in range(n):
        out[j + 1] = headings[j + 1] + sixth * (k1[j] + 2 * (k2[j] + k3[j]) + k4[j])


@_jit
def step(rear_axle, headings, lengths, speed, steering, dt):
    """kinematics.step for a fleet, in place: rear_axle (H, 2) and headings (H, S) are overwritten.

    lengths (H, S) [m]; speed v0, steering φ (H,); dt [s]. Each HAV's new state depends only on its own.
    """
    work = np.empty((6, headings.shape[1]))
    for i in range(headings.shape[0]):
        curvature = math.tan(steering[i]) / lengths[i, 0]
        distance = speed[i] * dt
        turn = curvature * distance
        chord = distance * _sinc_half(turn)
        middle = headings[i, 0] + turn / 2
        rear_axle[i, 0] = rear_axle[i, 0] + chord * math.cos(middle)
        rear_axle[i, 1] = rear_axle[i, 1] + chord * math.sin(middle)
        _headings_step(headings[i], lengths[i], speed[i], steering[i], dt, headings[i], work)


# -- Dubins paths and the path follower -----------------------------------------------------------------
@_jit
def sample_path(starts, signs, bounds, radius, length, n):
    """DubinsPath.sample: (n + 1, 4) rows x, y, Θ, s at s = linspace(0, length, n + 1).

    starts: (4, 3) segment start poses and the end pose; signs: (3,) σ; bounds: (4,) cumulative lengths.
    """
    out = np.empty((n + 1, 4))
    spacing = length / n
    # sin and cos of each segment's start heading, once (the same values the reference computes per sample)
    sin0, cos0 = np.empty(3), np.empty(3)
    for k in range(3):
        sin0[k], cos0[k] = math.sin(starts[k, 2]), math.cos(starts[k, 2])
    for i in range(n + 1):
        if spacing == 0.0:
            s = (i / n) * length + 0.0
        else:
            s = i * spacing + 0.0
        if i == n:
            s = length
        segment = (1 if s >= bounds[1] else 0) + (1 if s >= bounds[2] else 0)
        clipped = min(max(s, 0.0), length)
        u = clipped - bounds[segment]
        sign = signs[segment]
        x0, y0, heading0 = starts[segment, 0], starts[segment, 1], starts[segment, 2]
        heading = heading0 + sign * u / radius
        if sign != 0:
            out[i, 0] = x0 + sign * radius * (math.sin(heading) - sin0[segment])
            out[i, 1] = y0 - sign * radius * (math.cos(heading) - cos0[segment])
        else:
            out[i, 0] = x0 + u * cos0[segment]
            out[i, 1] = y0 + u * sin0[segment]
        out[i, 2] = heading
        out[i, 3] = s
    return out


PATH_WIDTH = 23
"""Columns of a packed path row (`pack_path`): segment starts and end pose (4 × 3), turn signs σ (3),
cumulative segment lengths (4), R, length, the follower's 2 l0 / l_C and its heading-reference offset."""


def pack_path(follower) -> np.ndarray:
    """A PathFollower's path as one row of `PATH_WIDTH` floats (the values the follower itself uses)."""
    path = follower.path
    row = np.empty(PATH_WIDTH)
    row[0:12] = np.asarray(path.segment_starts, dtype=float).ravel()
    row[12:15] = path.turn_signs
    row[15:19] = np.cumsum((0.0, *path.segment_lengths))
    row[19], row[20] = path.radius, path.length
    row[21] = follower._pursuit_gain
    row[22] = follower._chord_offset if follower._chord_offset is not None else follower.lookahead_distance
    return row


@_jit
def _pose_at(s, path):
    """PathFollower.pose_at on a packed path row: the pose at arc length s, straight beyond both ends."""
    radius, length = path[19], path[20]
    if s <= 0.0:
        x0, y0, heading0 = path[0], path[1], path[2]
        return x0 + s * math.cos(heading0), y0 + s * math.sin(heading0), heading0
    for k in range(3):
        if s <= path[16 + k]:
            u = s - path[15 + k]
            x0, y0, heading0 = path[3 * k], path[3 * k + 1], path[3 * k + 2]
            sign = path[12 + k]
            if sign == 0.0:
                return x0 + u * math.cos(heading0), y0 + u * math.sin(heading0), heading0
            heading = heading0 + sign * u / radius
            return (x0 + sign * radius * (math.sin(heading) - math.sin(heading0)),
                    y0 - sign * radius * (math.cos(heading) - math.cos(heading0)), heading)
    x0, y0, heading0 = path[9], path[10], path[11]
    u = s - length
    return x0 + u * math.cos(heading0), y0 + u * math.sin(heading0), heading0


CONFIG_PARAMETERS = ("dt", "jackknife.limit", "collision.lookahead", "evade.band", "evade.exponent", "evade.lookahead",
                     "goal.sigma_phi", "goal.sigma_v", "grid.v_max", "progress.period", "progress.increment",
                     "goal.weight", "straighten.weight", "evade.weight", "progress.weight", "danger_threshold",
                     "grid.phi_max", "goal.replan_deviation", "straighten.normalize")
"""The controller kernels' scalar parameters, by their `ControllerParams` field path: `CompiledDecide` fills the
config array from the dataclasses (`pj_core.params.field_value`), and a kernel reads a parameter at its position
below. A behavior's new parameter is one more path here."""

CONFIG_DERIVED = ("torus", "size", "cell", "stanley", "variant")
"""Values derived from the parameters and the world, after them: the world is a torus (1.0) and its edge [m], one
upsampled steering cell 2 φ^max / (n_φ^int − 1) [rad], the Stanley gain k_e / v^max [1/s], `cabs_variant()`."""

CONFIG = CONFIG_PARAMETERS + CONFIG_DERIVED
"""The config array's layout (`CompiledDecide.config`)."""

DT, LIMIT, COLLISION_LOOKAHEAD, BAND, EXPONENT, EVADE_LOOKAHEAD = (CONFIG.index(name) for name in CONFIG[:6])
SIGMA_PHI, SIGMA_V, V_MAX, PERIOD, INCREMENT = (CONFIG.index(name) for name in CONFIG[6:11])
W_GOAL, W_STRAIGHTEN, W_EVADE, W_PROGRESS, THRESHOLD = (CONFIG.index(name) for name in CONFIG[11:16])
PHI_MAX, REPLAN, NORMALIZE = (CONFIG.index(name) for name in CONFIG[16:19])
TORUS, SIZE, CELL, STANLEY, VARIANT = (CONFIG.index(name) for name in CONFIG_DERIVED)
CONFIG_SIZE = len(CONFIG)
# Rows of the per-step (H,) outputs: floats (5, H) and flags (7, H).
SPEED, STEERING, TARGET, CROSS_TRACK, HEADING_ERROR = range(5)
REPLANNED, FAILED, EVADING, MOVING_BLOCKED, NEW_GOAL, REPLAN_NEEDED, NEAR = range(7)
# Columns of the followers' int state (H, 4).
OFFSET, COUNT, WINDOW, INDEX = range(4)


@_jit
def follow(rows, positions, headings, samples, paths, state, nearest, planned_goal, goal_index, config, final,
           floats, flags, standstill, last_speed, count_standstill):
    """PathFollower.localize + update for HAVs `rows`: φ_C, e_P, e_H into floats; flags NEW_GOAL (a HAV
    whose goal has no path yet: skipped, the caller plans it) and, unless `final`, REPLAN_NEEDED (|e_P| >
    e_P^max or past the path's end). With count_standstill first n_standstill += 1 where the last
    executed speed is 0, else 0 (every HAV, in place, as PreventJack.decide does).

    samples: (M_total, 4) every HAV's path samples, HAV i's at state[i, OFFSET] : + state[i, COUNT];
    paths: (H, PATH_WIDTH) packed paths; state[:, INDEX], nearest: the last nearest sample and foot point.
    returns 1 if some HAV needs a new goal's path, + 2 if some needs a replan.
    """
    if count_standstill:
        for i in range(standstill.shape[0]):
            standstill[i] = standstill[i] + 1 if last_speed[i] == 0 else 0
    torus, size, variant = config[TORUS] != 0, config[SIZE], int(config[VARIANT])
    phi_max, stanley_gain = config[PHI_MAX], config[STANLEY]
    code = 0
    for i in rows:
        if planned_goal[i] != goal_index[i]:
            flags[NEW_GOAL, i] = True
            code |= 1
            continue
        x, y = positions[i, 0], positions[i, 1]
        if torus:
            x_ref, y_ref = nearest[i, 0], nearest[i, 1]
            dx, dy = x - x_ref, y - y_ref
            x = x_ref + dx - size * np.rint(dx / size)
            y = y_ref + dy - size * np.rint(dy / size)
        heading = headings[i, 0]
        path = paths[i]
        base, last = state[i, OFFSET], state[i, COUNT] - 1
        first = state[i, INDEX]
        stop = min(first + state[i, WINDOW], last + 1)
        k = first
        best = _cabs(samples[base + first, 0] - x, samples[base + first, 1] - y, variant)
        for m in range(first + 1, stop):
            distance = _cabs(samples[base + m, 0] - x, samples[base + m, 1] - y, variant)
            if distance < best:
                best, k = distance, m
        state[i, INDEX] = k
        theta_k = samples[base + k, 2]
        along = math.cos(theta_k) * (x - samples[base + k, 0]) + math.sin(theta_k) * (y - samples[base + k, 1])
        s_c = samples[base + k, 3] + along
        s_low = samples[base + k - 1, 3] if k > 0 else -_INF
        s_high = samples[base + k + 1, 3] if k < last else _INF
        if s_low > s_c:
            s_c = s_low
        if s_high < s_c:
            s_c = s_high
        x_c, y_c, theta_c = _pose_at(s_c, path)
        nearest[i, 0], nearest[i, 1] = x_c, y_c
        error = -math.sin(theta_c) * (x - x_c) + math.cos(theta_c) * (y - y_c)
        reference = _pose_at(s_c + path[22], path)[2]
        angle = (reference - heading + math.pi) % (2 * math.pi) - math.pi
        steering = math.atan(path[21] * angle) + -math.atan(stanley_gain * error)
        if -phi_max > steering:
            steering = -phi_max
        if phi_max < steering:
            steering = phi_max
        floats[TARGET, i], floats[CROSS_TRACK, i], floats[HEADING_ERROR, i] = steering, error, angle
        if not final and (abs(error) > config[REPLAN] or s_c > path[20]):
            flags[REPLAN_NEEDED, i] = True
            code |= 2
    return code


@_jit
def _split(x):
    """Veltkamp's split of x into high and low halves (CPython's dl_split)."""
    t = x * 134217729.0
    hi = t - (t - x)
    return hi, x - hi


@_jit
def _exact_product(x, y):
    """x·y as a sum of two doubles (Dekker; CPython 3.11's dl_mul)."""
    x_hi, x_lo = _split(x)
    y_hi, y_lo = _split(y)
    p = x_hi * y_hi
    q = x_hi * y_lo + x_lo * y_hi
    z = p + q
    return z, p - z + q + x_lo * y_lo


@_jit
def _python_hypot(a, b):
    """CPython's math.hypot(a, b) (its vector_norm: scaled, compensated, one correction step); the planner
    uses Python's hypot, which is not the C library's."""
    a, b = abs(a), abs(b)
    largest = a if a > b else b
    if largest == _INF:
        return largest
    if a != a or b != b:
        return math.nan
    if largest == 0.0:
        return largest
    exponent = math.frexp(largest)[1]
    if exponent < -1023:  # subnormal: CPython rescales; never a path length here
        return math.hypot(a, b)
    scale = math.ldexp(1.0, -exponent)
    total, low_products, low_sums = 1.0, 0.0, 0.0
    for x in (a * scale, b * scale):
        high, low = _exact_product(x, x)
        new_total = total + high
        low_sums += (total - new_total) + high
        total = new_total
        low_products += low
    h = math.sqrt(total - 1.0 + (low_products + low_sums))
    high, low = _exact_product(-h, h)
    new_total = total + high
    low_sums += (total - new_total) + high
    total = new_total
    low_products += low
    x = total - 1.0 + (low_products + low_sums)
    h += x / (2.0 * h)
    return h / scale


@_jit
def _mod2pi(angle):
    """dubins._mod2pi: into [0, 2π), a rounding error below 2π taken as 0."""
    wrapped = angle % (2 * np.pi)
    return 0.0 if wrapped > 2 * np.pi - 1e-12 else wrapped


@_jit
def dubins_plan(x0, y0, heading0, x1, y1, heading1, radius):
    """dubins.plan: (word index in dubins.WORDS, the three segment lengths [m]) of the shortest path."""
    dx, dy = x1 - x0, y1 - y0
    theta = math.atan2(dy, dx)
    alpha = _mod2pi(heading0 - theta)
    beta = _mod2pi(heading1 - theta)
    d = _python_hypot(dx, dy) / radius
    lengths = np.full((6, 3), np.nan)
    for mirror in range(2):  # the problem and its mirror image (L <-> R): rows 0/1, 2/3, 4/5
        a = alpha if mirror == 0 else -alpha
        b = beta if mirror == 0 else -beta
        sa, ca, sb, cb = math.sin(a), math.cos(a), math.sin(b), math.cos(b)
        gap_x, gap_y = d + sa - sb, cb - ca
        centres_ll = math.hypot(gap_x, gap_y)
        tau_ll = math.atan2(gap_y, gap_x)
        lengths[mirror] = (_mod2pi(-a + tau_ll), centres_ll, _mod2pi(b - tau_ll))
        gap_x, gap_y = d + sa + sb, -ca - cb
        centres_lr = math.hypot(gap_x, gap_y)
        if centres_lr >= 2 - 1e-12:
            centres_lr = max(centres_lr, 2.0)
            p = math.sqrt((centres_lr - 2) * (centres_lr + 2))
            tau = math.atan2(gap_y, gap_x) - math.atan2(-2.0, p)
            lengths[2 + mirror] = (_mod2pi(-a + tau), p, _mod2pi(-b + tau))
        if centres_ll <= 4 + 1e-12:
            half_gap = min(centres_ll / 4, 1.0)
            p = _mod2pi(2 * np.pi - 2 * math.asin(half_gap))
            t = _mod2pi(-a + tau_ll + p / 2)
            lengths[4 + mirror] = (t, p, _mod2pi(b - a - t + p))
    best, best_length = -1, _INF
    for word in range(6):
        l1, l2, l3 = radius * lengths[word, 0], radius * lengths[word, 1], radius * lengths[word, 2]
        if not (math.isfinite(l1) and math.isfinite(l2) and math.isfinite(l3)):
            continue
        total = 0 + l1 + l2 + l3
        if total < best_length:
            best, best_length = word, total
        lengths[word] = (l1, l2, l3)
    return best, lengths[best, 0], lengths[best, 1], lengths[best, 2]


# -- the context maps and Algorithm 1 --------------------------------------------------------------------
@_jit
def _jackknife_near(headings, valid, bound, limit):
    """behaviors.jackknife.can_reach_limit for one HAV."""
    for j in range(valid.shape[0]):
        if valid[j] and abs(_wrap(headings[j + 1] - headings[j])) + bound[j] > limit:
            return True
    return False


@_jit
def _jackknifes(headings, lengths, valid, speed, steering, dt, limit, after, work):
    """behaviors.jackknife.jackknife_danger of one action after one step: True if some |δ_j| > limit."""
    _headings_step(headings, lengths, speed, steering, dt, after, work)
    for j in range(valid.shape[0]):
        if valid[j] and abs(_wrap(after[j + 1] - after[j])) > limit:
            return True
    return False


@_jit
def _penalty(gap, band, exponent):
    """behaviors.evade.separation_penalty of one separation g [m]."""
    inside = min(max(1.0 - gap / band, 0.0), 1.0) ** exponent
    return 1.0 if gap < 0 else inside


_PRUNE_MARGIN = 1e-6
"""[m] A neighbour whose current separation exceeds a rollout's length by more than this cannot meet any of
its samples (each lies within the rollout's arc length of the rear axle, up to ~1e-15 m of rounding), so
its distances are not computed: its hit is False and its evade penalty exactly 0, as the reference finds."""


@_jit
def _collisions(own, xs, ys, positions, radii, torus, size, gap, reach_limit):
    """behaviors.collision.collision_danger of one rollout (samples xs, ys): HAVs whose footprint it enters.

    gap: (H,) current separations of HAV `own`; neighbours with gap > reach_limit are skipped (none hit).
    """
    hits = 0
    for h in range(positions.shape[0]):
        if h == own or gap[h] > reach_limit:
            continue
        reach = radii[own] + radii[h]
        for s in range(xs.shape[0]):
            dx = _image(positions[h, 0] - xs[s], torus, size)
            dy = _image(positions[h, 1] - ys[s], torus, size)
            if math.hypot(dx, dy) <= reach:
                hits += 1
                break
    return float(hits)


@_jit
def maps(index, positions, headings, lengths, valid, radii, step_bound, standstill, tanh_values, straighten,
         local_rollouts, speeds, steerings, config, floats, flags, filtered, blocked, gap):
    """Steps 2-4 of PreventJack.decide up to Algorithm 1's filtered interest C_F (before upsampling).

    index: (k,) active HAVs; headings (H, ≥S); lengths (H, S); valid, step_bound (H, S − 1); standstill
    n_standstill (H,); tanh_values (k, N): numpy's tanh of `straighten_argument`; straighten (H, N + 1):
    the weights j^−0.2 on real joints and their sum; local_rollouts (H, n_φ, K + 1, 2): the controller's
    arc samples in the truck frame; floats[TARGET]: φ_C. Writes filtered[:k], blocked[:k] (k, n_v, n_φ)
    and flags[NEAR], gap[:k] (k, H) the current separations; returns may_collide.
    """
    dt, limit, threshold = config[DT], config[LIMIT], config[THRESHOLD]
    band, exponent = config[BAND], config[EXPONENT]
    torus, size = config[TORUS] != 0, config[SIZE]
    k_count, count = index.shape[0], positions.shape[0]
    n_v, n_phi = speeds.shape[0], steerings.shape[0]
    n_segments = lengths.shape[1]
    n_samples = local_rollouts.shape[2] - 1
    # current separations g = ‖p_i − p_h‖ − d_{i,h} (PreventJack._gaps), inf to oneself
    may_collide, may_evade = False, False
    for r in range(k_count):
        i = index[r]
        near = False
        for h in range(count):
            dx = _image(positions[h, 0] - positions[i, 0], torus, size)
            dy = _image(positions[h, 1] - positions[i, 1], torus, size)
            value = _INF if h == i else math.hypot(dx, dy) - (radii[i] + radii[h])
            gap[r, h] = value
            may_collide |= value <= config[COLLISION_LOOKAHEAD]
            near |= value < band + config[EVADE_LOOKAHEAD]
        flags[NEAR, i] = near
        may_evade |= near

    # jackknife prevention: one step of every action, only where a joint can reach the limit
    jack = np.zeros((k_count, n_v * n_phi), dtype=np.bool_)
    after = np.empty(n_segments)
    work = np.empty((6, n_segments))
    for r in range(k_count):
        i = index[r]
        if _jackknife_near(headings[i, :n_segments], valid[i], step_bound[i], limit):
            for m in range(n_v):
                for q in range(n_phi):
                    jack[r, m * n_phi + q] = _jackknifes(headings[i, :n_segments], lengths[i], valid[i], speeds[m],
                                                         steerings[q], dt, limit, after, work)

    # collision prevention and evade attraction along the steering rollouts (shared by every v > 0)
    collision = np.zeros((k_count, n_phi))
    endpoint_interest = np.ones((k_count, n_phi))
    standing = np.ones(k_count)
    penalty = np.empty(count)
    xs, ys = np.empty(n_samples), np.empty(n_samples)
    # rollouts reach d_coll^LA (its last sample) and d_evade^LA (the endpoint) from the rear axle
    collision_reach = config[COLLISION_LOOKAHEAD] + _PRUNE_MARGIN
    evade_reach = band + config[EVADE_LOOKAHEAD] + _PRUNE_MARGIN
    if may_collide or may_evade:
        for r in range(k_count):
            i = index[r]
            cos, sin = math.cos(headings[i, 0]), math.sin(headings[i, 0])
            for q in range(n_phi):
                for s in range(n_samples):
                    lx, ly = local_rollouts[i, q, s, 0], local_rollouts[i, q, s, 1]
                    xs[s] = positions[i, 0] + cos * lx - sin * ly
                    ys[s] = positions[i, 1] + sin * lx + cos * ly
                if may_collide:
                    collision[r, q] = _collisions(i, xs, ys, positions, radii, torus, size, gap[r], collision_reach)
                if may_evade:
                    lx, ly = local_rollouts[i, q, n_samples, 0], local_rollouts[i, q, n_samples, 1]
                    x = positions[i, 0] + cos * lx - sin * ly
                    y = positions[i, 1] + sin * lx + cos * ly
                    for h in range(count):
                        if gap[r, h] > evade_reach:
                            penalty[h] = 0.0
                            continue
                        dx = _image(positions[h, 0] - x, torus, size)
                        dy = _image(positions[h, 1] - y, torus, size)
                        penalty[h] = _penalty(math.hypot(dx, dy) - (radii[i] + radii[h]), band, exponent)
                    penalty[i] = 0.0
                    endpoint_interest[r, q] = max(0.0, 1.0 - _pairwise(penalty, 0, count))
            if may_evade:
                for h in range(count):
                    penalty[h] = _penalty(gap[r, h], band, exponent)
                standing[r] = max(0.0, 1.0 - _pairwise(penalty, 0, count))

    # the six maps, merged (Algorithm 1): B = OR(C_D > ε_D), C_F = (1 − B) ⊙ Σ w C_I
    w_goal, w_straighten = config[W_GOAL], config[W_STRAIGHTEN]
    w_evade, w_progress = config[W_EVADE], config[W_PROGRESS]
    sigma_phi, sigma_v, v_max = config[SIGMA_PHI], config[SIGMA_V], config[V_MAX]
    period = np.int64(config[PERIOD])
    n_joints = tanh_values.shape[1]
    terms = np.empty(n_joints)
    for r in range(k_count):
        i = index[r]
        level = (standstill[i] // period) * config[INCREMENT]
        # straightening_level: I_J = Σ_j j^−0.2 (1 + tanh(0.5 − 2 cos δ_j)), normalized by 2 Σ_j j^−0.2
        for j in range(n_joints):
            terms[j] = straighten[i, j] * (1.0 + tanh_values[r, j])
        straight_level = _pairwise(terms, 0, n_joints)
        if config[NORMALIZE] != 0:
            straight_level = straight_level / (2.0 * straighten[i, n_joints])
        target = floats[TARGET, i]
        for m in range(n_v):
            speed_term = ((speeds[m] - v_max) / sigma_v) ** 2
            moving = speeds[m] > 0
            for q in range(n_phi):
                steering_term = ((steerings[q] - target) / sigma_phi) ** 2
                goal = math.exp(-0.5 * (steering_term + speed_term))
                straighten_value = straight_level if abs(steerings[q]) < 1e-12 else 0.0
                evade = endpoint_interest[r, q] if moving else standing[r]
                progress = level if moving else 0.0
                danger = collision[r, q] if moving else 0.0
                merged = 0 + w_goal * goal
                merged = merged + w_straighten * straighten_value
                merged = merged + w_evade * evade
                merged = merged + w_progress * progress
                block = (1.0 if jack[r, m * n_phi + q] else 0.0) > threshold or danger > threshold
                blocked[r, m, q] = block
                filtered[r, m, q] = 0.0 if block else merged
    return may_collide


@_jit
def straighten_argument(index, headings, out):
    """out[:k] = 0.5 − 2 cos δ_j of HAVs `index`, (k, N): the argument of the straightening level's tanh."""
    for r in range(index.shape[0]):
        i = index[r]
        for j in range(out.shape[1]):
            out[r, j] = 0.5 - 2.0 * math.cos(_wrap(headings[i, j + 1] - headings[i, j]))


@_jit
def _argmax_prefer_fast(values, r):
    """context_map.argmax_prefer_fast of map r: the first maximum scanning speeds from the fastest."""
    p_count, q_count = values.shape[1], values.shape[2]
    best_p, best_q, best = p_count - 1, 0, values[r, p_count - 1, 0]
    for p in range(p_count - 1, -1, -1):
        for q in range(q_count):
            if values[r, p, q] > best:
                best, best_p, best_q = values[r, p, q], p, q
    return best_p, best_q


@_jit
def select(index, active, fine, filtered, blocked, may_collide, positions, headings, lengths, valid, radii,
           step_bound, speeds, steerings, fine_speeds, fine_steerings, collision_distances, config, floats, flags,
           out_blocked, gap):
    """Step 4's argmax and step 5 of PreventJack.decide: the executed action of every active HAV.

    fine: (k, n_v^int, n_φ^int) upsampled C_F; filtered, blocked: `maps`' (k, n_v, n_φ). Writes floats
    SPEED, STEERING, flags FAILED, EVADING, MOVING_BLOCKED and out_blocked (H, n_v, n_φ); inactive HAVs
    keep their zeros.
    """
    dt, limit, threshold, cell = config[DT], config[LIMIT], config[THRESHOLD], config[CELL]
    torus, size = config[TORUS] != 0, config[SIZE]
    n_segments = lengths.shape[1]
    n_v, n_phi = speeds.shape[0], steerings.shape[0]
    after = np.empty(n_segments)
    work = np.empty((6, n_segments))
    n_samples = collision_distances.shape[0]
    xs, ys = np.empty(n_samples), np.empty(n_samples)
    masked = np.empty((1, n_v, n_phi))
    for r in range(index.shape[0]):
        i = index[r]
        p, q = _argmax_prefer_fast(fine, r)
        speed, steering = fine_speeds[p], fine_steerings[q]
        all_blocked, all_moving_blocked = True, True
        for m in range(n_v):
            for n in range(n_phi):
                all_blocked &= blocked[r, m, n]
                if speeds[m] > 0:
                    all_moving_blocked &= blocked[r, m, n]
                out_blocked[i, m, n] = blocked[r, m, n]
                masked[0, m, n] = -_INF if blocked[r, m, n] else filtered[r, m, n]
        flags[MOVING_BLOCKED, i] = all_moving_blocked and active[i]
        # re-check the executed action against both danger behaviors
        failed = False
        if _jackknife_near(headings[i, :n_segments], valid[i], step_bound[i], limit):
            failed = (1.0 if _jackknifes(headings[i, :n_segments], lengths[i], valid[i], speed, steering, dt, limit,
                                         after, work) else 0.0) > threshold
        if may_collide:
            curvature = math.tan(steering) / lengths[i, 0]
            for s in range(n_samples):
                turn = curvature * collision_distances[s]
                chord = collision_distances[s] * _sinc_half(turn)
                middle = headings[i, 0] + turn / 2
                xs[s] = positions[i, 0] + chord * math.cos(middle)
                ys[s] = positions[i, 1] + chord * math.sin(middle)
            reach_limit = collision_distances[n_samples - 1] + _PRUNE_MARGIN
            failed |= speed > 0 and _collisions(i, xs, ys, positions, radii, torus, size, gap[r],
                                                reach_limit) > threshold
        if failed:
            best_m, best_n = _argmax_prefer_fast(masked, 0)
            speed, steering = speeds[best_m], steerings[best_n]
        if all_blocked:
            speed, steering = 0.0, 0.0
        floats[SPEED, i], floats[STEERING, i], flags[FAILED, i] = speed, steering, failed
        flags[EVADING, i] = flags[NEAR, i] and abs(steering - floats[TARGET, i]) > cell


@_jit
def commands_within(speed, steering, n, speed_limit, steering_limit, tolerance):
    """True when speed and steering are (n,) finite commands in [−tolerance, speed_limit] and
    [−steering_limit, steering_limit] (protocol.checked_decision's checks, passed; False: let it name the fault)."""
    if speed.ndim != 1 or steering.ndim != 1 or speed.shape[0] != n or steering.shape[0] != n:
        return False
    for i in range(n):
        v, phi = speed[i], steering[i]
        if not (math.isfinite(v) and math.isfinite(phi) and -tolerance <= v <= speed_limit
                and abs(phi) <= steering_limit):
            return False
    return True


# -- the run judge ---------------------------------------------------------------------------------------
@_jit
def judge(rear_axle, headings, valid, radii, goals, stage, limit, torus, size, arrival_distance, arrival_heading,
          driven, dt, standstill_distance, distance, driving_time, arrived, reached, jackknifed, events, pairs):
    """RunMonitor.judge's arithmetic for the state after a step, in place.

    Adds `driven` to distance and dt to the driving time of HAVs not arrived; writes jackknifed (H,)
    (some |δ_j| > limit), the jackknife onsets (indices, events[0]), the footprint-overlapping pairs i < h
    (pairs), the HAVs that arrive now (indices, events[1]: ‖p − goal‖ ≤ arrival_distance and |e_Θ| ≤
    arrival_heading), marked in arrived and counted in reached. goals: (H, G, 3); stage: the goal index.
    returns (onsets, pair count, arrivals, moved: some HAV drove more than standstill_distance, all arrived).
    """
    count = rear_axle.shape[0]
    moved = False
    for i in range(count):
        distance[i] = distance[i] + driven[i]
        driving_time[i] = driving_time[i] + (0.0 if arrived[i] else dt)
        moved |= driven[i] > standstill_distance
    onsets = 0
    for i in range(count):
        now = False
        for j in range(valid.shape[1]):
            if valid[i, j] and abs(_wrap(headings[i, j + 1] - headings[i, j])) > limit:
                now = True
        if now and not jackknifed[i]:
            events[0, onsets] = i
            onsets += 1
        jackknifed[i] = now
    n_pairs = 0
    for i in range(count):
        for h in range(i + 1, count):
            dx = _image(rear_axle[h, 0] - rear_axle[i, 0], torus, size)
            dy = _image(rear_axle[h, 1] - rear_axle[i, 1], torus, size)
            if math.hypot(dx, dy) <= radii[i] + radii[h]:
                pairs[n_pairs, 0], pairs[n_pairs, 1] = i, h
                n_pairs += 1
    arrivals = 0
    for i in range(count):
        dx = _image(goals[i, stage, 0] - rear_axle[i, 0], torus, size)
        dy = _image(goals[i, stage, 1] - rear_axle[i, 1], torus, size)
        to_goal = math.sqrt(0.0 + dx * dx + dy * dy)
        heading_error = abs(_wrap(headings[i, 0] - goals[i, stage, 2]))
        if not arrived[i] and to_goal <= arrival_distance and heading_error <= arrival_heading:
            events[1, arrivals] = i
            arrivals += 1
    for a in range(arrivals):
        arrived[events[1, a]] = True
        reached[events[1, a]] += 1
    return onsets, n_pairs, arrivals, moved, arrived.all()


def cabs_variant() -> int:
    """Which form of |z| numpy's complex absolute uses here (see `_cabs`); -1 if none matches."""
    rng = np.random.default_rng(0)
    z = rng.uniform(-50, 50, 4096) + 1j * rng.uniform(-50, 50, 4096)
    z[:64] *= 1e-3
    reference = np.abs(z)
    for variant in (0, 1, 2):
        if np.array_equal(_cabs_many(z.real.copy(), z.imag.copy(), variant), reference):
            return variant
    return -1


@_jit
def _cabs_many(re, im, variant):
    out = np.empty(re.shape[0])
    for i in range(re.shape[0]):
        out[i] = _cabs(re[i], im[i], variant)
    return out


@_jit
def discrete_frechet(a, b):
    """pj_core.divergence.discrete_frechet on (M, 2) and (N, 2) float arrays, row by row in O(N) memory: the same
    distances (hypot, as numpy's) and the same max / min, so the same value bit for bit."""
    m, n = a.shape[0], b.shape[0]
    previous = np.empty(n)
    current = np.empty(n)
    for i in range(m):
        for j in range(n):
            d = math.hypot(a[i, 0] - b[j, 0], a[i, 1] - b[j, 1])
            if i == 0 and j == 0:
                current[j] = d
                continue
            best = _INF
            if i > 0:
                best = min(best, previous[j])
            if j > 0:
                best = min(best, current[j - 1])
            if i > 0 and j > 0:
                best = min(best, previous[j - 1])
            current[j] = max(d, best)
        previous, current = current, previous
    return previous[n - 1]


@_jit
def _increments(state, scaled, out):
    """jackknife._headings_step's increments: out_j = (−ds/l_j · sin δ_j) · Π_{k<j} cos δ_k, the product
    accumulated left to right as numpy's cumprod does."""
    product, previous = 1.0, 0.0
    for j in range(out.shape[0]):
        delta = state[j + 1] - state[j]
        out[j] = scaled[j] * math.sin(delta)
        if j > 0:
            product = product * math.cos(previous)
            out[j] = out[j] * product
        previous = delta


@_jit
def _advance(state, turn, change, fraction, out):
    """jackknife._headings_step's advance: the truck heading by fraction·turn, the others by fraction·change."""
    out[0] = state[0] + fraction * turn
    for j in range(change.shape[0]):
        out[j + 1] = state[j + 1] + fraction * change[j]


@_jit
def jackknife_rollout(start, scaled, turn, bound, valid):
    """The loop of pj_core.behaviors.jackknife.predicted_jackknife_danger: (k, A) True where the RK4 steps of an
    action's braking rollout articulate a valid joint past its bound.

    start: (k, N+1) headings; scaled: (k, A, N) −ds / l_j; turn: (k, A, M) the truck's heading change per step;
    bound: (k, N) the joints' limits; valid: (k, N) bool. The reference's operations in its order, per action.
    """
    k_count, a_count, n_joints = scaled.shape
    m_steps = turn.shape[2]
    exceeded = np.zeros((k_count, a_count), dtype=np.bool_)
    state = np.empty(n_joints + 1)
    trial = np.empty(n_joints + 1)
    k1, k2, k3, k4 = np.empty(n_joints), np.empty(n_joints), np.empty(n_joints), np.empty(n_joints)
    for i in range(k_count):
        for a in range(a_count):
            state[:] = start[i]
            s = scaled[i, a]
            hit = False
            for n in range(m_steps):
                t = turn[i, a, n]
                _increments(state, s, k1)
                _advance(state, t, k1, 0.5, trial)
                _increments(trial, s, k2)
                _advance(state, t, k2, 0.5, trial)
                _increments(trial, s, k3)
                _advance(state, t, k3, 1.0, trial)
                _increments(trial, s, k4)
                state[0] = state[0] + 1.0 * t
                for j in range(n_joints):
                    state[j + 1] = state[j + 1] + 1.0 * ((k1[j] + 2 * (k2[j] + k3[j]) + k4[j]) / 6)
                for j in range(n_joints):
                    if valid[i, j] and abs(state[j + 1] - state[j]) > bound[i, j]:
                        hit = True
            exceeded[i, a] = hit
    return exceeded


# -- the command shaper ------------------------------------------------------------------------------
@_jit
def ramp_commands(v_ref, phi_ref, dt, steps, top_speed, phi_max, acceleration, deceleration, steering_rate,
                  steering_acceleration, speed, phi, phi_rate, out_speed, out_phi):
    """`steps` calls of pj_core.actuation.CommandShaper.step for (H,) references held, per vehicle.

    Limits and phi_max are (H,); speed, phi, phi_rate (H,) the shaper's state, advanced in place; out_speed,
    out_phi (steps, H) take v_cmd and φ_cmd after each step. np.clip(x, lo, hi) is min(max(x, lo), hi).
    """
    for i in range(speed.shape[0]):  # every (H,) array has the fleet's length (CommandShaper.ramp checks)
        v_target = min(max(v_ref[i], 0.0), top_speed[i])
        phi_target = min(max(phi_ref[i], -phi_max[i]), phi_max[i])
        v, angle, rate_now = speed[i], phi[i], phi_rate[i]
        up, down = acceleration[i] * dt, -deceleration[i] * dt
        max_dphi = steering_rate[i] * dt
        limited = math.isfinite(steering_acceleration[i])
        max_drate = steering_acceleration[i] * dt if limited else 1.0
        for k in range(steps):
            v = v + min(max(v_target - v, down), up)
            error = phi_target - angle
            dphi = min(max(error, -max_dphi), max_dphi)
            rate = dphi / dt
            if limited:
                brake = max_drate * (math.sqrt(0.25 + 2 * abs(error) / (max_drate * dt)) - 0.5)
                wanted = math.copysign(min(min(abs(error) / dt, steering_rate[i]), brake), error)
                rate = rate_now + min(max(wanted - rate_now, -max_drate), max_drate)
                dphi = rate * dt
            rate_now = rate
            angle = angle + dphi
            out_speed[k, i], out_phi[k, i] = v, angle
        speed[i], phi[i], phi_rate[i] = v, angle, rate_now
