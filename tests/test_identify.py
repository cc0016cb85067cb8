"""Identification of the servo lags from the MuJoCo model (`pj_mujoco.identify.actuators`, `pj identify`)."""

from __future__ import annotations

import numpy as np
import pytest

from pj_app.cli import main
from pj_core.actuation import ServoLag
from pj_mujoco.identify.actuators import fit_lag, identify
from pj_mujoco.model.identified import actuator_model, stored_identifications
from pj_mujoco.model.vehicle_spec import preset
from pj_mujoco.params import PhysicsParams

LAG_TOLERANCE = 1e-3
"""How far [s] a stored τ may be from a fresh identification. The identification is deterministic (it
repeats to ~1e-12 s); 1 ms of τ_v moves the actuated twin by v·1 ms = 4 mm at top speed, 1/100 of its
replay bound (tests/test_actuated_twin.py), while a change to the model's servos moves τ by far more."""

GAIN_TOLERANCE = 2e-4
"""How far a stored static gain may be from a fresh one: 2e-4 of the distance is 1.4 cm over the 70 m a
three-havs HAV drives, 1/35 of the replay bound."""


@pytest.mark.parametrize("name", ["baggage-1cart", "baggage-2cart", "baggage-3cart", "baggage-4cart"])
def test_the_stored_identified_actuators_are_what_the_model_gives_now(name):
    stored, fresh = stored_identifications()[name], identify(name, PhysicsParams.timestep)
    assert stored.timestep == fresh.timestep
    assert (stored.speed_delay, stored.steering_delay) == (fresh.speed_delay, fresh.steering_delay)
    assert stored.speed_lag == pytest.approx(fresh.speed_lag, abs=LAG_TOLERANCE)
    assert stored.steering_lag == pytest.approx(fresh.steering_lag, abs=LAG_TOLERANCE)
    assert stored.speed_gain == pytest.approx(fresh.speed_gain, abs=GAIN_TOLERANCE)
    # 1 % of the drive-limited rise is 1-2 cm/s² (1.4-1.9 m/s²): well inside what the force limit varies by.
    assert stored.drive_acceleration == pytest.approx(fresh.drive_acceleration, rel=0.01)
    assert stored.steering_gain == pytest.approx(fresh.steering_gain, abs=GAIN_TOLERANCE)


def test_the_identified_drive_lag_is_the_servos_and_not_the_ramps():
    # τ_v in 0.1-0.25 s (the review measured ≈0.17 s with a pure lag), the steering servo faster, both fits tight.
    for name in ("baggage-1cart", "baggage-2cart", "baggage-3cart", "baggage-4cart"):
        item = stored_identifications()[name]
        assert 0.1 < item.speed_lag < 0.25 and 0.0 < item.steering_lag < item.speed_lag
        assert item.speed_rms < 0.005 and item.steering_rms < np.radians(0.1)


def test_the_fit_recovers_a_known_lag_delay_and_gain():
    dt = 0.01
    command = np.r_[np.linspace(0.0, 3.0, 300), np.full(300, 3.0), np.linspace(3.0, 1.0, 200), np.full(200, 1.0)]
    servo = ServoLag(0.12, 0.04, dt, gain=0.98)
    measured = np.array([servo.step(u) for u in command])
    fit = fit_lag(command, measured, dt)
    assert fit.delay == pytest.approx(0.04) and fit.lag == pytest.approx(0.12, abs=1e-5)
    assert fit.gain == pytest.approx(0.98, abs=1e-6) and fit.rms < 1e-6


def test_a_presets_actuator_model_carries_its_shaper_limits_and_its_stored_lags():
    model, limits = actuator_model("baggage-4cart"), preset("baggage-4cart").actuators
    assert (model.top_speed, model.acceleration, model.steering_rate) == (
        limits.top_speed, limits.acceleration, limits.steering_rate)
    assert model.speed_lag == stored_identifications()["baggage-4cart"].speed_lag
    with pytest.raises(ValueError, match="baggage-9cart"):
        actuator_model("baggage-9cart")


def test_pj_identify_prints_and_writes_only_where_it_is_told(tmp_path, capsys):
    assert main(["identify", "--vehicles", "baggage-2cart"]) == 0
    assert "baggage-2cart" in capsys.readouterr().out and not list(tmp_path.iterdir())
    target = tmp_path / "lags.json"
    assert main(["identify", "--vehicles", "baggage-2cart", "--write", str(target)]) == 0
    written = stored_identifications(target)
    assert list(written) == ["baggage-2cart"]
    assert written["baggage-2cart"].speed_lag == pytest.approx(stored_identifications()["baggage-2cart"].speed_lag,
                                                               abs=LAG_TOLERANCE)
    assert main(["identify", "--vehicles", "baggage-9cart"]) == 2


def test_the_drive_limits_the_train_below_what_an_unlimited_ramp_asks_for():
    two, four = actuator_model("baggage-2cart"), actuator_model("baggage-4cart")
    # The 4-cart train is heavier: the same drive force lifts it more slowly; both above the 1 m/s² ramp.
    assert 1.0 < four.drive_acceleration < two.drive_acceleration < 3.0
    assert four.brake_deceleration < two.brake_deceleration  # the carts are unbraked


def test_the_installed_mujoco_is_the_one_the_stored_identifications_were_made_with():
    """MuJoCo 4.2 moves the physics (the stored lags and braking fail against it): make pins 4.1."""
    from pathlib import Path

    import mujoco

    pinned = next(line.split("==")[1].strip() for line in
                  (Path(__file__).parents[1] / "constraints.txt").read_text().splitlines()
                  if line.startswith("mujoco=="))
    assert mujoco.__version__.split(".")[:2] == pinned.split(".")[:2], (
        f"MuJoCo {mujoco.__version__} is installed, pj_mujoco/model/data/ and the physics goldens are MuJoCo "
        f"{pinned}'s: install with `make` (pip -c constraints.txt), or re-identify and regenerate the goldens")
