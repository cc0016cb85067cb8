"""Open-loop physics of the generated baggage tractors: no controller, commands through the CommandShaper.

Each test states the physical reason for its tolerance. The measured numbers are printed (pytest -s) and
recorded in docs/results/physics_model.md.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import mujoco
import numpy as np
import pytest
from scipy.integrate import solve_ivp

from pj_core.actuation import CommandShaper
from pj_core.vehicle import articulation
from pj_mujoco.model import mjcf
from pj_mujoco.model.ackermann import max_ackermann_rate_ratio
from pj_mujoco.model.vehicle_spec import (
    VehicleSpec,
    hitch_offsets,
    kinematic_lengths,
    preset,
    steady_state_articulation,
)
from pj_mujoco.params import PhysicsParams
from pj_mujoco.sim import state

Command = float | Callable[[float], float]


@dataclass
class Trace:
    """Sampled every physics step, for vehicle 0 unless noted.

    time (T,); rear_axle (T, 2); headings (T, N+1); speed (T,); steering (T,); all_axles (T, V, N+2, 3)
    """

    time: np.ndarray
    rear_axle: np.ndarray
    headings: np.ndarray
    speed: np.ndarray
    steering: np.ndarray
    all_axles: np.ndarray
    warnings: dict[str, int]


def drive(spec: VehicleSpec, v_ref: Command, phi_ref: Command, duration: float, *,
          poses=((0.0, 0.0, 0.0),), timestep: float = PhysicsParams.timestep, shaped: bool = True,
          settle: float = 0.5) -> Trace:
    """Drive every vehicle of a fleet with the same open-loop (v_ref, φ_ref) for `duration` [s].

    settle: seconds parked with zero commands first, so that the wheels have sunk into their soft
    contacts (a fraction of a mm, but at t = 0 it shows as a spike in the measured acceleration); the
    trace's time then starts at 0 when the commands do.

    shaped: through `CommandShaper` (acceleration ramp, steering rate), as the physics scene does;
    False writes the references to the actuators directly (a raw step).
    """
    model = mjcf.fleet_spec(spec, list(poses), timestep=timestep).compile()
    data = mujoco.MjData(model)
    handles = state.fleet_handles(model)
    shapers = [CommandShaper(spec.actuators, spec.tractor.steering_range) for _ in handles]
    mujoco.mj_forward(model, data)
    while data.time < settle - timestep / 2:
        mujoco.mj_step(model, data)
    start = data.time
    columns: dict[str, list] = {k: [] for k in ("time", "rear_axle", "headings", "speed", "steering", "all_axles")}
    sites = [list(h.axle_sites) for h in handles]
    for _ in range(round(duration / timestep)):
        now = data.time - start
        v = v_ref(now) if callable(v_ref) else v_ref
        phi = phi_ref(now) if callable(phi_ref) else phi_ref
        for handle, shaper in zip(handles, shapers, strict=True):
            command = shaper.step(v, phi, timestep) if shaped else (v, phi)
            state.write_command(data, handle, *command)
        mujoco.mj_step(model, data)
        s = state.read_state(model, data, handles[0])
        columns["time"].append(data.time - start)
        columns["rear_axle"].append(s.rear_axle)
        columns["headings"].append(s.headings)
        columns["speed"].append(s.speed)
        columns["steering"].append(s.steering)
        columns["all_axles"].append(np.array([data.site_xpos[ids] for ids in sites]))
    warnings = {mujoco.mjtWarning(i).name: int(w.number) for i, w in enumerate(data.warning) if w.number}
    return Trace(**{k: np.array(v) for k, v in columns.items()}, warnings=warnings)


def fit_circle_radius(points: np.ndarray) -> float:
    """Least-squares circle through (K, 2) points: x² + y² = 2ax + 2by + c."""
    a = np.c_[2 * points, np.ones(len(points))]
    (cx, cy, c), *_ = np.linalg.lstsq(a, (points ** 2).sum(axis=1), rcond=None)
    return math.sqrt(c + cx * cx + cy * cy)


PHI_TURN = math.radians(12.0)
"""Steering for the steady-turn tests: R0 = 1.8 / tan 12° = 8.47 m, above R_min of the 4-cart HAV (5.8 m),
so every trailer has a steady state, and 0.11 g lateral at 3 m/s."""

TURN_TIME = 30.0
"""Seconds of turning: 90 m of travel, > 10 lengths of the 4-cart train, so the trailer transient
(decaying over about one trailer length of travel per segment) has died out."""

ANGLE_TOLERANCE = math.radians(0.1)
"""Steady-state articulation tolerance. The wheels creep sideways under the cornering force (soft
contacts, docs/physics_model.md); measured here the errors stay below 0.01°, and 0.1° is ten times that and still 900
times finer than the 90° jackknife limit the controller guards."""


# ------------------------------------------------------------------------------- reference model


def reference_headings(lengths, offsets, v: float, phi: float, duration: float) -> np.ndarray:
    """Θ0..ΘN after `duration` of (v, φ) from a straight start: eq. 1-2 generalised to off-axle hitches.

    Segment j−1 moves its axle at v_{j−1} along Θ_{j−1} and turns at ω_{j−1}; its hitch, a behind the
    axle, moves at v_{j−1}·e(Θ_{j−1}) − a·ω_{j−1}·e⊥(Θ_{j−1}). With δ = Θ_j − Θ_{j−1}:
        ω_j = (−v_{j−1} sin δ − a ω_{j−1} cos δ) / l_j,  v_j = v_{j−1} cos δ − a ω_{j−1} sin δ
    (a = 0 gives eq. 2). Integrated by scipy's DOP853 at rtol 1e-10: a reference, not a simulator.
    """
    lengths, offsets = np.asarray(lengths, float), np.asarray(offsets, float)

    def rate(_t, theta):
        out = np.empty_like(theta)
        speed, omega = v, v * math.tan(phi) / lengths[0]
        out[0] = omega
        for j in range(1, len(theta)):
            delta = theta[j] - theta[j - 1]
            a = offsets[j - 1]
            new_omega = (-speed * math.sin(delta) - a * omega * math.cos(delta)) / lengths[j]
            speed = speed * math.cos(delta) - a * omega * math.sin(delta)
            omega = new_omega
            out[j] = omega
        return out

    solution = solve_ivp(rate, (0.0, duration), np.zeros(len(lengths)), method="DOP853", rtol=1e-10, atol=1e-12)
    return solution.y[:, -1]


@pytest.mark.parametrize("offset", [0.0, 0.5])
def test_the_steady_state_formula_is_where_the_kinematic_equations_settle(offset):
    spec = preset("baggage-4cart").with_hitch_offset(offset)
    lengths, offsets = kinematic_lengths(spec), hitch_offsets(spec)
    theta = reference_headings(lengths, offsets, 3.0, PHI_TURN, 200.0)
    radius = lengths[0] / math.tan(PHI_TURN)
    # 600 m of travel leaves a transient of e^-50 or so: agreement to 1e-7 rad is the integrator's.
    np.testing.assert_allclose(np.diff(theta), steady_state_articulation(lengths, offsets, radius), atol=1e-7)


# ------------------------------------------------------------------------------------ the tests


@pytest.mark.parametrize("name", ["baggage-2cart", "baggage-4cart"])
def test_driving_straight_at_3_m_s_for_10_s_holds_distance_heading_and_line(name):
    spec = preset(name)
    trace = drive(spec, 3.0, 0.0, 10.0)
    assert trace.warnings == {}
    a = spec.actuators.acceleration
    commanded = 3.0 * 10.0 - 3.0 ** 2 / (2 * a)  # ramp to 3 m/s at a_max, then hold
    distance = trace.rear_axle[-1, 0]
    print(f"\n{name}: straight 10 s: {distance:.3f} m of {commanded:.3f} m commanded, "
          f"heading {math.degrees(trace.headings[-1, 0]):.2e}°, final speed {trace.speed[-1]:.4f} m/s")
    # The speed servo lags the ramp by τ_v (τ_v·v = 0.6 m) and holds a small steady error against the
    # wheels' rolling drag (about 0.01 m/s: 0.1 m in 10 s); nothing makes it go farther.
    lag = spec.actuators.speed_time_constant * 3.0
    assert commanded - lag - 0.2 < distance <= commanded
    assert trace.speed[-1] == pytest.approx(3.0, abs=0.03)
    # A symmetric vehicle on flat ground has no lateral force to turn it: only round-off remains.
    assert np.max(np.abs(trace.headings)) < math.radians(0.01)
    assert np.max(np.abs(trace.all_axles[..., 1])) < 1e-3  # every axle of the train on the line y = 0 (1 mm)


@pytest.mark.parametrize("name", ["baggage-2cart", "baggage-4cart"])
def test_a_constant_steering_angle_gives_the_kinematic_turning_radius_and_articulation(name):
    spec = preset(name)
    trace = drive(spec, 3.0, PHI_TURN, TURN_TIME)
    assert trace.warnings == {}
    lengths = kinematic_lengths(spec)
    nominal = lengths[0] / math.tan(PHI_TURN)
    last_10_s = trace.time > TURN_TIME - 10.0
    radius = fit_circle_radius(trace.rear_axle[last_10_s])
    # A slip angle α of the wheels (lateral creep of the soft contacts) changes the radius by about
    # R²·α/l0 = 40 m/rad · α here: 0.5 % (4 cm) allows α ≈ 0.06°, a quarter of the 0.25° MuJoCo's soft contacts
    # give in a tighter turn; measured: 0.004 %.
    assert radius == pytest.approx(nominal, rel=5e-3)

    physical = articulation(trace.headings[-1])
    reference = np.diff(reference_headings(lengths, hitch_offsets(spec), 3.0, PHI_TURN, 400.0))
    errors = np.degrees(physical - reference)
    print(f"\n{name}: R = {radius:.4f} m (l0/tan φ = {nominal:.4f} m); articulation error [deg] "
          f"{np.array2string(errors, precision=4)}; max |error| {np.max(np.abs(errors)):.4f}°")
    # The chain has settled: the articulation no longer changes (0.01°/s).
    rate = (articulation(trace.headings[-1]) - articulation(trace.headings[-201])) / (trace.time[-1] - trace.time[-201])
    assert np.max(np.abs(rate)) < math.radians(0.01)
    np.testing.assert_allclose(physical, reference, atol=ANGLE_TOLERANCE)


def _acceleration(trace: Trace, window: float = 0.05) -> np.ndarray:
    """Speed differences over `window` [s]: finite differences of single steps amplify contact noise."""
    n = max(1, round(window / (trace.time[1] - trace.time[0])))
    return (trace.speed[n:] - trace.speed[:-n]) / (trace.time[n:] - trace.time[:-n])


def test_a_step_in_the_speed_command_obeys_the_acceleration_and_deceleration_limits():
    spec = preset("baggage-2cart")
    a_max, a_b = spec.actuators.acceleration, spec.actuators.deceleration
    trace = drive(spec, lambda t: 3.0 if t < 6.0 else 0.0, 0.0, 10.0)
    assert trace.warnings == {}
    acceleration = _acceleration(trace)
    print(f"\nspeed step 0 -> 3 -> 0 m/s: max accel {acceleration.max():.4f} (limit {a_max}), max decel "
          f"{-acceleration.min():.4f} m/s² (limit {a_b}; drive servo alone here, no brake pedal)")
    # The servo follows the ramp as a first-order lag (τ_v = 0.2 s), which never exceeds the ramp's
    # slope; 2 % covers the creep of the soft wheel contacts in the measured speed.
    assert acceleration.max() <= 1.02 * a_max
    assert -acceleration.min() <= 1.02 * a_b
    # ... and it gets there: 3 m/s within the ramp time 3/a_max plus five servo time constants.
    reached = trace.time[np.argmax(trace.speed > 0.99 * 3.0)]
    assert reached <= 3.0 / a_max + 5 * spec.actuators.speed_time_constant
    assert abs(trace.speed[-1]) < 0.01  # stopped again


def test_a_raw_speed_step_is_limited_by_the_drive_force():
    spec = preset("baggage-4cart")
    trace = drive(spec, 3.0, 0.0, 3.0, shaped=False)
    assert trace.warnings == {}
    force_limit = spec.actuators.drive_torque / spec.tractor.wheel_radius
    a_force = force_limit / spec.total_mass
    peak = _acceleration(trace).max()
    print(f"\nraw speed step: peak {peak:.3f} m/s² against F_max/M = {a_force:.3f} m/s²")
    # The wheels' spin inertia adds effective mass, so the force-limited acceleration stays below F/M;
    # 1 % covers the contact creep in the measured speed.
    assert peak <= 1.01 * a_force
    assert peak >= 0.8 * a_force  # the limit, not the servo gain, is what bites


def test_a_step_in_the_steering_command_obeys_the_steering_rate_limit():
    spec = preset("baggage-2cart")
    rate_max = spec.actuators.steering_rate
    target = math.radians(25.0)
    trace = drive(spec, 2.0, lambda t: target if t > 1.0 else 0.0, 3.5)
    assert trace.warnings == {}
    dt = trace.time[1] - trace.time[0]
    rate = np.gradient(trace.steering, dt)
    print(f"\nsteering step 0 -> 25°: max rate {math.degrees(rate.max()):.3f} °/s (limit "
          f"{math.degrees(rate_max):.1f} °/s)")
    # The knuckle servos are critically damped second-order followers of the ramp (ω_s = 20 rad/s): their
    # rate approaches the ramp's without overshoot; 2 % covers the servo's finite-step discretization.
    assert rate.max() <= 1.02 * rate_max
    reached = trace.time[np.argmax(trace.steering > target - math.radians(0.1))]
    # The ramp takes target/rate. The servo trails it by 2/ω_s = 0.1 s (3.5° at 35 °/s) and closes that
    # gap as (1 + ω_s t)·e^(−ω_s t): within 0.1° after 0.28 s.
    assert reached - 1.0 <= target / rate_max + 0.35
    assert trace.steering[-1] == pytest.approx(target, abs=math.radians(0.05))


def test_the_knuckle_servos_own_rate_limit_caps_a_raw_steering_step():
    spec = preset("baggage-2cart")
    trace = drive(spec, 0.0, math.radians(40.0), 2.0, shaped=False)
    assert trace.warnings == {}
    t = spec.tractor
    ratio = max_ackermann_rate_ratio(t.steering_range, wheelbase=t.wheelbase, track=t.track)
    rate = np.gradient(trace.steering, trace.time[1] - trace.time[0])
    # slewmax is 1.1 × rate × (inner wheel's Ackermann ratio) per knuckle: φ moves no faster than that.
    assert rate.max() <= 1.1 * ratio * spec.actuators.steering_rate * 1.02


def test_a_parked_fleet_stays_put_for_10_s():
    spec = preset("baggage-2cart")
    trace = drive(spec, 0.0, 0.0, 10.0, poses=mjcf.side_by_side_poses(3, spec), settle=0.0)
    assert trace.warnings == {}
    start = trace.all_axles[0]
    horizontal = np.linalg.norm(trace.all_axles[..., :2] - start[..., :2], axis=-1)
    settled = trace.time > 0.5
    vertical = trace.all_axles[settled, ..., 2]
    print(f"\nparked fleet: horizontal creep {horizontal.max() * 1e3:.4f} mm, sink "
          f"{(trace.all_axles[0, ..., 2] - trace.all_axles[-1, ..., 2]).max() * 1e3:.3f} mm, vertical motion "
          f"after 0.5 s {np.ptp(vertical, axis=0).max() * 1e3:.2e} mm")
    # No command, flat ground: nothing pushes sideways or forward, so the soft contacts have nothing to
    # creep under: 0.1 mm.
    assert horizontal.max() < 1e-4
    # The wheels sink into the soft contact once (solref 20 ms: well under a mm for these loads) and then
    # stay: no bounce.
    assert (trace.all_axles[0, ..., 2] - trace.all_axles[-1, ..., 2]).max() < 2e-3
    assert np.ptp(vertical, axis=0).max() < 1e-5


def test_a_hitch_offset_swings_the_carts_out_as_the_off_axle_model_predicts():
    on_axle = preset("baggage-2cart")
    offset = 0.5
    spec = on_axle.with_hitch_offset(offset)
    trace = drive(spec, 3.0, PHI_TURN, TURN_TIME)
    assert trace.warnings == {}
    physical = articulation(trace.headings[-1])
    lengths = kinematic_lengths(spec)
    radius = lengths[0] / math.tan(PHI_TURN)
    on_axle_model = np.array(steady_state_articulation(lengths, hitch_offsets(on_axle), radius))
    off_axle_model = np.array(steady_state_articulation(lengths, hitch_offsets(spec), radius))
    predicted = off_axle_model - on_axle_model
    measured = physical - on_axle_model
    print(f"\nhitch offset {offset} m: articulation minus on-axle model [deg] measured "
          f"{np.array2string(np.degrees(measured), precision=3)}, predicted "
          f"{np.array2string(np.degrees(predicted), precision=3)}")
    # The drawbars (joints 1, 3) hang behind hitches that swing outward: more articulation by about
    # atan(a/R) = 3.4°; the cart bodies (turntables) barely change.
    drawbars = [0, 2]
    assert np.all(measured[drawbars] < -math.radians(2.0))
    np.testing.assert_allclose(measured, predicted, atol=ANGLE_TOLERANCE)


@pytest.mark.slow
@pytest.mark.parametrize("timestep", [0.002, 0.01, 0.02])
def test_the_steady_state_angles_hold_at_other_timesteps(timestep):
    spec = preset("baggage-4cart")
    trace = drive(spec, 3.0, PHI_TURN, TURN_TIME, timestep=timestep)
    assert trace.warnings == {}
    lengths = kinematic_lengths(spec)
    reference = steady_state_articulation(lengths, hitch_offsets(spec), lengths[0] / math.tan(PHI_TURN))
    np.testing.assert_allclose(articulation(trace.headings[-1]), reference, atol=ANGLE_TOLERANCE)
