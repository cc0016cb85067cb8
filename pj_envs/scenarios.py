"""The environments' random scenarios: baggage trains of vehicle presets on a plane (every simulator can run them).

Starts and goals are drawn as the paper's random scenarios are (`pj_core.scenario_random.place_fleet`: uniform
in the square of edge d_torus for density ρ, headings uniform, footprints apart), in a plane world, each HAV the
kinematic model of its physical preset so that the physics scene can build it.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from pj_core.checks import require
from pj_core.scenario import Scenario
from pj_core.scenario_random import place_fleet
from pj_mujoco.model.vehicle_spec import DEFAULT_PRESET, preset, to_hav_geometry


@dataclass(frozen=True)
class FleetDraw:
    """How an environment draws its scenario at every reset.

    presets  -    the vehicle preset of each HAV (their number is the fleet size N_H)
    density  ρ    [-]  Σ π d_i² / d², the share of the square of edge d the footprints cover, in (0, 1)
    n_goals  -    consecutive goals per HAV (all get the next once all have arrived)
    """

    presets: tuple[str, ...] = (DEFAULT_PRESET,)
    density: float = 0.05
    n_goals: int = 1

    def __post_init__(self) -> None:
        require(isinstance(self.presets, tuple) and len(self.presets) >= 1, "FleetDraw", "presets", self.presets,
                "a non-empty tuple of vehicle preset names")
        for name in self.presets:
            preset(name)  # ValueError naming the known presets
        require(isinstance(self.density, float | int) and 0 < self.density < 1, "FleetDraw", "density",
                self.density, "in (0, 1)")
        require(isinstance(self.n_goals, int) and self.n_goals >= 1, "FleetDraw", "n_goals", self.n_goals,
                "an integer >= 1")

    def __call__(self, rng: np.random.Generator) -> Scenario:
        return random_fleet(self.presets, self.density, rng, self.n_goals)


def random_fleet(presets: Sequence[str], density: float, rng: np.random.Generator, n_goals: int = 1) -> Scenario:
    """A random plane scenario of the given vehicle presets at density ρ (drawn from `rng`)."""
    geometries = [to_hav_geometry(preset(name)) for name in presets]
    scenario = place_fleet(geometries, density, "plane", rng, n_goals, name=f"random-fleet-n{len(presets)}")
    havs = tuple(dataclasses.replace(hav, preset=name, name=f"{name}-{i}")
                 for i, (hav, name) in enumerate(zip(scenario.havs, presets, strict=True)))
    return dataclasses.replace(scenario, havs=havs)
