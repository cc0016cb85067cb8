"""Service brakes: the brake controller, the stops identified from MuJoCo and their stored values."""

import dataclasses
import math

import mujoco
import numpy as np
import pytest

from pj_core.actuation import CommandShaper
from pj_mujoco.identify import braking
from pj_mujoco.model import identified, mjcf
from pj_mujoco.model.vehicle_spec import PRESETS, preset
from pj_mujoco.sim import brakes, state

GRAVITY = 9.81


@pytest.fixture(scope="module")
def stops():
    """{preset: (with brakes, drive servo only)} identified now."""
    return {name: (braking.identify_braking(spec), braking.identify_braking(spec.without_brakes()))
            for name, spec in PRESETS.items()}


def test_the_pedal_is_zero_while_the_drive_servo_can_brake_alone_and_full_half_a_metre_per_second_beyond():
    saturation, span = 0.4, 0.5
    pedal = brakes.brake_pedal(np.array([1.0, 1.4, 1.65, 1.9, 4.0, 0.0]), 1.0, saturation, span)
    assert pedal == pytest.approx([0.0, 0.0, 0.5, 1.0, 1.0, 0.0])


def test_the_drive_servo_saturates_where_its_force_limit_over_its_gain_says():
    spec = preset("baggage-4cart")
    force = spec.actuators.drive_torque / spec.tractor.wheel_radius
    assert brakes.saturation_excess(spec) == pytest.approx(
        force * spec.actuators.speed_time_constant / spec.total_mass)


@pytest.mark.parametrize("name", sorted(PRESETS))
def test_identified_braking_is_physically_sensible(stops, name):
    spec = preset(name)
    braked, drive_only = stops[name]
    print(f"\n{name}: brakes {braked}\n{' ' * len(name)}  drive only {drive_only}")
    mass = spec.total_mass
    drive_force = spec.actuators.drive_torque / spec.tractor.wheel_radius
    brake_force = 2 * (spec.brakes.front_torque + spec.brakes.rear_torque) / spec.tractor.wheel_radius
    # The drive alone stops at its force limit (the wheels' spin inertia adds a little effective mass, the
    # viscous rolling resistance of mjcf.WHEEL_DAMPING, C_rr ≈ 0.015 at 3 m/s, a little deceleration) ...
    rolling = 0.02 * GRAVITY
    assert 0.95 * drive_force / mass <= drive_only.deceleration <= drive_force / mass + rolling
    # ... the brakes add their whole force (no wheel slips), and nothing beats the tyres' adhesion μ·g.
    assert 0.95 * (drive_force + brake_force) / mass <= braked.deceleration <= (drive_force + brake_force) / mass \
        + rolling
    assert braked.deceleration < spec.friction.sliding * GRAVITY
    # Both start to brake within the drive servo's lag τ_v (the step saturates the drive at once).
    for stop in (braked, drive_only):
        assert 0 < stop.latency <= spec.actuators.speed_time_constant
        # Hold the speed for the latency, then brake at a_b: the stopping distance within 10 %.
        model = braking.START_SPEED * stop.latency + braking.START_SPEED ** 2 / (2 * stop.deceleration)
        assert stop.stopping_distance == pytest.approx(model, rel=0.10)
    assert braked.stopping_distance < 0.7 * drive_only.stopping_distance
    assert braked.stopping_time < drive_only.stopping_time


def test_a_longer_train_brakes_less_because_the_carts_have_no_brakes(stops):
    assert stops["baggage-4cart"][0].deceleration < stops["baggage-2cart"][0].deceleration
    assert stops["baggage-4cart"][0].stopping_distance > stops["baggage-2cart"][0].stopping_distance


def test_the_stored_braking_is_what_the_model_gives_now(stops):
    # The identification is deterministic on one MuJoCo build; 1 % leaves room for another build's rounding,
    # far below the 50 % that the brakes change.
    for name, (braked, drive_only) in stops.items():
        for stored, now in ((identified.stored_braking(name), braked),
                            (identified.stored_braking(name, brakes=False), drive_only)):
            for field in dataclasses.fields(identified.BrakingResponse):
                assert getattr(stored, field.name) == pytest.approx(getattr(now, field.name), rel=0.01, abs=0.011), \
                    f"{name} {field.name}: rerun pj mjcf --identify-braking " \
                    "pj_mujoco/model/data/identified_braking.json"


def test_stored_braking_refuses_an_unknown_preset_naming_the_known_ones():
    with pytest.raises(ValueError, match="baggage-2cart"):
        identified.stored_braking("baggage-9cart")


def test_a_ramp_the_drive_can_follow_never_touches_the_brakes_and_a_step_to_zero_brakes_fully():
    spec = preset("baggage-2cart")
    model = mjcf.vehicle_spec_model(spec).compile()
    data = mujoco.MjData(model)
    handles = state.vehicle_handles(model, 0)
    shaper = CommandShaper(spec.actuators, spec.tractor.steering_range, deceleration=spec.actuators.acceleration)
    saturation, span = brakes.saturation_excess(spec), spec.brakes.full_pedal_excess
    pedals = []
    for step in range(1400):  # 4 m/s reached and held, then the ramp down at a_max (from t = 7 s)
        command = shaper.step(4.0 if step < 700 else 0.0, 0.0, model.opt.timestep)[0]
        pedal = float(brakes.brake_pedal(state.rim_speed(data, handles.drive), command, saturation, span))
        state.write_command(data, handles, command, 0.0, pedal)
        mujoco.mj_step(model, data)
        pedals.append(pedal)
    assert max(pedals) == 0.0
    assert abs(state.read_state(model, data, handles).speed) < 0.01
    for _ in range(600):  # back to 4 m/s, then a raw step to 0
        state.write_command(data, handles, shaper.step(4.0, 0.0, model.opt.timestep)[0], 0.0)
        mujoco.mj_step(model, data)
    pedal = float(brakes.brake_pedal(state.rim_speed(data, handles.drive), 0.0, saturation, span))
    assert pedal == 1.0
    # the velocity servo holds 4 m/s less its steady-state error against the rolling resistance
    assert math.isclose(state.read_state(model, data, handles).speed, 4.0, abs_tol=0.05)
