"""The servo lags of a generated vehicle, identified from its MuJoCo step responses (for the actuated twin).

The actuated twin (`pj_core.actuated_twin`) drives the kinematic model through `pj_core.actuation`: the
scene's command shaper, then a first-order lag with dead time per servo. The shaper's limits are the
vehicle preset's `ActuatorLimits`; the lags are measured here on the model the physics scene builds:

    experiment  one vehicle (`mjcf.vehicle_spec_model`), parked `SETTLE` s so that the wheels sit in their
                soft contacts, then driven through the same `CommandShaper` and `state.write_command` as the
                scene, every physics step:
                speed     straight, v_ref 0 → 3 m/s at t = 0 and 3 → 1 m/s at t = 6 s, for 10 s
                steering  v_ref = 2 m/s from t = 0; φ_ref 0 → +25° at t = 3 s, → −15° at 6 s, → 0 at 8 s,
                          for 10 s (steering a rolling vehicle, as the controller does)
    measured    after each mj_step, `state.read_state(...)`: the rear-axle speed v and the steering φ read
                back from the two knuckle angles
    fit         for each servo, the time constant τ, the dead time T (a whole number of timesteps,
                0 … `MAX_DELAY_STEPS`) and the static gain K of y ← y + (1 − e^(−dt/τ))·(K·u(t − T) − y)
                fed with the shaped command u, least squares against the measurement: for each T, τ by a
                bounded scalar search with K solved in closed form (y is linear in K); the (T, τ, K) with
                the smallest sum of squares

Measured at 10 ms (`pj identify`): the drive servo has τ_v ≈ 0.14-0.16 s, a dead time of 20-30 ms and a
gain of 0.995 (the speed servo is proportional, and the wheels' damping and rolling losses keep the
vehicle 0.5 % below its command: 0.4 m after 70 m of driving); without the gain the fit gives
τ_v ≈ 0.17-0.18 s and a 30 times larger residual. The steering servo has τ_φ ≈ 0.07 s after 30 ms, gain 1.

The identified values of the shipped presets are stored in `data/identified_actuators.json` (written by
`pj identify --vehicles NAMES --write FILE`); `actuator_model(preset_name)` reads them, and
tests/test_identify.py checks that they are still what the model gives.
"""

from __future__ import annotations

import json
import math
from dataclasses import asdict, dataclass
from pathlib import Path

import mujoco
import numpy as np
from scipy.optimize import minimize_scalar
from scipy.signal import lfilter

from pj_core.actuation import ActuatorModel, CommandShaper, ServoLag
from pj_mujoco.model import mjcf
from pj_mujoco.model.identified import Identification
from pj_mujoco.model.vehicle_spec import preset
from pj_mujoco.params import PhysicsParams
from pj_mujoco.sim import state

SETTLE = 0.5
"""Seconds parked before the experiment (the wheels sink a fraction of a mm into their soft contacts)."""

DURATION = 10.0
"""Seconds of each experiment: both settle within 1 s of their last step (τ < 0.2 s, ramps < 3 s)."""

MAX_DELAY_STEPS = 10
"""Largest dead time the fit tries [timesteps]: 0.1 s at 10 ms, beyond what either servo shows."""

TAU_BOUNDS = (1e-4, 2.0)
"""Search interval of a time constant [s]."""


def _speed_reference(t: float) -> tuple[float, float]:
    return (3.0 if t < 6.0 else 1.0), 0.0


def _steering_reference(t: float) -> tuple[float, float]:
    phi = 0.0 if t < 3.0 or t >= 8.0 else math.radians(25.0) if t < 6.0 else math.radians(-15.0)
    return 2.0, phi


EXPERIMENTS = {"speed": _speed_reference, "steering": _steering_reference}
"""(v_ref, φ_ref) of each experiment against time since its start [s]."""


@dataclass(frozen=True)
class StepResponse:
    """One experiment, sampled after every physics step.

    time (K,) [s]; command (K, 2): the shaped (v_cmd, φ_cmd) written before the step;
    measured (K, 2): (v, φ) read after it [m/s], [rad]
    """

    time: np.ndarray
    command: np.ndarray
    measured: np.ndarray


def step_response(preset_name: str, experiment: str, timestep: float = PhysicsParams.timestep) -> StepResponse:
    """Run one experiment (`EXPERIMENTS`: "speed" or "steering") on one vehicle of the preset."""
    if experiment not in EXPERIMENTS:
        raise ValueError(f"unknown experiment {experiment!r}; known: {sorted(EXPERIMENTS)}")
    reference = EXPERIMENTS[experiment]
    spec = preset(preset_name)
    model = mjcf.vehicle_spec_model(spec, timestep=timestep).compile()
    data = mujoco.MjData(model)
    handles = state.vehicle_handles(model, 0)
    # The servos' lags, where the drive alone follows the ramp: down at a_max as up (the brakes are off here;
    # braking is identified on its own, pj_mujoco.identify.braking).
    shaper = CommandShaper(spec.actuators, spec.tractor.steering_range, deceleration=spec.actuators.acceleration)
    mujoco.mj_forward(model, data)
    while data.time < SETTLE - timestep / 2:
        mujoco.mj_step(model, data)
    start, times, commands, measured = data.time, [], [], []
    for _ in range(round(DURATION / timestep)):
        command = shaper.step(*reference(data.time - start), timestep)
        state.write_command(data, handles, *command)
        mujoco.mj_step(model, data)
        observed = state.read_state(model, data, handles)
        times.append(data.time - start)
        commands.append(command)
        measured.append((observed.speed, observed.steering))
    return StepResponse(np.array(times), np.array(commands, dtype=float), np.array(measured))


def _lag_response(command: np.ndarray, tau: float, delay: int, dt: float) -> np.ndarray:
    """y of the unit-gain lag from rest, fed with `command` delayed by `delay` steps (what `ServoLag` computes)."""
    delayed = np.r_[np.zeros(delay), command[:len(command) - delay]]
    alpha = -math.expm1(-dt / tau)
    return lfilter([alpha], [1.0, alpha - 1.0], delayed)


def _best_gain(response: np.ndarray, measured: np.ndarray) -> float:
    """K minimising ‖K·response − measured‖²."""
    return float(response @ measured / (response @ response))


@dataclass(frozen=True)
class ServoFit:
    """One servo's identified lag: lag τ [s], delay T [s], gain K [-], rms: the model's rms error."""

    lag: float
    delay: float
    gain: float
    rms: float


def fit_lag(command, measured, dt: float) -> ServoFit:
    """The first-order lag with dead time and static gain that best maps command to measured.

    command, measured: (K,) sampled every dt [s], from rest (y = 0 before the first sample).
    """
    command, measured = np.asarray(command, dtype=float), np.asarray(measured, dtype=float)

    def residual(tau: float, delay: int) -> float:
        response = _lag_response(command, tau, delay, dt)
        return float(np.sum((_best_gain(response, measured) * response - measured) ** 2))

    best = None
    for delay in range(MAX_DELAY_STEPS + 1):
        fit = minimize_scalar(residual, bounds=TAU_BOUNDS, args=(delay,), method="bounded", options={"xatol": 1e-7})
        if best is None or fit.fun < best[2]:
            best = (float(fit.x), delay, float(fit.fun))
    tau, delay, _ = best
    gain = _best_gain(_lag_response(command, tau, delay, dt), measured)
    # The reported error is that of pj_core's own ServoLag, the model the actuated twin runs.
    servo = ServoLag(tau, delay * dt, dt, gain=gain)
    modelled = np.array([servo.step(u) for u in command])
    return ServoFit(lag=tau, delay=delay * dt, gain=gain, rms=float(np.sqrt(np.mean((modelled - measured) ** 2))))


def drive_acceleration(preset_name: str, timestep: float = PhysicsParams.timestep) -> float:
    """Mean rise [m/s²] of the rear-axle speed from 20 % to 80 % of top speed after a raw step to top speed:
    the drive force (not the ramp) over the train's effective mass, wheel spin inertia included."""
    spec = preset(preset_name)
    model = mjcf.vehicle_spec_model(spec, timestep=timestep).compile()
    data = mujoco.MjData(model)
    handles = state.vehicle_handles(model, 0)
    mujoco.mj_forward(model, data)
    while data.time < SETTLE - timestep / 2:
        mujoco.mj_step(model, data)
    top, times, speeds = spec.actuators.top_speed, [], []
    while data.time < SETTLE + 4 * top / spec.actuators.acceleration:
        state.write_command(data, handles, top, 0.0)
        mujoco.mj_step(model, data)
        times.append(data.time)
        speeds.append(state.read_state(model, data, handles).speed)
    times, speeds = np.array(times), np.array(speeds)
    low, high = np.argmax(speeds >= 0.2 * top), np.argmax(speeds >= 0.8 * top)
    return float((speeds[high] - speeds[low]) / (times[high] - times[low]))


def identify(preset_name: str, timestep: float = PhysicsParams.timestep) -> Identification:
    """Run the experiments on the preset's vehicle and fit its two servos."""
    speed = step_response(preset_name, "speed", timestep)
    steering = step_response(preset_name, "steering", timestep)
    v = fit_lag(speed.command[:, 0], speed.measured[:, 0], timestep)
    phi = fit_lag(steering.command[:, 1], steering.measured[:, 1], timestep)
    return Identification(preset=preset_name, timestep=timestep, speed_lag=v.lag, speed_delay=v.delay,
                          steering_lag=phi.lag, steering_delay=phi.delay, speed_gain=v.gain, steering_gain=phi.gain,
                          speed_rms=v.rms, steering_rms=phi.rms,
                          drive_acceleration=drive_acceleration(preset_name, timestep))


def identify_actuators(preset_name: str, timestep: float = PhysicsParams.timestep) -> ActuatorModel:
    """The preset's `ActuatorModel`, its lags measured now (`identify`)."""
    return identify(preset_name, timestep).model()


def write_identifications(path: Path, identifications) -> None:
    """Write (or update) `path` with these identifications, keyed by preset name, other presets kept."""
    path = Path(path)
    entries = json.loads(path.read_text(encoding="utf-8"))["presets"] if path.is_file() else {}
    for item in identifications:
        values = asdict(item)
        entries[values.pop("preset")] = values
    document = {"about": "servo lags identified by pj_mujoco.identify.actuators (pj identify --vehicles NAMES "
                         "--write FILE)",
                "presets": dict(sorted(entries.items()))}
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(document, indent=2) + "\n", encoding="utf-8")


