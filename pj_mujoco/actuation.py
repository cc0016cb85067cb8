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

import math
from dataclasses import dataclass, field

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


def ramp(current: float, target: float, max_step: float) -> float:
    """Move `current` toward `target` by at most `max_step` (>= 0)."""
    return current + min(max(target - current, -max_step), max_step)


@dataclass
class CommandShaper:
    """Rate limits between the controller and the actuators; call `step` every physics step.

    speed     v_cmd   [m/s]    commanded speed, moves toward v_ref by at most a_max·dt
    phi       φ_cmd   [rad]    commanded steering, moves toward φ_ref at |φ̇| ≤ steering_rate
    phi_rate  φ̇_cmd   [rad/s]  changes by at most steering_acceleration·dt per step (when finite)
    """

    limits: ActuatorLimits
    phi_max: float
    speed: float = 0.0
    phi: float = 0.0
    phi_rate: float = field(default=0.0)

    def step(self, v_ref: float, phi_ref: float, dt: float) -> tuple[float, float]:
        """Advance the commands by dt [s] toward (v_ref, φ_ref); returns (v_cmd, φ_cmd).

        v_ref is clipped to [0, top_speed] and φ_ref to [−φ_max, φ_max] (the actuators' ranges).
        """
        lim = self.limits
        v_ref = min(max(v_ref, 0.0), lim.top_speed)
        phi_ref = min(max(phi_ref, -self.phi_max), self.phi_max)
        self.speed = ramp(self.speed, v_ref, lim.acceleration * dt)
        error = phi_ref - self.phi
        # The largest rate that still stops at the target: |error|/dt (reach it this step), the rate
        # limit, and the rate from which braking at the steering acceleration stops on target, when it is limited.
        accel = lim.steering_acceleration
        # Braking at accel from rate n·accel·dt covers accel·dt²·n(n+1)/2 (rate updated before φ):
        # the largest n that still stops within |error|.
        step = accel * dt
        brake = step * (math.sqrt(0.25 + 2 * abs(error) / (step * dt)) - 0.5) if math.isfinite(accel) else math.inf
        wanted = min(abs(error) / dt, lim.steering_rate, brake)
        wanted = math.copysign(wanted, error)
        self.phi_rate = ramp(self.phi_rate, wanted, accel * dt)
        self.phi += self.phi_rate * dt
        return self.speed, self.phi
