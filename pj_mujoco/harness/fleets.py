"""Random fleets of physical vehicles: the paper's random scenarios (5.1) with baggage tractors.

The paper draws each HAV's geometry at random (truck wheelbases of 2-12 m); a physics run needs vehicles that
exist as MuJoCo models. One generator keeps the paper's placement and takes the geometry from vehicle presets:

    random_fleet           the given presets, one per HAV, placed with the given numpy Generator (the
                           environments' draw at every reset)
    random_fleet_scenario  the presets themselves drawn uniformly among `vehicle_presets` from a seed (one
                           `rng.integers` per HAV), then placed by `random_fleet` with the same rng (the
                           validation study's fleets)

Placement (`pj_core.scenario_random.place_fleet`): the square of edge d_torus for density ρ (d_torus² = Σ π d_i²
/ ρ, paper 5.1), starts and each goal set uniform in it with headings uniform in [−π, π), no footprint overlap
among starts nor among a goal set; the world is a plane (the physics scene has no torus), the square only places
the poses. HAV i of preset P is named "hav{i}-{P}". The same seed gives the same scenario bit for bit.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence

import numpy as np

from pj_core.checks import is_integer_like
from pj_core.scenario import Scenario
from pj_core.scenario_random import MAX_SEED, place_fleet
from pj_mujoco.model.vehicle_spec import preset, to_hav_geometry

BAGGAGE_PRESETS = ("baggage-1cart", "baggage-2cart", "baggage-3cart", "baggage-4cart")
"""The baggage tractors with 1-4 carts (`pj_mujoco.model.vehicle_spec.PRESETS`)."""


def random_fleet(presets: Sequence[str], density: float, rng: np.random.Generator, n_goals: int = 1, *,
                 name: str | None = None, seed: int | None = None) -> Scenario:
    """A random plane scenario of the given vehicle presets (one per HAV) at density ρ, drawn from `rng`
    (module docstring); name: the scenario's (default "random-fleet-n{H}"), seed: recorded with it."""
    specs = {key: preset(key) for key in presets}  # an unknown name raises, listing the known ones
    geometries = [to_hav_geometry(specs[key]) for key in presets]
    scenario = place_fleet(geometries, density, "plane", rng, n_goals, name=name or f"random-fleet-n{len(presets)}",
                           seed=seed)
    havs = tuple(dataclasses.replace(hav, preset=key, name=f"hav{i}-{key}")
                 for i, (hav, key) in enumerate(zip(scenario.havs, presets, strict=True)))
    return dataclasses.replace(scenario, havs=havs)


def random_fleet_scenario(n_havs: int, density: float, seed: int, vehicle_presets: Sequence[str] = BAGGAGE_PRESETS,
                          n_goals: int = 2) -> Scenario:
    """A random plane scenario of `n_havs` vehicles drawn among `vehicle_presets` from `seed` (module docstring)."""
    if not (is_integer_like(n_havs) and n_havs >= 1):
        raise ValueError(f"n_havs must be an integer >= 1; got {n_havs!r}")
    if not (is_integer_like(seed) and 0 <= seed <= MAX_SEED):
        raise ValueError(f"seed must be an integer in [0, 2**63 − 1]; got {seed!r}")
    vehicle_presets = tuple(vehicle_presets)
    if not vehicle_presets:
        raise ValueError("vehicle_presets is empty; name at least one vehicle preset, e.g. baggage-2cart")
    for key in vehicle_presets:
        preset(key)  # an unknown name raises before any draw
    rng = np.random.default_rng(seed)
    chosen = [vehicle_presets[int(rng.integers(len(vehicle_presets)))] for _ in range(n_havs)]
    return random_fleet(chosen, density, rng, n_goals, name=f"fleet-n{n_havs}-rho{density:g}-seed{seed}",
                        seed=int(seed))
