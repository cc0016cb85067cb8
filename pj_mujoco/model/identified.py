"""What the vehicle presets were measured to do in MuJoCo, stored beside them (`data/`), and how to read it.

    data/identified_actuators.json  each preset's servo lags, dead times, gains and drive acceleration
                                    (`Identification`; measured by `pj_mujoco.identify.actuators`, written by
                                    `pj identify --vehicles NAMES --write FILE`)
    data/identified_braking.json    each preset's stop from 4 m/s with and without service brakes
                                    (`BrakingResponse`; measured by `pj_mujoco.identify.braking`, written by
                                    `pj mjcf --identify-braking FILE`)

The actuated twin reads `actuator_model(preset)`, the physical controller's limits `stored_braking(preset)`
(`pj_mujoco.model.limits`). tests/test_identify.py and tests/test_braking.py check that the files are still
what the model gives.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path

from pj_core.actuation import ActuatorModel
from pj_mujoco.model.vehicle_spec import preset

ACTUATORS_FILE = Path(__file__).parent / "data" / "identified_actuators.json"
"""The stored identification of every shipped vehicle preset, keyed by preset name."""

BRAKING_FILE = Path(__file__).parent / "data" / "identified_braking.json"
"""The identified stops of every vehicle preset, with and without service brakes; rewrite it with
`pj mjcf --identify-braking pj_mujoco/model/data/identified_braking.json` after a change to the vehicle model (a
test fails when it is not current)."""

START_SPEED = 4.0
"""v0 [m/s] of an identification stop: the presets' top speed, the paper's v_max."""


@dataclass(frozen=True)
class Identification:
    """The identified servos of one vehicle preset at one timestep.

    speed_lag τ_v, speed_delay T_v, steering_lag τ_φ, steering_delay T_φ [s], speed_gain K_v,
    steering_gain K_φ [-] (see `ActuatorModel`);
    speed_rms [m/s], steering_rms [rad]: root mean square of the fitted model's error over its experiment
    drive_acceleration [m/s²]: the speed's mean rise under a raw step to top speed (`drive_acceleration`),
    where the drive force, not the ramp, limits the train
    """

    preset: str
    timestep: float
    speed_lag: float
    speed_delay: float
    steering_lag: float
    steering_delay: float
    speed_gain: float
    steering_gain: float
    speed_rms: float
    steering_rms: float
    drive_acceleration: float = math.inf

    def model(self) -> ActuatorModel:
        """The vehicle preset's shaper limits with these lags, its drive's and its brakes' speed limits."""
        return ActuatorModel.of(preset(self.preset).actuators, speed_lag=self.speed_lag,
                                speed_delay=self.speed_delay, speed_gain=self.speed_gain,
                                steering_lag=self.steering_lag, steering_delay=self.steering_delay,
                                steering_gain=self.steering_gain, drive_acceleration=self.drive_acceleration,
                                brake_deceleration=stored_braking(self.preset).deceleration)


@dataclass(frozen=True)
class BrakingResponse:
    """One identified stop from v0 = 4 m/s (`pj_mujoco.identify.braking` for the definitions).

    deceleration        a_b  [m/s²]  mean fully developed deceleration (0.8 v0 → 0.1 v0)
    latency             t_b  [s]     until the deceleration reaches 10 % of a_b
    stopping_distance        [m]     until at rest
    stopping_time            [s]     until below 1 % of v0
    """

    deceleration: float
    latency: float
    stopping_distance: float
    stopping_time: float


def stored_identifications(path: Path = ACTUATORS_FILE) -> dict[str, Identification]:
    """The identifications in a file written by `identify.actuators.write_identifications`, by preset name."""
    entries = json.loads(Path(path).read_text(encoding="utf-8"))["presets"]
    return {name: Identification(preset=name, **values) for name, values in entries.items()}


def actuator_model(preset_name: str) -> ActuatorModel:
    """The preset's `ActuatorModel` with its stored lags; a preset never identified raises ValueError."""
    stored = stored_identifications()
    if preset_name not in stored:
        raise ValueError(f"vehicle preset {preset_name!r} has no identified actuators in {ACTUATORS_FILE.name}; "
                         f"identified: {sorted(stored)} (pj identify --vehicles {preset_name} --write FILE)")
    return stored[preset_name].model()


def stored_braking(name: str, *, brakes: bool = True, path: Path = BRAKING_FILE) -> BrakingResponse:
    """The stored, identified stop of vehicle preset `name` (with its service brakes, or the drive servo only)."""
    preset(name)  # an unknown name raises, listing the known ones
    stored = json.loads(path.read_text())["presets"]
    if name not in stored:
        raise ValueError(f"{path} has no identified braking for preset {name!r}; rerun `pj mjcf --identify-braking`")
    return BrakingResponse(**stored[name]["brakes" if brakes else "drive_only"])
