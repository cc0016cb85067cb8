"""HAV kinematics, paper eq. 1-2, integrated for one control step with the inputs held.

    ẋ1 = v0 cos Θ0,  ẏ1 = v0 sin Θ0,  Θ̇0 = v0 / l0 · tan φ                          (eq. 1)
    Θ̇j = −(v_{j−1} / lj) · sin(Θj − Θ_{j−1}),  vj = v_{j−1} · cos(Θj − Θ_{j−1})       (eq. 2)

Truck: with (v0, φ) held the rear axle drives an exact circular arc of curvature κ = tan φ / l0.

Trailers: eq. 2 is integrated with classic RK4 over the headings, vectorized over the trailers (the
towing speed of trailer j is v0 · Π_{k<j} cos δ_k, a cumulative product), with the truck's heading rate
v0 κ constant over the step. One RK4 step per 0.05 s control step agrees with a 0.1 ms RK4 reference to
about 1e-7 rad at 4 m/s for 2 m trailers articulated by 1 rad, where plain Euler is off by 5e-3 rad
(tests/test_kinematics.py). Every operation broadcasts over leading axes, so the behaviors roll
out all actions of all HAVs in one call.
"""

from __future__ import annotations

import numpy as np

DEFAULT_SUBSTEPS = 1
"""RK4 sub-steps per control step for the trailer headings."""


def _sinc_half(angle):
    """sin(angle/2) / (angle/2), safe at 0 (numpy's sinc is sin(πx)/(πx))."""
    return np.sinc(angle / (2 * np.pi))


def truck_arc(rear_axle, heading, curvature, distance):
    """Rear-axle pose after driving `distance` along an arc of constant `curvature` (exact).

    rear_axle: (..., 2) [m]; heading Θ0: (...) [rad]; curvature κ = tan φ / l0: (...) [1/m];
    distance s: (...) [m]. All broadcast. returns (position (..., 2), heading (...)).
    """
    turn = curvature * distance
    chord = distance * _sinc_half(turn)
    mid = heading + turn / 2
    position = np.asarray(rear_axle) + np.stack([chord * np.cos(mid), chord * np.sin(mid)], axis=-1)
    return position, heading + turn


def arc_samples(rear_axle, heading, curvature, distances):
    """Rear-axle positions along the arc at each of `distances` [m] (a 1-D array).

    rear_axle: (..., 2); heading, curvature: (...). returns (..., K, 2) for K distances.
    """
    distances = np.asarray(distances, dtype=float)
    position, _ = truck_arc(
        np.asarray(rear_axle)[..., None, :], np.asarray(heading)[..., None], np.asarray(curvature)[..., None],
        distances,
    )
    return position


def step(rear_axle, headings, lengths, speed, steering, dt, substeps: int = DEFAULT_SUBSTEPS):
    """Advance HAV states by dt with speed v0 ≥ 0 and steering φ held (eq. 1-2).

    rear_axle: (..., 2) truck rear axle [m]; headings: (..., N+1) Θ0..ΘN [rad];
    lengths: (..., N+1) or (N+1,) wheelbases l0..lN [m]; speed v0, steering φ: (...); dt [s].
    Padded trailer slots may hold any positive length: they are integrated but never read back.
    returns (rear_axle (..., 2), headings (..., N+1)); inputs are not modified.
    """
    headings = np.asarray(headings, dtype=float)
    lengths = np.asarray(lengths, dtype=float)
    speed, steering = np.asarray(speed, dtype=float), np.asarray(steering, dtype=float)
    curvature = np.tan(steering) / lengths[..., 0]
    rear_axle, _ = truck_arc(rear_axle, headings[..., 0], curvature, speed * dt)
    truck_rate = (speed * curvature)[..., None]
    speed = speed[..., None]
    inverse_lengths = 1.0 / lengths[..., 1:]
    h = dt / substeps
    for _ in range(substeps):
        k1 = _trailer_rates(headings, speed, inverse_lengths)
        k2 = _trailer_rates(_advance(headings, truck_rate, k1, h / 2), speed, inverse_lengths)
        k3 = _trailer_rates(_advance(headings, truck_rate, k2, h / 2), speed, inverse_lengths)
        k4 = _trailer_rates(_advance(headings, truck_rate, k3, h), speed, inverse_lengths)
        headings = _advance(headings, truck_rate, k1 + 2 * (k2 + k3) + k4, h / 6, truck_scale=6)
    return rear_axle, headings


def _advance(headings, truck_rate, trailer_rates, h, truck_scale=1):
    """headings + h·(Θ̇0, Θ̇1..Θ̇N); the truck's rate is constant over the step."""
    rates = np.concatenate([truck_scale * truck_rate, trailer_rates], axis=-1)
    return headings + h * rates


def _trailer_rates(headings, speed, inverse_lengths):
    """Θ̇1..Θ̇N of eq. 2, vectorized over the trailers: v_{j−1} = v0 · Π_{k<j} cos δ_k."""
    delta = headings[..., 1:] - headings[..., :-1]
    cos_delta = np.cos(delta)
    towing_speed = speed * np.cumprod(cos_delta, axis=-1)  # v_1..v_N
    towing_speed = np.concatenate([speed, towing_speed[..., :-1]], axis=-1)  # v_0..v_{N-1}
    return -towing_speed * inverse_lengths * np.sin(delta)


def derivatives(headings, lengths, speed, steering):
    """Right-hand side of eq. 1-2 for the headings: (Θ̇0..Θ̇N) and the segment speeds (v0..vN).

    A direct transcription of the paper, used by the reference integrator in the tests.
    headings: (..., N+1); lengths: (..., N+1); speed, steering: (...).
    """
    headings = np.asarray(headings, dtype=float)
    lengths = np.asarray(lengths, dtype=float)
    rates = np.empty_like(headings)
    speeds = np.empty_like(headings)
    speeds[..., 0] = speed
    rates[..., 0] = speed / lengths[..., 0] * np.tan(steering)
    for j in range(1, headings.shape[-1]):
        delta = headings[..., j] - headings[..., j - 1]
        rates[..., j] = -speeds[..., j - 1] / lengths[..., j] * np.sin(delta)
        speeds[..., j] = speeds[..., j - 1] * np.cos(delta)
    return rates, speeds
