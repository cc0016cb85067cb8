"""Scenarios: which HAVs drive where, in which world (paper 3.4 and 5.1; SPEC 5).

A scenario is a world and a tuple of HAV tasks. Each task is a HAV geometry, a start pose of the
truck's rear axle (trailers aligned behind it) and consecutive goal poses for the same axle (the paper
uses two: when all HAVs have reached their first goal, all get their second, final one).

Symbols (paper -> code):
    N_H            Scenario.n_havs                 number of HAVs
    N_i            HAVGeometry.n_trailers          trailers of HAV i, 1..10
    l_i^0, l_i^j   HAVGeometry.lengths             wheelbases [m]
    d_i            Scenario.radii[i]               footprint radius max(l0, Σ lj) [m], eq. 5
    ρ              density                         Σ π d_i² / d_torus², the share of the square covered
    d_torus        torus_size(...), World.size     edge of the square scenarios are drawn in [m]

Random scenarios (SPEC 5): one `np.random.default_rng(seed)` drives everything, in this order: the
N_H geometries (`random_hav_geometry`, HAV by HAV), then the start poses, then each goal set. The same
seed therefore gives the same scenario bit for bit, on every platform numpy's PCG64 runs on.

Files are JSON; headings are degrees there and radians everywhere inside:

    {"name": "crossing-two",
     "world": {"kind": "plane", "size": null},
     "havs": [{"name": "a", "preset": "baggage-2cart", "lengths": [1.8, 1.3, 2.4, 1.3, 2.4],
               "start": {"x": -30, "y": 0, "heading_deg": 0},
               "goals": [{"x": 30, "y": 0, "heading_deg": 0}, {"x": -30, "y": 0, "heading_deg": 180}]}]}

A HAV may give "preset" without "lengths"; pj_core then needs a `resolve_preset` callable (the MuJoCo
side has one) to turn the preset name into lengths. A degree value in a file converts back to the same
radian value to within a few ulp, not always bit for bit (180/π is not exact in binary).
"""

from __future__ import annotations

import dataclasses
import json
import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from pj_core.vehicle import MAX_TRAILERS, HAVGeometry
from pj_core.world import World

Pose = tuple[float, float, float]
"""(x [m], y [m], heading [rad]) of a truck's rear axle in the world frame."""

PresetResolver = Callable[[str], Sequence[float]]
"""Turns a vehicle preset name (e.g. "baggage-2cart") into its kinematic lengths (l0, l1, ..., lN) [m]."""

SCENARIO_DIR = Path(__file__).parent / "data" / "scenarios"
"""Hand-crafted scenario files shipped with pj_core (e.g. crossing-two.json)."""

TRAILER_COUNT_SIGMA = 3.0
"""σ [-] of the Rayleigh distribution the trailer count N_i is drawn from (paper 5.1)."""

TRUCK_WHEELBASE_MIXTURE = ((0.5, 4.0, 0.6), (0.5, 10.7, 1.2))
"""(weight, μ [m], σ [m]) of each Gaussian in the truck wheelbase mixture l0 (paper 5.1)."""

WHEELBASE_RANGE = (2.0, 12.0)
"""[low, high) [m] of every random wheelbase, truck and trailer (paper 5.1)."""

SAMPLING_BATCH = 64
"""Candidate positions drawn per vectorized rejection step (only changes speed, never the result's law)."""


# --- the data -------------------------------------------------------------------------------------


@dataclass(frozen=True)
class HAVTask:
    """One HAV and what it has to do.

    geometry  -                      wheelbases l0..lN
    start     (x, y, Θ) [m, m, rad]  truck rear axle and heading at t = 0; trailers aligned behind it
    goals     ((x, y, Θ), ...)       consecutive goal poses for the same axle
    name      -                      label for logs and error messages
    preset    -                      name of a physical vehicle preset (used by pj_mujoco; stored only)
    """

    geometry: HAVGeometry
    start: Pose
    goals: tuple[Pose, ...]
    name: str = ""
    preset: str | None = None

    def __post_init__(self) -> None:
        if not isinstance(self.geometry, HAVGeometry):
            raise TypeError(f"HAVTask.geometry must be a HAVGeometry; got {type(self.geometry).__name__}")
        object.__setattr__(self, "start", _as_pose(self.start, "HAVTask.start"))
        goals = tuple(_as_pose(goal, f"HAVTask.goals[{k}]") for k, goal in enumerate(self.goals))
        object.__setattr__(self, "goals", goals)
        if not isinstance(self.name, str):
            raise TypeError(f"HAVTask.name must be a str; got {self.name!r}")
        if self.preset is not None and not isinstance(self.preset, str):
            raise TypeError(f"HAVTask.preset must be a str or None; got {self.preset!r}")


@dataclass(frozen=True)
class Scenario:
    """A world and the HAVs' tasks in it.

    world  -              plane or torus (distances by minimum image on the torus)
    havs   (H,) HAVTask   at least one; every HAV has the same number of goals (≥ 1)
    name   -              label
    seed   -              the seed of `random_scenario` that made it, None for hand-crafted ones
    description  -        free text: what the scenario is for

    Checked when built: poses finite, and no potential collision (eq. 5, ‖p_i − p_h‖ ≤ d_i + d_h)
    among the starts, nor among the goals of the same index.
    """

    world: World
    havs: tuple[HAVTask, ...]
    name: str = ""
    seed: int | None = None
    description: str = ""

    def __post_init__(self) -> None:
        if not isinstance(self.world, World):
            raise TypeError(f"Scenario.world must be a World; got {type(self.world).__name__}")
        havs = tuple(self.havs)
        object.__setattr__(self, "havs", havs)
        if not havs:
            raise ValueError("Scenario.havs needs at least one HAV; got none")
        for i, hav in enumerate(havs):
            if not isinstance(hav, HAVTask):
                raise TypeError(f"Scenario.havs[{i}] must be a HAVTask; got {type(hav).__name__}")
        n_goals = len(havs[0].goals)
        for i, hav in enumerate(havs):
            if not hav.goals:
                raise ValueError(f"havs[{i}].goals is empty; every HAV needs at least one goal")
            if len(hav.goals) != n_goals:
                raise ValueError(
                    f"havs[{i}] has {len(hav.goals)} goals but havs[0] has {n_goals}; "
                    "all HAVs need the same number of goals"
                )
        for i, hav in enumerate(havs):
            _check_finite(hav.start, f"havs[{i}].start")
            for k, goal in enumerate(hav.goals):
                _check_finite(goal, f"havs[{i}].goals[{k}]")
        self._check_no_overlap(self.starts[:, :2], "their starts")
        for k in range(n_goals):
            self._check_no_overlap(self.goals[:, k, :2], f"goals[{k}]")

    def _check_no_overlap(self, positions: np.ndarray, what: str) -> None:
        """Raise on the first pair (i < h) with ‖p_i − p_h‖ ≤ d_i + d_h (eq. 5)."""
        distance = self.world.distance(positions[:, None, :], positions[None, :, :])
        allowed = self.radii[:, None] + self.radii[None, :]
        clash = np.triu(distance <= allowed, k=1)
        if clash.any():
            i, h = (int(index) for index in np.argwhere(clash)[0])
            raise ValueError(
                f"havs[{i}]{_label(self.havs[i])} and havs[{h}]{_label(self.havs[h])} overlap at {what}: "
                f"rear axles {distance[i, h]:.3f} m apart, footprints need more than {allowed[i, h]:.3f} m "
                f"(d_{i} + d_{h} = {self.radii[i]:.3f} + {self.radii[h]:.3f}, eq. 5)"
            )

    # --- views as arrays ---

    @property
    def n_havs(self) -> int:
        """N_H: number of HAVs."""
        return len(self.havs)

    @property
    def n_goals(self) -> int:
        """Goals per HAV (the same for all)."""
        return len(self.havs[0].goals)

    @property
    def max_trailers(self) -> int:
        """max_i N_i: the most trailers any HAV of the scenario tows."""
        return max(hav.geometry.n_trailers for hav in self.havs)

    @property
    def radii(self) -> np.ndarray:
        """(H,) footprint radii d_i [m], eq. 5."""
        return np.array([hav.geometry.collision_radius for hav in self.havs])

    @property
    def starts(self) -> np.ndarray:
        """(H, 3) start poses (x, y, Θ) [m, m, rad]."""
        return np.array([hav.start for hav in self.havs], dtype=float)

    @property
    def goals(self) -> np.ndarray:
        """(H, G, 3) goal poses (x, y, Θ) [m, m, rad]; goals[:, k] is the k-th goal set."""
        return np.array([hav.goals for hav in self.havs], dtype=float)

    def lengths_padded(self, fill: float = 1.0, n_trailers: int = MAX_TRAILERS) -> np.ndarray:
        """(H, n_trailers + 1) wheelbases l0..l_{n_trailers} [m]; slots past a HAV's N_i hold `fill`.

        The default width is MAX_TRAILERS (11 columns); pass n_trailers=scenario.max_trailers to trim.
        pj_core.kinematics integrates padded slots, so keep `fill` a positive length there.
        """
        self._check_width(n_trailers)
        padded = np.full((self.n_havs, n_trailers + 1), float(fill))
        for i, hav in enumerate(self.havs):
            padded[i, : len(hav.geometry.lengths)] = hav.geometry.lengths
        return padded

    def trailer_mask(self, n_trailers: int = MAX_TRAILERS) -> np.ndarray:
        """(H, n_trailers) bool: [i, j−1] is True where HAV i has trailer j, i.e. joint δ_j is real."""
        self._check_width(n_trailers)
        counts = np.array([hav.geometry.n_trailers for hav in self.havs])
        return np.arange(1, n_trailers + 1)[None, :] <= counts[:, None]

    def _check_width(self, n_trailers: int) -> None:
        if not (isinstance(n_trailers, int | np.integer) and self.max_trailers <= n_trailers):
            raise ValueError(
                f"n_trailers must be an integer ≥ the scenario's max_trailers = {self.max_trailers}; "
                f"got {n_trailers!r}"
            )

    def with_name(self, name: str) -> Scenario:
        """A copy with another name."""
        return dataclasses.replace(self, name=name)

    # --- files ---

    def to_dict(self) -> dict[str, Any]:
        """The file form (module docstring): headings in degrees, plain JSON types."""
        data: dict[str, Any] = {"name": self.name}
        if self.description:
            data["description"] = self.description
        if self.seed is not None:
            data["seed"] = self.seed
        data["world"] = self.world.to_dict()
        data["havs"] = [_hav_to_dict(hav) for hav in self.havs]
        return data

    @classmethod
    def from_dict(cls, data: Any, resolve_preset: PresetResolver | None = None) -> Scenario:
        """Build and validate a scenario from its file form; ValueError names the offending field.

        resolve_preset: turns a preset name into lengths, for HAVs that give "preset" but no "lengths".
        """
        _check_keys(data, "scenario", required=("world", "havs"), optional=("name", "seed", "description"))
        name = _string(data.get("name", ""), "name")
        description = _string(data.get("description", ""), "description")
        seed = data.get("seed")
        if seed is not None and not (isinstance(seed, int) and not isinstance(seed, bool)):
            raise ValueError(f"seed must be an integer or null; got {seed!r}")
        world = _world_from_dict(data["world"])
        havs_data = data["havs"]
        if not isinstance(havs_data, list) or not havs_data:
            raise ValueError(f"havs must be a non-empty list of HAVs; got {havs_data!r}")
        havs = tuple(_hav_from_dict(hav, f"havs[{i}]", resolve_preset) for i, hav in enumerate(havs_data))
        return cls(world=world, havs=havs, name=name, seed=seed, description=description)


def save_scenario(scenario: Scenario, path: str | Path) -> None:
    """Write `scenario` as a readable JSON file (one HAV field per line)."""
    Path(path).write_text(_format_json(scenario.to_dict()), encoding="utf-8")


def load_scenario(path: str | Path, resolve_preset: PresetResolver | None = None) -> Scenario:
    """Read and validate a scenario file. Every problem is a one-line ValueError that starts with the path.

    JSON's non-standard NaN / Infinity literals are refused (the message names the field); so are
    unknown keys, missing keys, bad lengths (via HAVGeometry) and overlapping footprints.
    """
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as error:
        raise ValueError(f"{path}: cannot read scenario file ({error.strerror or error})") from error
    try:
        data = json.loads(text, parse_constant=_JSONConstant)
        return Scenario.from_dict(data, resolve_preset=resolve_preset)
    except json.JSONDecodeError as error:
        where = f"line {error.lineno} column {error.colno}"
        raise ValueError(f"{path}: invalid JSON at {where}: {error.msg}") from None
    except (ValueError, TypeError) as error:
        message = " ".join(str(error).split())
        raise ValueError(f"{path}: {message}") from None


# --- random scenarios (SPEC 5, paper 5.1) ---------------------------------------------------------


def random_hav_geometry(rng: np.random.Generator) -> HAVGeometry:
    """A random HAV after paper 5.1, drawn from `rng` in this order:

    N_i   trailer count: x ~ Rayleigh(σ = 3), N_i = x rounded to the nearest integer (np.rint; a tie
          has probability 0); values outside {1..10} are resampled. So P(N_i = k) ∝ F(k + ½) − F(k − ½)
          with the Rayleigh CDF F(x) = 1 − exp(−x² / 2σ²), k = 1..10.
    l0    truck wheelbase [m] from the mixture ½ N(4, 0.6²) + ½ N(10.7, 1.2²) truncated to [2, 12):
          a draw (component, then value) outside the range is redone whole, so the result is the
          mixture's density restricted to [2, 12) and renormalized.
    lj    each trailer wheelbase [m] uniform in [2, 12), independently.
    """
    n_trailers = _trailer_count(rng)
    truck = _truck_wheelbase(rng)
    low, high = WHEELBASE_RANGE
    trailers = rng.uniform(low, high, size=n_trailers)
    return HAVGeometry(lengths=(truck, *(float(length) for length in trailers)))


def _trailer_count(rng: np.random.Generator) -> int:
    while True:
        count = int(np.rint(rng.rayleigh(TRAILER_COUNT_SIGMA)))
        if 1 <= count <= MAX_TRAILERS:
            return count


def _truck_wheelbase(rng: np.random.Generator) -> float:
    low, high = WHEELBASE_RANGE
    (weight_1, mean_1, sigma_1), (_, mean_2, sigma_2) = TRUCK_WHEELBASE_MIXTURE
    while True:
        if rng.random() < weight_1:
            length = rng.normal(mean_1, sigma_1)
        else:
            length = rng.normal(mean_2, sigma_2)
        if low <= length < high:
            return float(length)


def torus_size(radii: Sequence[float] | np.ndarray, density: float) -> float:
    """d_torus [m] with d_torus² = (1/ρ) Σ_i π d_i² (paper 5.1).

    radii: (H,) footprint radii d_i [m]; density ρ in (0, 1).
    """
    _check_density(density)
    radii = np.asarray(radii, dtype=float)
    if radii.ndim != 1 or radii.size == 0 or not (np.all(np.isfinite(radii)) and np.all(radii > 0)):
        raise ValueError(f"radii must be a non-empty 1-D array of finite lengths > 0 m; got {radii!r}")
    return math.sqrt(float(np.sum(np.pi * radii**2)) / density)


def random_scenario(
    n_havs: int,
    density: float,
    world: str = "torus",
    seed: int = 0,
    n_goals: int = 2,
    *,
    max_tries: int = 10_000,
    max_restarts: int = 20,
) -> Scenario:
    """A random scenario after paper 5.1 / SPEC 5, the same for the same arguments, bit for bit.

    n_havs   N_H ≥ 1 HAVs from `random_hav_geometry`
    density  ρ in (0, 1): sets the square's edge d_torus = torus_size(radii, ρ) [m]
    world    "torus" (World("torus", d_torus)) or "plane" (World("plane", d_torus): no walls, the size
             is kept for reference)
    seed     seed of the one np.random.default_rng that draws everything
    n_goals  goal sets (the paper: 2)

    Poses: positions uniform in [0, d_torus)², headings uniform in [−π, π). Placement is sequential
    rejection: HAV by HAV, a position is redrawn until its footprint clears those already placed
    (minimum image on the torus, plain distance on the plane); a HAV that finds no room in `max_tries`
    draws restarts the whole pose set, and after `max_restarts` restarts a RuntimeError is raised.
    Starts, then each goal set, are placed independently of one another.
    """
    if not (isinstance(n_havs, int | np.integer) and not isinstance(n_havs, bool) and n_havs >= 1):
        raise ValueError(f"n_havs must be an integer ≥ 1; got {n_havs!r}")
    _check_density(density)
    if world not in ("plane", "torus"):
        raise ValueError(f"world must be 'plane' or 'torus'; got {world!r}")
    if not (isinstance(n_goals, int | np.integer) and not isinstance(n_goals, bool) and n_goals >= 1):
        raise ValueError(f"n_goals must be an integer ≥ 1; got {n_goals!r}")
    if not (isinstance(seed, int | np.integer) and not isinstance(seed, bool) and seed >= 0):
        raise ValueError(f"seed must be an integer ≥ 0; got {seed!r}")

    rng = np.random.default_rng(seed)
    geometries = [random_hav_geometry(rng) for _ in range(n_havs)]
    name = f"random-{world}-n{n_havs}-rho{density:g}-seed{seed}"
    return place_fleet(geometries, density, world, rng, n_goals, name=name, seed=int(seed),
                       max_tries=max_tries, max_restarts=max_restarts)


def place_fleet(
    geometries: Sequence[HAVGeometry],
    density: float,
    world: str,
    rng: np.random.Generator,
    n_goals: int = 2,
    *,
    name: str = "",
    seed: int | None = None,
    max_tries: int = 10_000,
    max_restarts: int = 20,
) -> Scenario:
    """Starts and goal sets for given HAVs at density ρ, drawn as in `random_scenario`."""
    _check_density(density)
    radii = np.array([geometry.collision_radius for geometry in geometries])
    the_world = World(world, size=torus_size(radii, density))
    sample = dict(rng=rng, world=the_world, radii=radii, max_tries=max_tries, max_restarts=max_restarts)
    starts = _sample_poses(what="starts", **sample)
    goal_sets = [_sample_poses(what=f"goals[{k}]", **sample) for k in range(n_goals)]
    havs = tuple(
        HAVTask(
            geometry=geometry,
            start=tuple(starts[i]),
            goals=tuple(tuple(goal_set[i]) for goal_set in goal_sets),
            name=f"hav{i}",
        )
        for i, geometry in enumerate(geometries)
    )
    return Scenario(world=the_world, havs=havs, name=name, seed=seed)


def _sample_poses(
    rng: np.random.Generator, world: World, radii: np.ndarray, max_tries: int, max_restarts: int, what: str
) -> np.ndarray:
    """(H, 3) poses in [0, size)² × [−π, π), footprints apart (eq. 5), by sequential rejection."""
    n = len(radii)
    size = world.size
    for _ in range(max_restarts + 1):
        positions = np.empty((n, 2))
        for i in range(n):
            if not _place(rng, world, positions, radii, i, size, max_tries):
                break
        else:
            headings = rng.uniform(-np.pi, np.pi, size=n)
            return np.column_stack([positions, headings])
    raise RuntimeError(
        f"random_scenario: could not place {n} non-overlapping footprints for {what} in a "
        f"{size:.1f} m square ({world.kind}) after {max_restarts} restarts of {max_tries} draws per HAV; "
        "lower the density"
    )


def _place(
    rng: np.random.Generator, world: World, positions: np.ndarray, radii: np.ndarray, i: int, size: float,
    max_tries: int,
) -> bool:
    """Draw positions[i] until it clears positions[:i]; False after max_tries draws."""
    tries = 0
    while tries < max_tries:
        batch = min(SAMPLING_BATCH, max_tries - tries)
        candidates = rng.uniform(0.0, size, size=(batch, 2))
        distance = world.distance(candidates[:, None, :], positions[None, :i, :])
        free = np.all(distance > radii[i] + radii[:i], axis=1)
        if free.any():
            positions[i] = candidates[np.argmax(free)]
            return True
        tries += batch
    return False


def _check_density(density: float) -> None:
    if not (isinstance(density, int | float | np.floating) and 0 < density < 1):
        raise ValueError(f"density must be in (0, 1); got {density!r}")


# --- helpers: poses -------------------------------------------------------------------------------


def _as_pose(pose: Any, where: str) -> Pose:
    try:
        values = tuple(float(value) for value in pose)
    except (TypeError, ValueError):
        raise ValueError(f"{where} must be (x, y, heading) numbers; got {pose!r}") from None
    if len(values) != 3:
        raise ValueError(f"{where} must be (x [m], y [m], heading [rad]); got {len(values)} values: {pose!r}")
    return values  # type: ignore[return-value]


def _check_finite(pose: Pose, where: str) -> None:
    for j, value in enumerate(pose):
        if math.isnan(value):
            raise ValueError(f"{where}[{j}] is NaN; poses must be finite")
        if math.isinf(value):
            raise ValueError(f"{where}[{j}] is {value}; poses must be finite")


def _label(hav: HAVTask) -> str:
    return f" ({hav.name!r})" if hav.name else ""


# --- helpers: the file form -----------------------------------------------------------------------

_POSE_KEYS = ("x", "y", "heading_deg")


class _JSONConstant:
    """Stands in for a JSON NaN / Infinity literal so that the field check names where it was."""

    def __init__(self, name: str) -> None:
        self.name = name

    def __repr__(self) -> str:
        return self.name


def _check_keys(data: Any, where: str, required: tuple[str, ...], optional: tuple[str, ...] = ()) -> None:
    if not isinstance(data, Mapping):
        raise ValueError(f"{where} must be a JSON object; got {data!r}")
    allowed = sorted(required + optional)
    for key in data:
        if key not in allowed:
            raise ValueError(f"{where}: unknown key {key!r}; allowed: {allowed}")
    for key in required:
        if key not in data:
            raise ValueError(f"{where}: missing required key {key!r}")


def _number(value: Any, where: str) -> float:
    if isinstance(value, _JSONConstant):
        raise ValueError(f"{where} is the JSON literal {value.name}; every number must be finite")
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise ValueError(f"{where} must be a number; got {value!r}")
    value = float(value)
    if not math.isfinite(value):
        raise ValueError(f"{where} is {value}; every number must be finite")
    return value


def _string(value: Any, where: str) -> str:
    if not isinstance(value, str):
        raise ValueError(f"{where} must be a string; got {value!r}")
    return value


def _world_from_dict(data: Any) -> World:
    _check_keys(data, "world", required=("kind",), optional=("size",))
    kind = data["kind"]
    if kind not in ("plane", "torus"):
        raise ValueError(f"world.kind must be 'plane' or 'torus'; got {kind!r}")
    size = data.get("size")
    if size is not None:
        size = _number(size, "world.size")
    try:
        return World(kind=kind, size=size)
    except ValueError as error:
        raise ValueError(f"world: {error}") from None


def _pose_from_dict(data: Any, where: str) -> Pose:
    _check_keys(data, where, required=_POSE_KEYS)
    x, y, heading_deg = (_number(data[key], f"{where}.{key}") for key in _POSE_KEYS)
    return (x, y, math.radians(heading_deg))


def _pose_to_dict(pose: Pose) -> dict[str, float]:
    x, y, heading = pose
    return {"x": x, "y": y, "heading_deg": math.degrees(heading)}


def _hav_from_dict(data: Any, where: str, resolve_preset: PresetResolver | None) -> HAVTask:
    _check_keys(data, where, required=("start", "goals"), optional=("name", "lengths", "preset"))
    name = _string(data.get("name", ""), f"{where}.name")
    preset = data.get("preset")
    if preset is not None:
        preset = _string(preset, f"{where}.preset")
    if "lengths" in data:
        source = f"{where}.lengths"
        lengths = data["lengths"]
        if not isinstance(lengths, list):
            raise ValueError(f"{source} must be a list of wheelbases [m]; got {lengths!r}")
        lengths = [_number(length, f"{source}[{j}]") for j, length in enumerate(lengths)]
    elif preset is not None:
        source = f"{where}.lengths (from preset {preset!r})"
        if resolve_preset is None:
            raise ValueError(
                f"{where}: gives preset {preset!r} but no 'lengths', and no resolve_preset was passed "
                "to turn the preset into lengths"
            )
        try:
            lengths = tuple(resolve_preset(preset))
        except (KeyError, ValueError, TypeError) as error:
            raise ValueError(f"{where}.preset {preset!r} could not be resolved: {error}") from None
    else:
        raise ValueError(f"{where}: missing required key 'lengths' (or a 'preset' to resolve them from)")
    try:
        geometry = HAVGeometry(lengths=tuple(lengths))
    except (TypeError, ValueError) as error:
        raise ValueError(f"{source}: {error}") from None
    start = _pose_from_dict(data["start"], f"{where}.start")
    goals = data["goals"]
    if not isinstance(goals, list) or not goals:
        raise ValueError(f"{where}.goals must be a non-empty list of poses; got {goals!r}")
    goals = tuple(_pose_from_dict(goal, f"{where}.goals[{k}]") for k, goal in enumerate(goals))
    return HAVTask(geometry=geometry, start=start, goals=goals, name=name, preset=preset)


def _hav_to_dict(hav: HAVTask) -> dict[str, Any]:
    data: dict[str, Any] = {"name": hav.name}
    if hav.preset is not None:
        data["preset"] = hav.preset
    data["lengths"] = list(hav.geometry.lengths)
    data["start"] = _pose_to_dict(hav.start)
    data["goals"] = [_pose_to_dict(goal) for goal in hav.goals]
    return data


def _format_json(data: dict[str, Any]) -> str:
    """JSON with one top-level field per line and one line per HAV field (poses stay on one line)."""

    def dump(value: Any) -> str:
        return json.dumps(value, allow_nan=False, ensure_ascii=False)

    lines = ["{"]
    top = [(key, value) for key, value in data.items() if key != "havs"]
    for key, value in top:
        lines.append(f"  {dump(key)}: {dump(value)},")
    lines.append('  "havs": [')
    for i, hav in enumerate(data["havs"]):
        lines.append("    {")
        fields = list(hav.items())
        for j, (key, value) in enumerate(fields):
            comma = "," if j < len(fields) - 1 else ""
            if key == "goals":
                goals = ",\n".join(f"        {dump(goal)}" for goal in value)
                lines.append(f"      {dump(key)}: [\n{goals}\n      ]{comma}")
            else:
                lines.append(f"      {dump(key)}: {dump(value)}{comma}")
        lines.append("    }" + ("," if i < len(data["havs"]) - 1 else ""))
    lines.append("  ]")
    lines.append("}")
    return "\n".join(lines) + "\n"
