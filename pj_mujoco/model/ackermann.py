"""From the bicycle-model steering angle φ to the tractor's two knuckles: the Ackermann split and back.

The rate limits between the controller and the actuators (`CommandShaper`) are not MuJoCo's: they live in
`pj_core.actuation`, shared by the physics scene and the actuated twin. What is left here belongs to the
MJCF model: `ackermann_angles` splits φ into the two knuckle angles, `bicycle_angle` reads φ back from
them, `max_ackermann_rate_ratio` sizes the knuckle servos' rate limit.

Symbols:
    φ              phi           bicycle-model steering angle [rad], + = left
    δ_L, δ_R       left, right   knuckle angles of the left and right front wheel [rad]
    l0, t          wheelbase, track  [m]
"""

from __future__ import annotations

import numpy as np


def ackermann_angles(phi, *, wheelbase: float, track: float):
    """(δ_L, δ_R): knuckle angles that put both front wheels on circles about the rear-axle centre of turn.

    With R = l0 / tan φ (signed, + = left): δ_L = atan(l0 / (R − t/2)), δ_R = atan(l0 / (R + t/2)),
    written as δ = atan(l0·tan φ / (l0 ∓ (t/2)·tan φ)) so that φ = 0 is regular. Broadcasts over phi.
    Needs |tan φ| < 2·l0/t (the inner wheel below 90°), which TractorSpec checks for its range.
    """
    tan_phi = np.tan(phi)
    half = 0.5 * track
    left = np.arctan(wheelbase * tan_phi / (wheelbase - half * tan_phi))
    right = np.arctan(wheelbase * tan_phi / (wheelbase + half * tan_phi))
    return left, right


def bicycle_angle(left, right):
    """φ from the two knuckle angles: cot φ = (cot δ_L + cot δ_R) / 2 (the inverse of `ackermann_angles`).

    Written as tan φ = 2 sin δ_L sin δ_R / sin(δ_L + δ_R); near φ = 0 the mean of the two is used.
    """
    left, right = np.asarray(left, dtype=float), np.asarray(right, dtype=float)
    denominator = np.sin(left + right)
    small = np.abs(denominator) < 1e-9
    safe = np.where(small, 1.0, denominator)
    return np.where(small, 0.5 * (left + right), np.arctan(2 * np.sin(left) * np.sin(right) / safe))


def max_ackermann_rate_ratio(steering_range: float, *, wheelbase: float, track: float) -> float:
    """max over |φ| ≤ φ_max of |dδ_inner/dφ|: how much faster the inner knuckle turns than φ.

    The knuckle servos' own rate limit (slewmax) is the steering rate times this ratio, so that it never
    cuts into a φ ramp that respects the steering rate.
    """
    phi = np.linspace(0.0, steering_range, 2001)
    left, _ = ackermann_angles(phi, wheelbase=wheelbase, track=track)
    return float(np.max(np.gradient(left, phi)))
