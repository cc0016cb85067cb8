"""The actuator model between the controller's (v, φ) and the vehicle's actual speed and steering.

The kinematic twin executes (v, φ) at once. A physical tractor cannot. Two stages, each stepped at the
physics timestep:

    shaping   `CommandShaper`  the command moves toward the reference by at most a_max·dt (speed) and
                               (steering rate)·dt (steering), optionally under a steering acceleration limit
    servo     `ServoLag`       the actual value follows the command as a first-order lag with dead time
                               and static gain, ẏ(t) = (K·u(t − T) − y(t)) / τ, discretised exactly for u
                               held over a step: y ← y + (1 − e^(−dt/τ))·(K·u(t − T) − y)

The physics scene (`pj_mujoco.sim.scene`) uses only the shaper: there MuJoCo's servos are the lag. The
actuated twin (`pj_core.actuated_twin`) uses both, with the lags identified from the MJCF model
(`pj_mujoco.identify.actuators`).

Symbols:
    v_ref, φ_ref   the controller's decision [m/s], [rad]
    v_cmd, φ_cmd   the shaped command written to the servos [m/s], [rad]
    v, φ           the actual rear-axle speed and bicycle steering angle [m/s], [rad]
    τ_v, τ_φ       servo time constants [s];  T_v, T_φ  servo dead times [s];  K_v, K_φ  static gains [-]
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from pj_core import kernel_seam
from pj_core.checks import is_finite_number, is_integer_like, require


@dataclass(frozen=True)
class ActuatorModel:
    """One vehicle's actuators as the actuated twin sees them. The defaults are instant actuators (the ideal
    twin); a physical vehicle's values come from `pj_mujoco.model.identified.actuator_model(preset_name)`.

    top_speed              v_max  [m/s]     largest speed command (inf = none)
    acceleration           a_max  [m/s²]    speed ramp of the command shaper (inf = none)
    deceleration           a_b    [m/s²]    its downward ramp, what the brakes are asked for (None = a_max,
                                            the paper's symmetric ramp; inf = none)
    steering_rate          -      [rad/s]   largest rate of the commanded steering angle φ_cmd (inf = none)
    steering_acceleration  -      [rad/s²]  largest rate of change of that rate (inf = none)
    speed_lag              τ_v    [s]       time constant of the speed servo (0 = none)
    steering_lag           τ_φ    [s]       time constant of the steering servo (0 = none)
    speed_delay            T_v    [s]       dead time of the speed servo (0 = none)
    steering_delay         T_φ    [s]       dead time of the steering servo (0 = none)
    speed_gain             K_v    [-]       steady-state actual / commanded speed (1 = exact; the drive
                                            servo loses a little to rolling resistance)
    steering_gain          K_φ    [-]       steady-state actual / commanded steering angle (1 = exact)
    drive_acceleration     -      [m/s²]    fastest rise of the actual speed: the drive force over the train's
                                            effective mass (inf = none); binds where the ramp asks for more
    brake_deceleration     -      [m/s²]    fastest fall of the actual speed: the service brakes (inf = none)

    The shaper reads the first four fields by name, as it reads pj_mujoco's `ActuatorLimits`.
    """

    top_speed: float = math.inf
    acceleration: float = math.inf
    deceleration: float | None = None
    steering_rate: float = math.inf
    steering_acceleration: float = math.inf
    speed_lag: float = 0.0
    steering_lag: float = 0.0
    speed_delay: float = 0.0
    steering_delay: float = 0.0
    speed_gain: float = 1.0
    steering_gain: float = 1.0
    drive_acceleration: float = math.inf
    brake_deceleration: float = math.inf

    def __post_init__(self) -> None:
        for name in ("top_speed", "acceleration", "steering_rate", "steering_acceleration", "drive_acceleration",
                     "brake_deceleration"):
            value = getattr(self, name)
            require(isinstance(value, int | float) and not isinstance(value, bool) and value > 0,
                    "ActuatorModel", name, value, "a number > 0 (inf = no limit)")
        require(self.deceleration is None or (isinstance(self.deceleration, int | float) and self.deceleration > 0),
                "ActuatorModel", "deceleration", self.deceleration, "a number > 0 (inf = no limit) or None")
        for name in ("speed_lag", "steering_lag", "speed_delay", "steering_delay"):
            value = getattr(self, name)
            require(is_finite_number(value) and value >= 0, "ActuatorModel", name, value, "a finite number >= 0 s")
        for name in ("speed_gain", "steering_gain"):
            value = getattr(self, name)
            require(is_finite_number(value) and value > 0, "ActuatorModel", name, value, "a finite number > 0")

    @classmethod
    def of(cls, limits, **lags: float) -> ActuatorModel:
        """The model with `limits`' four shaper limits (any object with those attributes) and the given servo
        fields (lags, delays, gains)."""
        return cls(top_speed=limits.top_speed, acceleration=limits.acceleration,
                   deceleration=getattr(limits, "deceleration", None), steering_rate=limits.steering_rate,
                   steering_acceleration=limits.steering_acceleration, **lags)


class CommandShaper:
    """Rate limits between the controller and the servos, for one vehicle or a whole fleet.

    limits: one object with `top_speed`, `acceleration`, `steering_rate`, `steering_acceleration` and
    optionally `deceleration` (None or absent: the acceleration limit, both ways) (an
    `ActuatorModel` or pj_mujoco's `ActuatorLimits`; the state below is then scalar) or a sequence of
    them, one per vehicle (arrays of shape (H,); the physics scene shapes its whole fleet with one call).
    phi_max [rad] clips φ_ref (scalar or per vehicle). acceleration, deceleration, steering_rate: when
    given, they replace the limits' own values for every vehicle (`PhysicsParams`, `pj compare --acceleration`; an
    acceleration override also sets the downward ramp of a vehicle without a deceleration of its own).
    Call `step` every physics step.

    speed     v_cmd   [m/s]    commanded speed, moves toward v_ref by at most a_max·dt up, a_b·dt down
    phi       φ_cmd   [rad]    commanded steering, moves toward φ_ref at |φ̇| ≤ steering_rate
    phi_rate  φ̇_cmd   [rad/s]  changes by at most steering_acceleration·dt per step (where finite)
    """

    def __init__(self, limits, phi_max, *, acceleration: float | None = None, deceleration: float | None = None,
                 steering_rate: float | None = None):
        fleet = not hasattr(limits, "top_speed")
        each = list(limits) if fleet else [limits]

        def per_vehicle(values):
            values = np.asarray(values, dtype=float)
            return values if fleet else values[0]

        self.top_speed = per_vehicle([lim.top_speed for lim in each])
        ups = [lim.acceleration if acceleration is None else acceleration for lim in each]
        downs = [getattr(lim, "deceleration", None) for lim in each]
        self.acceleration = per_vehicle(ups)
        self.deceleration = per_vehicle([deceleration if deceleration is not None else up if down is None else down
                                         for up, down in zip(ups, downs, strict=True)])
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
        self.speed = self.speed + np.clip(v_ref - self.speed, -self.deceleration * dt, self.acceleration * dt)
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

    def ramp(self, v_ref, phi_ref, dt: float, steps: int) -> tuple[np.ndarray, np.ndarray]:
        """`steps` calls of `step` with (v_ref [m/s], φ_ref [rad]) held, dt [s] each, for a fleet shaper: (steps, H)
        v_cmd [m/s] and φ_cmd [rad], one row per physics step (the split physics model's control sequence of one
        control step). v_ref and φ_ref: scalars or (H,).

        The compiled kernel where installed (`pj_core.kernel_seam`, `ramp_commands`), the same arithmetic.
        """
        if np.ndim(self.speed) != 1:
            raise ValueError("CommandShaper.ramp needs a fleet shaper (limits given as a sequence, one per vehicle); "
                             f"got one for a single vehicle ({self.speed!r})")
        n = len(self.speed)
        if not is_integer_like(steps) or steps < 1:
            raise ValueError(f"CommandShaper.ramp steps must be an integer >= 1; got {steps!r}")
        references = {"v_ref": v_ref, "phi_ref": phi_ref}
        for name, value in references.items():
            if np.ndim(value) > 1 or np.size(value) not in (1, n):
                raise ValueError(f"CommandShaper.ramp {name} must be a scalar or ({n},), one per vehicle; "
                                 f"got shape {np.shape(value)}")
        v_ref, phi_ref = (np.ascontiguousarray(np.broadcast_to(np.asarray(r, dtype=float), (n,)))
                          for r in references.values())
        kernels = kernel_seam.kernels()
        if kernels is None:
            shaped = [self.step(v_ref, phi_ref, dt) for _ in range(steps)]
            return np.array([s[0] for s in shaped]), np.array([s[1] for s in shaped])
        speeds, steerings = np.empty((steps, n)), np.empty((steps, n))
        # fresh arrays, advanced in place (a caller may hold the ones `step` returned)
        self.speed, self.phi, self.phi_rate = (np.array(a, dtype=float) for a in (self.speed, self.phi, self.phi_rate))
        kernels.ramp_commands(v_ref, phi_ref, float(dt), int(steps), self.top_speed,
                              np.broadcast_to(self.phi_max, (n,)), self.acceleration, self.deceleration,
                              self.steering_rate, self.steering_acceleration, self.speed, self.phi, self.phi_rate,
                              speeds, steerings)
        return speeds, steerings


def delay_steps(delay, dt: float) -> np.ndarray:
    """Dead times [s] as whole steps of dt [s]: round(T/dt), the resolution the servo model runs at."""
    return np.rint(np.asarray(delay, dtype=float) / dt).astype(int)


class ServoLag:
    """First-order lag with dead time and static gain, per vehicle: ẏ(t) = (K·u(t − T) − y(t)) / τ, every dt.

    lag τ [s], delay T [s], gain K [-]: scalars or (H,); y starts at `initial` (0: at rest, wheels
    straight) and the delay line holds `initial` too. Each `step(u)` takes the command held over the next
    dt and returns y at its end, exactly: y ← y + (1 − e^(−dt/τ))·(K·u(t − T) − y); τ = 0 gives
    y = K·u(t − T). T is rounded to whole steps of dt (`delay_steps`).
    """

    def __init__(self, lag, delay, dt: float, initial=0.0, gain=1.0):
        lag = np.asarray(lag, dtype=float)
        shape = np.broadcast_shapes(lag.shape, np.shape(delay), np.shape(initial), np.shape(gain))
        self.static_gain = np.broadcast_to(np.asarray(gain, dtype=float), shape)
        # α = 1 − e^(−dt/τ), the fraction of the gap closed per step (1 where τ = 0).
        self.alpha = np.broadcast_to(np.where(lag > 0, -np.expm1(-dt / np.where(lag > 0, lag, 1.0)), 1.0), shape)
        self.steps = np.broadcast_to(delay_steps(delay, dt), shape)
        self.value = np.broadcast_to(np.asarray(initial, dtype=float), shape).copy()
        self._line = np.repeat(self.value[None], int(self.steps.max(initial=0)) + 1, axis=0)
        self._head = 0
        self._columns = np.indices(shape)

    def step(self, command):
        """Advance by dt with `command` (scalar or (H,)) held; returns the actual value y at the end."""
        depth = len(self._line)
        self._head = (self._head + 1) % depth
        self._line[self._head] = command
        delayed = self.static_gain * self._line[((self._head - self.steps) % depth, *self._columns)]
        self.value = np.where(self.alpha == 1.0, delayed, self.value + self.alpha * (delayed - self.value))
        return self.value[()] if self.value.ndim == 0 else self.value
