"""Scenarios: which HAVs drive where, in which world (paper 3.4 and 5.1).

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

This module is the data; `pj_core.scenario_random` draws random scenarios (paper 5.1) and
`pj_core.scenario_io` reads and writes scenario files.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from pj_core.vehicle import MAX_TRAILERS, HAVGeometry, pad_lengths
from pj_core.world import MAX_COORDINATE, World

Pose = tuple[float, float, float]
"""(x [m], y [m], heading [rad]) of a truck's rear axle in the world frame."""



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

    Checked when built: poses finite with |x|, |y| <= MAX_COORDINATE, and no potential collision (eq. 5,
    ‖p_i − p_h‖ ≤ d_i + d_h) among the starts, nor among the goals of the same index.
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
        return pad_lengths([hav.geometry for hav in self.havs], n_trailers, fill)[0]

    def trailer_mask(self, n_trailers: int = MAX_TRAILERS) -> np.ndarray:
        """(H, n_trailers) bool: [i, j−1] is True where HAV i has trailer j, i.e. joint δ_j is real."""
        self._check_width(n_trailers)
        return pad_lengths([hav.geometry for hav in self.havs], n_trailers)[1]

    def _check_width(self, n_trailers: int) -> None:
        if not (isinstance(n_trailers, int | np.integer) and self.max_trailers <= n_trailers):
            raise ValueError(
                f"n_trailers must be an integer ≥ the scenario's max_trailers = {self.max_trailers}; "
                f"got {n_trailers!r}"
            )


# --- helpers: poses -------------------------------------------------------------------------------


def perturb_start(scenario: Scenario, distance: float, rng: np.random.Generator, hav: int = 0,
                  tries: int = 16) -> Scenario:
    """The scenario with HAV `hav`'s start moved by `distance` [m] in a direction θ drawn uniformly in [−π, π)
    from `rng`, its heading and everything else unchanged (the chaos ceiling's perturbation: how often a
    simulator agrees with itself when a start moves by about a model's error). A direction that would make the
    starts overlap is drawn again (up to `tries` times; then ValueError). distance 0 gives the same poses bit
    for bit (x + 0·cos θ = x).
    """
    if not (math.isfinite(distance) and distance >= 0):
        raise ValueError(f"perturb_start distance must be a finite number >= 0 m; got {distance!r}")
    if not 0 <= hav < scenario.n_havs:
        raise ValueError(f"perturb_start hav must be in [0, {scenario.n_havs - 1}]; got {hav!r}")
    x, y, heading = scenario.havs[hav].start
    for _ in range(tries):
        theta = float(rng.uniform(-math.pi, math.pi))
        moved = HAVTask(scenario.havs[hav].geometry, (x + distance * math.cos(theta), y + distance * math.sin(theta),
                                                      heading), scenario.havs[hav].goals, scenario.havs[hav].name,
                        scenario.havs[hav].preset)
        try:
            return dataclasses.replace(scenario, havs=(*scenario.havs[:hav], moved, *scenario.havs[hav + 1:]))
        except ValueError:  # the moved start overlaps another: another direction
            continue
    raise ValueError(f"perturb_start: no direction within {tries} tries moves havs[{hav}] by {distance} m without "
                     "an overlap")


def _as_pose(pose: Any, where: str) -> Pose:
    try:
        values = tuple(float(value) for value in pose)
    except (TypeError, ValueError, OverflowError):
        raise ValueError(f"{where} must be (x, y, heading) finite numbers; got {pose!r}") from None
    if len(values) != 3:
        raise ValueError(f"{where} must be (x [m], y [m], heading [rad]); got {len(values)} values: {pose!r}")
    return values  # type: ignore[return-value]


def _check_finite(pose: Pose, where: str) -> None:
    for j, value in enumerate(pose):
        if math.isnan(value):
            raise ValueError(f"{where}[{j}] is NaN; poses must be finite")
        if math.isinf(value):
            raise ValueError(f"{where}[{j}] is {value}; poses must be finite")
        if j < 2 and abs(value) > MAX_COORDINATE:
            raise ValueError(f"{where}[{j}] ({'xy'[j]}) is {value!r} m; |x| and |y| must be <= {MAX_COORDINATE:g} m")


def _label(hav: HAVTask) -> str:
    return f" ({hav.name!r})" if hav.name else ""
