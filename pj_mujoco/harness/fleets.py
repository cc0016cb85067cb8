"""Random fleets of physical vehicles: the paper's random scenarios (5.1) with baggage tractors (issue 14).

The paper draws each HAV's geometry at random (truck wheelbases of 2-12 m); a physics run needs vehicles
that exist as MuJoCo models. `random_fleet_scenario` keeps the paper's placement and swaps the geometry
draw for a draw among vehicle presets:

    presets  each HAV's vehicle preset uniform among `vehicle_presets` (one `rng.integers` per HAV)
    poses    `pj_core.scenario_random.place_fleet` with the same rng: the square of edge d_torus for
             density ρ (d_torus² = Σ π d_i² / ρ, paper 5.1), starts and each goal set uniform in it with
             headings uniform in [−π, π), no footprint overlap among starts nor among a goal set
    world    a plane (the physics scene has no torus); the square only places the poses

The same seed gives the same scenario bit for bit.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence

import numpy as np

from pj_core.scenario import Scenario
from pj_core.scenario_random import MAX_SEED, place_fleet
from pj_mujoco.model.vehicle_spec import preset, to_hav_geometry

BAGGAGE_PRESETS = ("baggage-1cart", "baggage-2cart", "baggage-3cart", "baggage-4cart")
"""The baggage tractors with 1-4 carts (`pj_mujoco.model.vehicle_spec.PRESETS`)."""


def random_fleet_scenario(n_havs: int, density: float, seed: int, vehicle_presets: Sequence[str] = BAGGAGE_PRESETS,
                          n_goals: int = 2) -> Scenario:
    """A random plane scenario of `n_havs` physical vehicles (module docstring)."""
    if not (isinstance(n_havs, int | np.integer) and not isinstance(n_havs, bool) and n_havs >= 1):
        raise ValueError(f"n_havs must be an integer >= 1; got {n_havs!r}")
    if not (isinstance(seed, int | np.integer) and not isinstance(seed, bool) and 0 <= seed <= MAX_SEED):
        raise ValueError(f"seed must be an integer in [0, 2**63 − 1]; got {seed!r}")
    vehicle_presets = tuple(vehicle_presets)
    if not vehicle_presets:
        raise ValueError("vehicle_presets is empty; name at least one vehicle preset, e.g. baggage-2cart")
    specs = {name: preset(name) for name in vehicle_presets}  # an unknown name raises, listing the known ones
    rng = np.random.default_rng(seed)
    chosen = [vehicle_presets[int(rng.integers(len(vehicle_presets)))] for _ in range(n_havs)]
    geometries = [to_hav_geometry(specs[name]) for name in chosen]
    name = f"fleet-n{n_havs}-rho{density:g}-seed{seed}"
    scenario = place_fleet(geometries, density, "plane", rng, n_goals, name=name, seed=int(seed))
    havs = tuple(dataclasses.replace(hav, preset=chosen[i], name=f"hav{i}-{chosen[i]}")
                 for i, hav in enumerate(scenario.havs))
    return dataclasses.replace(scenario, havs=havs)
