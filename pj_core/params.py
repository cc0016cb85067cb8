"""Every parameter of the Prevent-Jack controller, with the paper's baseline values (section 4).

Each behavior has one small frozen dataclass; `ControllerParams` groups them. A preset is a JSON file
with the same nesting, e.g. ``{"grid": {"n_phi": 3}, "evade": {"weight": 2.5}}``; keys not given keep
their baseline value and unknown keys are refused (`ControllerParams.from_dict`, `load_preset`).
"""

from __future__ import annotations

import dataclasses
import json
import math
from collections.abc import Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from pj_core.checks import is_finite_number, is_integer
from pj_core.checks import require as _require
from pj_core.checks import require_non_negative as _non_negative
from pj_core.checks import require_positive as _positive

MAX_SPEED = 30.0
"""Largest v^max [m/s] (108 km/h): above any road truck's governed speed, 4x a baggage tractor's 25 km/h."""
MAX_GRID = 101
"""Largest n_v, n_φ: the paper's grids are 2..9; every grid action is a rollout and a spline of the upsampler."""
MAX_FINE_GRID = 1000
"""Largest n_v^int, n_φ^int: the paper's are 20 and 40."""
MAX_DT = 1.0
"""Largest control step Δ_t [s]: the paper's controller runs at 20 Hz (0.05 s)."""


@dataclass(frozen=True)
class GridParams:
    """The context-map action grid and the upsampling of Algorithm 1.

    n_v          n_v        [-]      speed samples, evenly spaced in [0, v_max]; 2..MAX_GRID
    n_phi        n_φ        [-]      steering samples, evenly spaced in [−φ_max, φ_max]; odd, so 0 is on the grid;
                                     3..MAX_GRID
    v_max        v^max      [m/s]    top speed; at most MAX_SPEED
    phi_max      φ^max      [rad]    steering limit (50°)
    n_v_int      n_v^int    [-]      upsampled speed resolution (20); 2..MAX_FINE_GRID
    n_phi_int    n_φ^int    [-]      upsampled steering resolution (40); 2..MAX_FINE_GRID

    The upsampling operator holds n_v·n_φ·n_v^int·n_φ^int floats; with the fleet it is checked against
    the memory budget before anything is allocated (`pj_core.budget`).
    """

    n_v: int = 5
    n_phi: int = 5
    v_max: float = 4.0
    phi_max: float = math.radians(50.0)
    n_v_int: int = 20
    n_phi_int: int = 40

    def __post_init__(self) -> None:
        _require(_int(self.n_v) and 2 <= self.n_v <= MAX_GRID, "GridParams", "n_v", self.n_v,
                 f"an integer in [2, {MAX_GRID}]")
        _require(_int(self.n_phi) and 3 <= self.n_phi <= MAX_GRID and self.n_phi % 2 == 1, "GridParams", "n_phi",
                 self.n_phi, f"an odd integer in [3, {MAX_GRID}] (φ = 0 must be on the grid)")
        _require(_int(self.n_v_int) and 2 <= self.n_v_int <= MAX_FINE_GRID, "GridParams", "n_v_int", self.n_v_int,
                 f"an integer in [2, {MAX_FINE_GRID}]")
        _require(_int(self.n_phi_int) and 2 <= self.n_phi_int <= MAX_FINE_GRID, "GridParams", "n_phi_int",
                 self.n_phi_int, f"an integer in [2, {MAX_FINE_GRID}]")
        _positive("GridParams", v_max=self.v_max)
        _require(self.v_max <= MAX_SPEED, "GridParams", "v_max", self.v_max, f"<= {MAX_SPEED:g} m/s")
        _require(0 < self.phi_max < math.pi / 2, "GridParams", "phi_max", self.phi_max, "in (0, π/2) rad")

    @property
    def speeds(self) -> np.ndarray:
        """V: (n_v,) speeds [m/s]."""
        return np.linspace(0.0, self.v_max, self.n_v)

    @property
    def steerings(self) -> np.ndarray:
        """Φ: (n_φ,) steering angles [rad]."""
        return np.linspace(-self.phi_max, self.phi_max, self.n_phi)


@dataclass(frozen=True)
class GoalParams:
    """Dubins goal attraction with pure pursuit + Stanley path following (paper 4.1, eq. 7-11).

    lookahead_factor   f_C      [-]     lookahead distance l_C = f_C · l0
    cross_track_gain   k_e      [-]     Stanley gain, eq. 10
    replan_deviation   e_P^max  [m]     replan when the cross-track error exceeds this
    sigma_phi          σ_φ      [rad]   width of the interest Gaussian in steering
    sigma_v            σ_v      [m/s]   width of the interest Gaussian in speed
    weight             w        [-]     weight in the interest sum
    heading_reference  -                "chord" (default): the path heading at s_C + l_C/2, which on an arc
                                        is the bearing of the chord to p_P, as in classic pure pursuit
                                        (Snider 2009, the paper's reference for eq. 9); "lookahead": the
                                        literal eq. 7, e_H = Θ^P − Θ0, which on an arc of radius R asks for
                                        atan(2 l0 / R), twice the needed curvature (pj_core.path_follow).
                                        With "lookahead", 2 of 100 single-HAV runs livelock (both one long
                                        truck with one short trailer, where atan(2 l0/R) > φ^max); with
                                        "chord" 100 of 100 succeed. Preset "paper-eq7" restores eq. 7.
    """

    lookahead_factor: float = 0.2
    cross_track_gain: float = 2.0
    replan_deviation: float = 0.8
    sigma_phi: float = 1.0
    sigma_v: float = 2.0
    weight: float = 1.0
    heading_reference: str = "chord"

    def __post_init__(self) -> None:
        _require(self.heading_reference in ("lookahead", "chord"), "GoalParams", "heading_reference",
                 self.heading_reference, "'lookahead' or 'chord'")
        _positive("GoalParams", lookahead_factor=self.lookahead_factor, replan_deviation=self.replan_deviation,
                  sigma_phi=self.sigma_phi, sigma_v=self.sigma_v)
        _require(self.cross_track_gain >= 0, "GoalParams", "cross_track_gain", self.cross_track_gain, ">= 0")
        _require(self.weight >= 0, "GoalParams", "weight", self.weight, ">= 0")


@dataclass(frozen=True)
class JackknifeParams:
    """Jackknife prevention (paper 4.2.1, eq. 3-4).

    limit   δ^max  [rad]  largest allowed |δ_j|; the paper uses π/2, any value in (0, π] works
    """

    limit: float = math.pi / 2

    def __post_init__(self) -> None:
        _require(0 < self.limit <= math.pi, "JackknifeParams", "limit", self.limit, "in (0, π] rad")


@dataclass(frozen=True)
class StraightenParams:
    """Straightening attraction (paper 4.2.2, eq. 12-13).

    decay       0.2  [-]  joint weight j^−decay
    normalize   bool      divide I_J by 2·Σ_j j^−decay so that it lies in [0, 1) (the paper's raw sum reaches 0.59
                          on a straight 8-trailer HAV)
    weight      w    [-]  weight in the interest sum
    """

    decay: float = 0.2
    normalize: bool = True
    weight: float = 1.0

    def __post_init__(self) -> None:
        _require(self.decay >= 0, "StraightenParams", "decay", self.decay, ">= 0")
        _require(self.weight >= 0, "StraightenParams", "weight", self.weight, ">= 0")


@dataclass(frozen=True)
class CollisionParams:
    """Collision prevention (paper 4.3.1).

    lookahead     d_coll^LA  [m]  rollout length per action; danger counts footprints hit along it
    sample_step   -          [m]  spacing of the rollout samples checked against the footprints
    """

    lookahead: float = 2.0
    sample_step: float = 0.25

    def __post_init__(self) -> None:
        _positive("CollisionParams", lookahead=self.lookahead, sample_step=self.sample_step)


@dataclass(frozen=True)
class EvadeParams:
    """Evade attraction (paper 4.3.2, eq. 14-15).

    lookahead  d_evade^LA [m]  rollout length per action
    band       d_evade^B  [m]  separation beyond which no penalty applies
    exponent   E_c        [-]  steepness of the penalty
    weight     w_evade    [-]  weight in the interest sum
    """

    lookahead: float = 8.0
    band: float = 10.0
    exponent: float = 4.0
    weight: float = 2.0

    def __post_init__(self) -> None:
        _positive("EvadeParams", lookahead=self.lookahead, band=self.band, exponent=self.exponent)
        _require(self.weight >= 0, "EvadeParams", "weight", self.weight, ">= 0")


@dataclass(frozen=True)
class ProgressParams:
    """Progress attraction (paper 4.4, eq. 16).

    period      N_prog        [steps]  standstill steps per increment
    increment   Δ_{I_prog}    [-]      interest added per period
    weight      w             [-]      weight in the interest sum
    """

    period: int = 15
    increment: float = 0.15
    weight: float = 1.0

    def __post_init__(self) -> None:
        _require(isinstance(self.period, int) and self.period >= 1, "ProgressParams", "period", self.period,
                 "an integer >= 1")
        _require(self.increment >= 0, "ProgressParams", "increment", self.increment, ">= 0")
        _require(self.weight >= 0, "ProgressParams", "weight", self.weight, ">= 0")


@dataclass(frozen=True)
class VehicleLimits:
    """One HAV's physical limits, as the physical controller uses them (`PhysicalParams`).

    braking_deceleration  a_b      [m/s²]   deceleration the HAV brakes at once the latency has passed
    braking_latency       t_l      [s]      time from the command to the start of braking
    steering_rate         φ̇^max    [rad/s]  largest rate of the steering angle φ
    lateral_acceleration  a_lat    [m/s²]   largest v² tan|φ| / l0 an action may ask for
    articulation_limit    δ^max_p  [rad]    largest |δ_j| the predicted jackknife check allows
    """

    braking_deceleration: float
    braking_latency: float
    steering_rate: float
    lateral_acceleration: float
    articulation_limit: float

    def __post_init__(self) -> None:
        _check_limits(self, "VehicleLimits")


def _check_limits(limits, owner: str) -> None:
    _positive(owner, braking_deceleration=limits.braking_deceleration, steering_rate=limits.steering_rate,
              lateral_acceleration=limits.lateral_acceleration)
    _non_negative(owner, braking_latency=limits.braking_latency)
    _require(is_finite_number(limits.articulation_limit) and 0 < limits.articulation_limit <= math.pi, owner,
             "articulation_limit", limits.articulation_limit, "in (0, π] rad")


@dataclass(frozen=True)
class PhysicalParams:
    """The physical controller, an extension of ours (off unless a preset sets it).

    The paper's collision check rolls the rear axle 2 m out with the action held and the others held
    where they are: it assumes an instant stop. Here each action is checked as the escape it leaves:

    - braking rollout: the action's speed held for t_l, then braking at a_b to rest, the steering
      ramping from the current φ toward the action's φ at φ̇^max; danger where the footprint swept along
      it meets another HAV's footprint swept along that HAV's estimated velocity (over that HAV's own
      braking reach with `others_brake`: it brakes too; over this rollout's horizon without), or comes
      within the clearance c of it without coming to rest further away than it is now (so HAVs stop c
      apart and keep room to turn away: with c = 0 two HAVs that braked to footprint contact can only
      deadlock); before any velocity is known (the first step) the others' footprints are grown by their
      braking reach at v^max;
    - jackknife: the articulation predicted along the same rollout, against δ^max_p (replaces the
      paper's one-step check, which steers instantly);
    - friction: an action with v² tan|φ| / l0 > a_lat is blocked;
    - goal slowdown: speeds above max(√(2 a_b d_goal), v_1) are blocked (d_goal: distance to the current
      goal; v_1 = v^max / (n_v − 1), the slowest moving grid speed, stays allowed so that a HAV next to
      its goal can creep into the arrival tolerance);
    - when every moving action is blocked (or a v = 0 action is picked) the HAV brakes along the escape
      that was checked: it steers toward the target φ of the last moving action it executed. Without
      `shape_commands` that is its current steering; with it, keeping the current steering would leave
      the checked escape (in the twin, seed 6 of N_H = 2, ρ = 0.12 at a_b = 1 m/s² ended in an overlap).

    The numbers below are the defaults for every HAV; a simulator may pass each HAV's own
    `VehicleLimits` to `PreventJack`.

    braking_deceleration  a_b      [m/s²]   braking deceleration
    braking_latency       t_l      [s]      command-to-braking latency
    steering_rate         φ̇^max    [rad/s]  steering-rate limit
    lateral_acceleration  a_lat    [m/s²]   friction limit of an action, v² tan|φ| / l0
    articulation_limit    δ^max_p  [rad]    limit of the predicted jackknife check
    prediction_distance   -        [m]      largest arc length of one RK4 step of the predicted articulation
    closing_motion        bool              sweep the others along their estimated velocities (else
                                            they stand where they are, as in the paper)
    others_brake          bool              sweep each other HAV over its own braking reach
                                            |u_h| t_l + |u_h|² / (2 a_b), not |u_h| T
    clearance             c        [m]      separation an action may enter only to come to rest further away
    goal_slowdown         bool              block speeds above max(√(2 a_b d_goal), v_1)
    shape_commands        bool              the executed speed falls by at most a_b·Δt and the steering
                                            moves by at most φ̇^max·Δt per step, so that the HAV (in the
                                            ideal twin too) brakes and steers as the checks assume
    """

    # ASSUMPTION until the physics scene has service brakes: 1.5 m/s², inside the 1-2.5 m/s² of a
    # loaded baggage train.
    braking_deceleration: float = 1.5
    # ASSUMPTION: 0.3 s from the command to the brakes acting (sensing, one control step, brake build-up).
    braking_latency: float = 0.3
    # pj_mujoco's ActuatorLimits.steering_rate of the shipped baggage tractors: 35 °/s.
    steering_rate: float = math.radians(35.0)
    # Half the friction limit μ·g with μ = 0.8 (pj_mujoco FrictionSpec.sliding): 0.5 · 0.8 · 9.81 m/s²;
    # the other half is left for braking in the turn and for the carts' load transfer.
    lateral_acceleration: float = 0.5 * 0.8 * 9.81
    # 5° inside the carts' turntable stops at 80° (pj_mujoco CartSpec.turntable_limit; the hitch stops
    # are at 100°).
    articulation_limit: float = math.radians(75.0)
    # 9 steps of 0.73 m at 4 m/s. Against 131 steps of 0.05 m on 4,000 random (2-cart state, action)
    # pairs 9 steps disagreed on 2 (a peak between two samples), 5 steps on 4.
    prediction_distance: float = 0.8
    closing_motion: bool = True
    goal_slowdown: bool = True
    shape_commands: bool = True
    others_brake: bool = True
    # Room for a 1.8 m baggage tractor standing next to another train to turn away at 1-2 m/s with its
    # steering ramping at 35 °/s (three-havs deadlocked at 0.09 m with c = 0); ours, not tuned.
    clearance: float = 2.0

    def __post_init__(self) -> None:
        _check_limits(self, "PhysicalParams")
        _positive("PhysicalParams", prediction_distance=self.prediction_distance)
        _non_negative("PhysicalParams", clearance=self.clearance)

    @property
    def limits(self) -> VehicleLimits:
        """These numbers as one HAV's `VehicleLimits`."""
        return VehicleLimits(self.braking_deceleration, self.braking_latency, self.steering_rate,
                             self.lateral_acceleration, self.articulation_limit)


@dataclass(frozen=True)
class ControllerParams:
    """All of Prevent-Jack's parameters.

    dt                 Δ_t  [s]  control step (20 Hz); at most MAX_DT
    danger_threshold   ε_D  [-]  an action is blocked where any danger map exceeds it (Algorithm 1)

    Checked together: 2·v^max·Δ_t + collision.sample_step ≤ d_coll^LA. Two HAVs closing head-on each move
    up to v^max·Δ_t in one step, and a rollout checks the neighbour's current footprint only, at samples up
    to sample_step apart: it must see beyond its own step by the other's step. (At dt = 0.05 s, 2 m and
    0.25 m: v^max ≤ 17.5 m/s; the ten-havs scene has footprint collisions at 19 m/s, none at 4-16 m/s.)
    """

    dt: float = 0.05
    danger_threshold: float = 0.1
    grid: GridParams = field(default_factory=GridParams)
    goal: GoalParams = field(default_factory=GoalParams)
    jackknife: JackknifeParams = field(default_factory=JackknifeParams)
    straighten: StraightenParams = field(default_factory=StraightenParams)
    collision: CollisionParams = field(default_factory=CollisionParams)
    evade: EvadeParams = field(default_factory=EvadeParams)
    progress: ProgressParams = field(default_factory=ProgressParams)
    physical: PhysicalParams | None = None
    """The physical controller, None = the paper's controller; absent from `to_dict` when None."""

    def __post_init__(self) -> None:
        _positive("ControllerParams", dt=self.dt)
        _require(self.dt <= MAX_DT, "ControllerParams", "dt", self.dt, f"<= {MAX_DT:g} s")
        reach = 2 * self.grid.v_max * self.dt + self.collision.sample_step
        _require(reach <= self.collision.lookahead, "ControllerParams", "grid.v_max, dt and collision",
                 (self.grid.v_max, self.dt, self.collision.lookahead),
                 f"such that 2·v_max·dt + collision.sample_step <= collision.lookahead (two HAVs closing head-on "
                 f"within one step must stay inside the checked rollout: 2·{self.grid.v_max:g}·{self.dt:g} + "
                 f"{self.collision.sample_step:g} = {reach:g} m > {self.collision.lookahead:g} m)")
        _require(0 <= self.danger_threshold < 1, "ControllerParams", "danger_threshold", self.danger_threshold,
                 "in [0, 1)")

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> ControllerParams:
        """Build from a nested dict; missing keys keep the baseline, unknown keys raise ValueError."""
        return _from_dict(cls, data, "ControllerParams")

    def to_dict(self) -> dict[str, Any]:
        data = dataclasses.asdict(self)
        for name in _OPTIONAL_SECTIONS:
            if data[name] is None:
                del data[name]
        return data

    def replace(self, path: str, value: Any) -> ControllerParams:
        """A copy with one nested field changed, e.g. ``params.replace("evade.weight", 3.0)`` (`with_field`)."""
        return with_field(self, path, value)

    def get(self, path: str) -> Any:
        """The value of one nested field, e.g. ``params.get("evade.weight")`` (`field_value`)."""
        return field_value(self, path)


def _field_names(obj) -> list[str]:
    return [item.name for item in dataclasses.fields(obj)]


def field_value(obj, path: str) -> Any:
    """The value of a dotted field path of nested dataclasses, e.g. ``field_value(params, "evade.weight")``;
    ValueError naming the path and the fields there are."""
    value = obj
    for depth, part in enumerate(path.split(".")):
        if not dataclasses.is_dataclass(value) or part not in _field_names(value):
            where = ".".join(path.split(".")[:depth]) or type(obj).__name__
            known = ", ".join(_field_names(value)) if dataclasses.is_dataclass(value) else f"none ({value!r})"
            raise ValueError(f"unknown field {path!r}: {where} has the fields {known}")
        value = getattr(value, part)
    return value


def with_field(obj, path: str, value: Any):
    """A copy of nested frozen dataclasses with one dotted field replaced, each rebuilt with `dataclasses.replace`
    (so every level checks its values); ValueError naming an unknown path."""
    head, _, rest = path.partition(".")
    field_value(obj, head)  # an unknown name raises, naming the known ones
    if not rest:
        return dataclasses.replace(obj, **{head: value})
    child = getattr(obj, head)
    if child is None:
        raise ValueError(f"{type(obj).__name__}.{head} is None: {path!r} has nothing to set (a preset that has a "
                         f"{head!r} section sets it)")
    field_value(child, rest)
    return dataclasses.replace(obj, **{head: with_field(child, rest, value)})


def _int(value: Any) -> bool:
    return is_integer(value)


_OPTIONAL_SECTIONS = {"physical": PhysicalParams}
"""ControllerParams fields that are None unless a preset gives them (then built from their mapping)."""

RETIRED = {("ControllerParams.physical", "escape_distance"): 0.0}
"""Fields that are gone, each with the value that turned it off: files written while it existed (study folders,
saved presets) still load when they hold that value, and any other value is an error naming the field.
escape_distance (d_esc, an action inside the clearance could also end further away when held over d_esc) was an
experiment that was not kept (docs/comparison.md, commit 285593b)."""


def without_retired(data: Any) -> Any:
    """`data` (any nesting of dicts and lists, e.g. a study's design) with every RETIRED field at its off value
    removed from the sections that hold it, so that a record written while the field existed compares equal to
    one written now. Other values are kept (loading them is the error `_from_dict` names)."""
    if isinstance(data, list):
        return [without_retired(item) for item in data]
    if not isinstance(data, dict):
        return data
    out = {key: without_retired(value) for key, value in data.items()}
    for (section, name), off in RETIRED.items():
        key = section.rsplit(".", 1)[-1]
        if isinstance(out.get(key), dict) and out[key].get(name, object()) == off:
            out[key] = {k: v for k, v in out[key].items() if k != name}
    return out


def _from_dict(cls, data: dict[str, Any], where: str):
    if not isinstance(data, dict):
        raise ValueError(f"{where} must be a mapping; got {type(data).__name__}")
    fields = {f.name: f for f in dataclasses.fields(cls)}
    for (section, name), off in RETIRED.items():
        if section == where and name in data:
            if data[name] != off:
                raise ValueError(f"{where}.{name} was removed; only its off value {off!r} still loads, got "
                                 f"{data[name]!r}")
            data = {key: value for key, value in data.items() if key != name}
    unknown = sorted(set(data) - set(fields))
    if unknown:
        raise ValueError(f"unknown key(s) {unknown} in {where}; allowed: {sorted(fields)}")
    kwargs = {}
    for name, value in data.items():
        default = fields[name].default_factory() if fields[name].default_factory is not dataclasses.MISSING \
            else fields[name].default
        if cls is ControllerParams and name in _OPTIONAL_SECTIONS:
            kwargs[name] = None if value is None else _from_dict(_OPTIONAL_SECTIONS[name], value, f"{where}.{name}")
        elif dataclasses.is_dataclass(default):
            kwargs[name] = _from_dict(type(default), value, f"{where}.{name}")
        elif isinstance(default, str):
            if not isinstance(value, str):
                raise ValueError(f"{where}.{name} must be a string; got {value!r}")
            kwargs[name] = value
        elif isinstance(default, bool):
            if not isinstance(value, bool):
                raise ValueError(f"{where}.{name} must be true or false; got {value!r}")
            kwargs[name] = value
        elif isinstance(default, int):
            if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value) \
                    or value != int(value):
                raise ValueError(f"{where}.{name} must be an integer; got {value!r}")
            kwargs[name] = int(value)
        else:
            if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
                raise ValueError(f"{where}.{name} must be a finite number; got {value!r}")
            kwargs[name] = float(value)
    return cls(**kwargs)


PAPER_PRESET = "baseline"
"""The controller preset for the paper's trucks: its baseline, literally (`ControllerParams()`)."""
VEHICLE_PRESET = "baggage-tractor"
"""The controller preset for physical vehicle presets (baggage tractors): the baseline with a one-wheelbase
path-follower lookahead (f_C = 1.0)."""


PRESET_DIR = Path(__file__).parent / "data" / "presets"


def load_preset(name_or_path: str | Path) -> ControllerParams:
    """Load controller parameters: "baseline", a preset name under pj_core/data/presets, or a JSON file."""
    if str(name_or_path) == PAPER_PRESET:
        return ControllerParams()
    path = Path(name_or_path)
    if not path.suffix:
        path = PRESET_DIR / f"{name_or_path}.json"
    if not path.is_file():
        known = sorted(p.stem for p in PRESET_DIR.glob("*.json")) + [PAPER_PRESET]
        raise ValueError(f"unknown preset {str(name_or_path)!r}: no file {path}; known presets: {known}")
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except UnicodeDecodeError as error:
        raise ValueError(f"preset file {path} is not UTF-8 text (byte {error.start}: {error.reason})") from None
    except json.JSONDecodeError as error:
        raise ValueError(f"preset file {path} is not valid JSON: {error}") from None
    if not isinstance(data, dict):
        raise ValueError(f"preset file {path} must hold a JSON object; got {type(data).__name__}")
    data.pop("description", None)
    return ControllerParams.from_dict(data)


def default_preset(vehicle_presets: Iterable[str | None] = ()) -> str:
    """The controller preset a command runs when none is named (`--params`): the preset for the vehicles simulated.

    vehicle_presets: each HAV's physical vehicle preset (`HAVTask.preset`), None for a HAV given by its lengths
    alone; none at all for the paper's random scenarios. The paper's trucks (no vehicle preset: random scenarios,
    the swarm, Avoid-Jack and parameter studies) get PAPER_PRESET, `baseline`; a scene with any physical vehicle
    preset (the shipped baggage-tractor scenes, random baggage fleets) gets VEHICLE_PRESET, `baggage-tractor`:
    the literal baseline's lookahead (f_C = 0.2) puts a 1.8 m tractor into a steering limit cycle in physics
    (docs/comparison.md, pj_core/data/presets/baggage-tractor.json).
    """
    return VEHICLE_PRESET if any(name is not None for name in vehicle_presets) else PAPER_PRESET


def save_preset(params: ControllerParams, path: str | Path, description: str = "") -> None:
    data = {"description": description, **params.to_dict()} if description else params.to_dict()
    Path(path).write_text(json.dumps(data, indent=2, allow_nan=False) + "\n")
