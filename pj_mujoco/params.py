"""How the physics side runs: the physics scene's parameters and the comparison's judge (no MuJoCo import).

Every default of the physics side is stated here once; `pj compare`, `pj identify`, `pj mjcf`, `pj swept-path`, the MJCF
generator and the docs read it from here.
"""

from __future__ import annotations

from dataclasses import dataclass

from pj_core.checks import is_integer, require, require_positive
from pj_core.run import RunParams

MAX_TIMESTEP = 0.1
"""Largest physics timestep [s]: 10x the 10 ms beyond which the open-loop responses already drift."""


@dataclass(frozen=True)
class PhysicsParams:
    """How the physics scene runs.

    timestep        [s]      MuJoCo step; 10 ms is the largest at which the open-loop step responses stay
                             within 5 % of their limits (docs/physics_model.md); at most MAX_TIMESTEP
    sample_rate     [Hz]     ground-truth sampling rate the controller sees
    acceleration    [m/s²]   longitudinal acceleration limit; None keeps the vehicle preset's, inf = none
    deceleration    [m/s²]   the speed ramp's downward limit (braking); None keeps the preset's, inf = none
    steering_rate   [rad/s]  steering-rate limit; None keeps the preset's, inf = none
    split_vehicles  -        one MjModel per vehicle, stepped by `mujoco.batch` (`pj_mujoco.sim.split`) instead of
                             one model of the whole fleet; open loop within 1 mm of it, not bit-identical, so
                             off by default (the paper's comparison and the goldens run the fleet model)
    threads         -        the split model's threads (C threads, GIL released); needs split_vehicles
    """

    timestep: float = 0.01
    sample_rate: float = 50.0
    acceleration: float | None = None
    deceleration: float | None = None
    steering_rate: float | None = None
    split_vehicles: bool = False
    threads: int = 1

    def __post_init__(self) -> None:
        require_positive("PhysicsParams", timestep=self.timestep, sample_rate=self.sample_rate)
        require(self.timestep <= MAX_TIMESTEP, "PhysicsParams", "timestep", self.timestep, f"<= {MAX_TIMESTEP:g} s")
        for name in ("acceleration", "deceleration", "steering_rate"):
            value = getattr(self, name)
            require(value is None or value > 0, "PhysicsParams", name, value, "> 0 (inf = no limit) or None")
        require(isinstance(self.split_vehicles, bool), "PhysicsParams", "split_vehicles", self.split_vehicles,
                "True or False")
        require(is_integer(self.threads) and self.threads >= 1,
                "PhysicsParams", "threads", self.threads, "an integer >= 1")
        require(self.threads == 1 or self.split_vehicles, "PhysicsParams", "threads", self.threads,
                "1 unless split_vehicles is True (the fleet model steps on one thread)")


COMPARISON_RUN = RunParams(max_steps=8000)
"""How a comparison is judged: the twin's arrival tolerances and an 8,000-step (400 s) cap. The shipped
scenes finish in under 2,000 control steps; the cap ends a physics run that never finishes."""
