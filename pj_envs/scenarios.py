"""The environments' random scenarios: baggage trains of vehicle presets on a plane (every simulator can run them).

`FleetDraw` draws one at every reset with the testbed's one random-fleet generator
(`pj_mujoco.harness.fleets.random_fleet`: the paper's placement, each HAV the kinematic model of its physical
preset so that the physics scene can build it).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pj_core.checks import require
from pj_core.scenario import Scenario
from pj_mujoco.harness.fleets import random_fleet
from pj_mujoco.model.vehicle_spec import DEFAULT_PRESET, preset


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
