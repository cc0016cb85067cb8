"""Each vehicle's limits as the physical controller assumes them in the physics scene (pj_mujoco.model.limits)."""

from __future__ import annotations

import math

import pytest

from pj_core.params import ControllerParams, load_preset
from pj_mujoco.model.identified import stored_braking, stored_identifications
from pj_mujoco.model.limits import STOP_MARGIN, fleet_limits, vehicle_limits
from pj_mujoco.model.vehicle_spec import joint_stops, preset
from pj_mujoco.params import PhysicsParams

PHYSICAL = load_preset("physical")


@pytest.mark.parametrize("name", ["baggage-2cart", "baggage-4cart"])
def test_a_vehicle_brakes_at_its_ramp_unless_its_brakes_deliver_less(name):
    limits = vehicle_limits(name, PHYSICAL)
    ramp = preset(name).actuators.deceleration
    assert limits.braking_deceleration == min(ramp, stored_braking(name).deceleration)
    weak = vehicle_limits(name, PHYSICAL, PhysicsParams(deceleration=10.0))  # asks for more than the brakes give
    assert weak.braking_deceleration == stored_braking(name).deceleration


@pytest.mark.parametrize("name", ["baggage-2cart", "baggage-4cart"])
def test_the_latency_is_a_control_step_a_sensing_period_and_the_identified_speed_servo(name):
    servo = stored_identifications()[name]
    expected = PHYSICAL.dt + 1 / PhysicsParams().sample_rate + servo.speed_delay + servo.speed_lag
    assert vehicle_limits(name, PHYSICAL).braking_latency == pytest.approx(expected)
    assert 0.2 < expected < 0.3  # 0.235-0.248 s: below the preset's assumed 0.3 s


def test_the_predicted_articulation_stays_inside_the_lowest_joint_stop():
    lowest = min(stop for _, stop in joint_stops(preset("baggage-4cart")))
    loose = PHYSICAL.replace("physical.articulation_limit", math.radians(120.0))
    assert vehicle_limits("baggage-4cart", loose).articulation_limit == pytest.approx(lowest - STOP_MARGIN)


def test_the_paper_controller_gets_no_vehicle_limits_and_asking_for_them_is_refused():
    assert fleet_limits(["baggage-2cart"], ControllerParams()) is None
    with pytest.raises(ValueError, match="physical"):
        vehicle_limits("baggage-2cart", ControllerParams())
