"""From the controller's (v, φ) to the tractor's actuator commands: limits and Ackermann split.

The kinematic twin executes (v, φ) at once. The physical tractor cannot: `CommandShaper` moves the
commanded speed toward the reference by at most a_max·Δt per step and the commanded bicycle steering
angle by at most (steering rate)·Δt, optionally with a steering acceleration limit (SPEC 9: a
controller-side ramp is exact). `ackermann_angles` splits φ into the two knuckle angles.

Symbols:
    φ              phi           bicycle-model steering angle [rad], + = left
    δ_L, δ_R       left, right   knuckle angles of the left and right front wheel [rad]
    l0, t          wheelbase, track  [m]
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from pj_mujoco.vehicle_spec import ActuatorLimits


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


class CommandShaper:
    """Rate limits between the controller and the actuators, for one vehicle or a whole fleet.

    limits: one `ActuatorLimits` (the state below is then scalar) or a sequence of them, one per
    vehicle (arrays of shape (H,); the physics scene shapes its whole fleet with one call). phi_max
    [rad] clips φ_ref (scalar or per vehicle). acceleration, steering_rate: when given, they replace the
    limits' own values for every vehicle (the `pj sweep` overrides). Call `step` every physics step.

    speed     v_cmd   [m/s]    commanded speed, moves toward v_ref by at most a_max·dt (exact, SPEC 9)
    phi       φ_cmd   [rad]    commanded steering, moves toward φ_ref at |φ̇| ≤ steering_rate
    phi_rate  φ̇_cmd   [rad/s]  changes by at most steering_acceleration·dt per step (where finite)
    """

    def __init__(self, limits: ActuatorLimits | Sequence[ActuatorLimits], phi_max, *,
                 acceleration: float | None = None, steering_rate: float | None = None):
        fleet = not isinstance(limits, ActuatorLimits)
        each = list(limits) if fleet else [limits]

        def per_vehicle(values):
            values = np.asarray(values, dtype=float)
            return values if fleet else values[0]

        self.top_speed = per_vehicle([lim.top_speed for lim in each])
        self.acceleration = per_vehicle([lim.acceleration if acceleration is None else acceleration for lim in each])
        self.steering_rate = per_vehicle([lim.steering_rate if steering_rate is None else steering_rate
                                          for lim in each])
        self.steering_acceleration = per_vehicle([lim.steering_acceleration for lim in each])
        self.phi_max = np.asarray(phi_max, dtype=float)[()]
        zero = per_vehicle(np.zeros(len(each)))
        self.speed, self.phi, self.phi_rate = zero, zero.copy(), zero.copy()

    def step(self, v_ref, phi_ref, dt: float):
        """Advance the commands by dt [s] toward (v_ref, φ_ref); returns (v_cmd, φ_cmd).

        v_ref is clipped to [0, top_speed] and φ_ref to [−φ_max, φ_max] (the actuators' ranges).
        """
        v_ref = np.clip(v_ref, 0.0, self.top_speed)
        phi_ref = np.clip(phi_ref, -self.phi_max, self.phi_max)
        dv = self.acceleration * dt
        self.speed = self.speed + np.clip(v_ref - self.speed, -dv, dv)
        error = phi_ref - self.phi
        # No steering-acceleration limit: φ moves by the error, at most steering_rate·dt.
        max_dphi = self.steering_rate * dt
        dphi = np.clip(error, -max_dphi, max_dphi)
        rate = dphi / dt
        limited = np.isfinite(self.steering_acceleration)
        if np.any(limited):
            # The largest rate that still stops on target: |error|/dt (reach it this step), the rate limit,
            # and the rate from which braking at the steering acceleration stops within |error|. Braking
            # at a from rate n·a·dt covers a·dt²·n(n+1)/2 (rate updated before φ): the largest such n.
            max_drate = np.where(limited, self.steering_acceleration * dt, 1.0)
            brake = max_drate * (np.sqrt(0.25 + 2 * np.abs(error) / (max_drate * dt)) - 0.5)
            wanted = np.copysign(np.minimum(np.minimum(np.abs(error) / dt, self.steering_rate), brake), error)
            ramped = self.phi_rate + np.clip(wanted - self.phi_rate, -max_drate, max_drate)
            rate = np.where(limited, ramped, rate)[()]
            dphi = np.where(limited, ramped * dt, dphi)[()]
        self.phi_rate = rate
        self.phi = self.phi + dphi
        return self.speed, self.phi
