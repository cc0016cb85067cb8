"""The actuator model of pj_core (`pj_core.actuation`): the servo lag and the parameters; the command shaper's
own tests are in tests/test_mjcf.py, run there against the same class with pj_mujoco's `ActuatorLimits`."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pj_core.actuation import ActuatorModel, CommandShaper, ServoLag
from pj_mujoco.model.vehicle_spec import ActuatorLimits


def test_the_default_actuator_model_is_instant_like_the_ideal_twin():
    shaper = CommandShaper(ActuatorModel(), phi_max=math.radians(50.0))
    lag = ServoLag(ActuatorModel().speed_lag, ActuatorModel().speed_delay, 0.01)
    speed, phi = shaper.step(3.7, -0.4, 0.01)
    assert speed == 3.7 and phi == pytest.approx(-0.4, abs=1e-15)
    assert lag.step(speed) == speed  # τ = 0, T = 0: the actual value is the command, bit for bit


def test_a_shaper_reads_an_actuator_model_as_it_reads_the_vehicle_limits():
    limits = ActuatorLimits(acceleration=1.5, steering_rate=0.5, steering_acceleration=3.0)
    from_limits = CommandShaper(limits, phi_max=0.8)
    from_model = CommandShaper(ActuatorModel.of(limits, speed_lag=0.2), phi_max=0.8)
    rng = np.random.default_rng(3)
    for _ in range(200):
        v_ref, phi_ref = rng.uniform(-1.0, 5.0), rng.uniform(-1.0, 1.0)
        assert from_limits.step(v_ref, phi_ref, 0.01) == from_model.step(v_ref, phi_ref, 0.01)  # bit for bit


def test_a_servo_lag_follows_a_held_step_on_the_exact_first_order_curve_after_its_dead_time():
    tau, delay, dt = 0.17, 0.03, 0.01
    lag = ServoLag(tau, delay, dt)
    actual = np.array([lag.step(2.0) for _ in range(100)])
    t = dt * np.arange(1, 101)
    expected = np.where(t > delay, 2.0 * (1.0 - np.exp(-(t - delay) / tau)), 0.0)
    np.testing.assert_allclose(actual, expected, atol=1e-12)


def test_one_fleet_servo_lag_steps_every_vehicle_as_its_own_would():
    taus, delays = np.array([0.0, 0.1, 0.3]), np.array([0.02, 0.0, 0.05])
    fleet = ServoLag(taus, delays, 0.01)
    alone = [ServoLag(tau, delay, 0.01) for tau, delay in zip(taus, delays, strict=True)]
    rng = np.random.default_rng(5)
    for _ in range(100):
        command = rng.uniform(-1.0, 1.0, 3)
        actual = fleet.step(command)
        assert actual.shape == (3,)
        for k, servo in enumerate(alone):
            assert servo.step(command[k]) == actual[k]


@pytest.mark.parametrize("field, value", [("speed_lag", -0.1), ("steering_delay", math.inf), ("acceleration", 0.0),
                                          ("top_speed", float("nan"))])
def test_an_impossible_actuator_model_is_refused_with_a_message_naming_the_field(field, value):
    with pytest.raises(ValueError, match=rf"ActuatorModel\.{field} must be"):
        ActuatorModel(**{field: value})


def test_the_shaper_ramps_up_at_the_acceleration_and_down_at_the_deceleration():
    shaper = CommandShaper(ActuatorModel(top_speed=4.0, acceleration=1.0, deceleration=2.5), phi_max=0.8)
    for _ in range(400):  # 4 s at 10 ms: 4 m/s reached at 1 m/s²
        speed, _ = shaper.step(4.0, 0.0, 0.01)
    assert speed == pytest.approx(4.0)
    for _ in range(100):  # 1 s of braking at 2.5 m/s²
        speed, _ = shaper.step(0.0, 0.0, 0.01)
    assert speed == pytest.approx(1.5)
    symmetric = CommandShaper(ActuatorModel(top_speed=4.0, acceleration=1.0), phi_max=0.8)  # None: a_max both ways
    for _ in range(400):
        symmetric.step(4.0, 0.0, 0.01)
    for _ in range(100):
        speed, _ = symmetric.step(0.0, 0.0, 0.01)
    assert speed == pytest.approx(3.0)


def test_the_ramp_needs_a_fleet_shaper_and_is_the_step_loop():
    single = CommandShaper(ActuatorModel(top_speed=4.0, acceleration=1.0), phi_max=0.8)
    with pytest.raises(ValueError, match="CommandShaper.ramp needs a fleet shaper"):
        single.ramp(1.0, 0.0, 0.01, 5)
    fleet = CommandShaper([ActuatorModel(top_speed=4.0, acceleration=1.0)] * 2, phi_max=0.8)
    speeds, steerings = fleet.ramp(np.array([4.0, 0.0]), np.array([0.3, -0.3]), 0.01, 5)
    assert speeds.shape == steerings.shape == (5, 2)
    np.testing.assert_allclose(speeds[:, 0], 0.01 * np.arange(1, 6))  # 1 m/s² for 5 steps of 10 ms
    np.testing.assert_array_equal(speeds[:, 1], 0.0)
    np.testing.assert_allclose(steerings[-1], [0.3, -0.3])  # no steering-rate limit: on target at once


@pytest.mark.parametrize("path", ["numpy", "compiled"])
def test_the_ramp_broadcasts_scalar_references_and_refuses_bad_ones(path, monkeypatch):
    from pj_core import kernel_seam

    monkeypatch.setenv(kernel_seam.ENVIRONMENT, path)
    fleet = CommandShaper([ActuatorModel(top_speed=4.0, acceleration=1.0)] * 3, phi_max=0.8)
    speeds, _ = fleet.ramp(4.0, 0.0, 0.01, 4)
    np.testing.assert_allclose(speeds, np.repeat(0.01 * np.arange(1, 5)[:, None], 3, axis=1))
    with pytest.raises(ValueError, match=r"CommandShaper.ramp v_ref must be a scalar or \(3,\), one per vehicle; "
                                         r"got shape \(2,\)"):
        fleet.ramp(np.ones(2), 0.0, 0.01, 4)  # two references for three vehicles
    with pytest.raises(ValueError, match="CommandShaper.ramp steps must be an integer >= 1; got 0"):
        fleet.ramp(1.0, 0.0, 0.01, 0)
