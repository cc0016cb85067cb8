"""The wheel collision shapes of the MJCF generator and the failure case of each, open loop.

Measured on a 2-cart tractor at 10 ms (`pj_mujoco.identify.wheel_contact`): sphere and ellipsoid wheels creep (a 0.23°
side-slip of the rear axle in a 2 m/s, 20° turn: MuJoCo's soft Coulomb contact, not a tyre model) and
otherwise roll and steer as the kinematic model assumes; cylinder wheels scrub: their contact patch resists
turning about the kingpin, so the knuckle servos miss a 20° target by 83 % at a standstill and 34 % rolling,
and the solver needs 2.3 iterations a step instead of 1. Neither shape crabs on flat ground (no side-slip
driving straight); an ellipsoid with semi-axes (r, w/2, r) touches a flat ground where a sphere does.
"""

from __future__ import annotations

import dataclasses
import math

import pytest

from pj_mujoco.identify.wheel_contact import open_loop_checks
from pj_mujoco.model import mjcf
from pj_mujoco.model.vehicle_spec import WHEEL_SHAPES, preset

CREEP_LIMIT = math.radians(0.5)
"""Largest side-slip angle of the rear axle that still counts as creep [rad]: twice the 0.25° MuJoCo's soft
contacts give (docs/physics_model.md)."""

NO_SLIP = 0.01
"""A servo error or drive slip below 1 % is what the no-slip model assumes."""


@pytest.fixture(scope="module")
def checks():
    spec = preset("baggage-2cart")
    return {shape: open_loop_checks(dataclasses.replace(spec, wheel_shape=shape)) for shape in WHEEL_SHAPES}


def test_the_presets_keep_sphere_wheels_and_a_bad_shape_is_refused_by_name():
    assert preset("baggage-2cart").wheel_shape == "sphere"
    refused = r"VehicleSpec\.wheel_shape must be one of sphere, cylinder, ellipsoid; got 'cube'"
    with pytest.raises(ValueError, match=refused):
        dataclasses.replace(preset("baggage-2cart"), wheel_shape="cube")


@pytest.mark.parametrize("shape", WHEEL_SHAPES)
def test_every_wheel_shape_compiles_into_a_model_whose_contacts_have_that_shape(shape):
    import mujoco

    model = mjcf.vehicle_spec_model(dataclasses.replace(preset("baggage-1cart"), wheel_shape=shape)).compile()
    geom = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, "v0/tractor/wheel_front_left/contact")
    assert model.geom_type[geom] == {"sphere": mujoco.mjtGeom.mjGEOM_SPHERE, "cylinder": mujoco.mjtGeom.mjGEOM_CYLINDER,
                                     "ellipsoid": mujoco.mjtGeom.mjGEOM_ELLIPSOID}[shape]


def test_sphere_wheels_creep_in_a_turn_and_otherwise_roll_as_the_kinematic_model_assumes(checks):
    sphere = checks["sphere"]
    assert 0.05 * CREEP_LIMIT < abs(sphere.slip_angle) < CREEP_LIMIT
    assert abs(sphere.steering_error) < NO_SLIP and abs(sphere.scrub_error) < NO_SLIP
    assert abs(sphere.drive_slip) < NO_SLIP and abs(sphere.crab_angle) < 1e-3 * CREEP_LIMIT


def test_cylinder_wheels_scrub_the_steering_servo_off_its_target(checks):
    cylinder, sphere = checks["cylinder"], checks["sphere"]
    assert cylinder.scrub_error > 0.5  # parked: the servo cannot turn the contact patch
    assert cylinder.steering_error > 0.1  # rolling: still well off the commanded angle
    assert cylinder.solver_iterations > 1.5 * sphere.solver_iterations


def test_ellipsoid_wheels_do_not_crab_on_flat_ground_and_creep_like_spheres(checks):
    ellipsoid, sphere = checks["ellipsoid"], checks["sphere"]
    assert abs(ellipsoid.crab_angle) < 1e-3 * CREEP_LIMIT
    assert ellipsoid.slip_angle == pytest.approx(sphere.slip_angle, abs=math.radians(0.01))
    assert abs(ellipsoid.scrub_error) < NO_SLIP
