"""Random scenarios after paper 5.1.

One `np.random.default_rng(seed)` drives everything, in this order: the N_H geometries
(`random_hav_geometry`, HAV by HAV), then the start poses, then each goal set. The same seed therefore
gives the same scenario bit for bit, on every platform numpy's PCG64 runs on.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from pj_core.checks import is_integer_like
from pj_core.scenario import HAVTask, Scenario
from pj_core.vehicle import MAX_TRAILERS, HAVGeometry
from pj_core.world import MAX_COORDINATE, World

TRAILER_COUNT_SIGMA = 3.0
"""σ [-] of the Rayleigh distribution the trailer count N_i is drawn from (paper 5.1)."""

TRUCK_WHEELBASE_MIXTURE = ((0.5, 4.0, 0.6), (0.5, 10.7, 1.2))
"""(weight, μ [m], σ [m]) of each Gaussian in the truck wheelbase mixture l0 (paper 5.1)."""

WHEELBASE_RANGE = (2.0, 12.0)
"""[low, high) [m] of every random wheelbase, truck and trailer (paper 5.1)."""

MAX_SEED = 2**63 - 1
"""Largest scenario seed: numpy takes any seed >= 0, a study part stores it as an int64."""


class PlacementError(ValueError, RuntimeError):
    """The fleet's footprints cannot be placed apart at this density (a ValueError: `pj` says it in one line;
    a RuntimeError, as it was before, for callers that catch that)."""


SAMPLING_BATCH = 64
"""Candidate positions drawn per vectorized rejection step (only changes speed, never the result's law)."""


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
    """A random scenario after paper 5.1, the same for the same arguments, bit for bit.

    n_havs   N_H ≥ 1 HAVs from `random_hav_geometry`
    density  ρ in (0, 1): sets the square's edge d_torus = torus_size(radii, ρ) [m]
    world    "torus" (World("torus", d_torus)) or "plane" (World("plane", d_torus): no walls, the size
             is kept for reference)
    seed     seed of the one np.random.default_rng that draws everything
    n_goals  goal sets (the paper: 2)

    Poses: positions uniform in [0, d_torus)², headings uniform in [−π, π). Placement is sequential
    rejection: HAV by HAV, a position is redrawn until its footprint clears those already placed
    (minimum image on the torus, plain distance on the plane); a HAV that finds no room in `max_tries`
    draws restarts the whole pose set, and after `max_restarts` restarts a `PlacementError` (a ValueError and
    a RuntimeError) names the density and the square that could not hold the fleet.
    Starts, then each goal set, are placed independently of one another.
    """
    if not (is_integer_like(n_havs) and n_havs >= 1):
        raise ValueError(f"n_havs must be an integer ≥ 1; got {n_havs!r}")
    _check_density(density)
    if world not in ("plane", "torus"):
        raise ValueError(f"world must be 'plane' or 'torus'; got {world!r}")
    if not (is_integer_like(n_goals) and n_goals >= 1):
        raise ValueError(f"n_goals must be an integer ≥ 1; got {n_goals!r}")
    if not (is_integer_like(seed) and 0 <= seed <= MAX_SEED):
        raise ValueError(f"seed must be an integer in [0, 2**63 − 1]; got {seed!r}")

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
    size = torus_size(radii, density)
    if size > MAX_COORDINATE:
        raise ValueError(f"density {density!r} with {len(radii)} HAVs needs a {size:.3g} m square, larger than "
                         f"the {MAX_COORDINATE:g} m allowed (pj_core.world.MAX_COORDINATE); raise the density")
    the_world = World(world, size=size)
    sample = dict(rng=rng, world=the_world, radii=radii, max_tries=max_tries, max_restarts=max_restarts)
    try:
        starts = _sample_poses(what="starts", **sample)
        goal_sets = [_sample_poses(what=f"goals[{k}]", **sample) for k in range(n_goals)]
    except PlacementError as error:
        raise PlacementError(f"cannot place {len(radii)} HAVs at density {density:g}: {error}") from None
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
    raise PlacementError(
        f"no non-overlapping {what} for {n} footprints in the {size:.1f} m square ({world.kind}) after "
        f"{max_restarts} restarts of {max_tries} draws per HAV; lower the density or the number of HAVs"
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
