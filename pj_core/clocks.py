"""The three clocks of a simulated run, as on a real vehicle, and the one check that they fit together.

    control   Δt       [s]   the controller decides (ControllerParams.dt: 50 ms, 20 Hz)
    physics   Δt_phys  [s]   the simulator integrates and the command shaper ramps (PhysicsParams.timestep: 10 ms)
    sensing   f_s      [Hz]  the state is sampled for the controller (PhysicsParams.sample_rate: 50 Hz)

A control step is `substeps` = Δt / Δt_phys physics steps, and the state is sampled after every
`sample_every` = 1 / (f_s Δt_phys) of them, counted from the start of the run; both must be whole numbers
(a 25 ms step would sample at 40 Hz, not 50). The actuated twin and the physics scene run on these clocks;
the ideal twin runs on the control step alone.
"""

from __future__ import annotations

from dataclasses import dataclass

from pj_core.checks import require, require_positive

MAX_SUBSTEPS = 1000
"""Most physics steps per control step: a 50 µs timestep at Δt = 50 ms (MuJoCo's own examples go down to
0.1 ms; below that a run costs hours per simulated minute)."""

TOLERANCE = 1e-9
"""How far Δt / Δt_phys and 1 / (f_s Δt_phys) may lie from a whole number (float round-off of 0.01 and 0.05)."""


@dataclass(frozen=True)
class Clocks:
    """The control, physics and sensing clocks of one run (module docstring).

    control_step  Δt       [s]   the controller's step
    physics_step  Δt_phys  [s]   the integration step; divides Δt and the sampling period 1 / f_s
    sample_rate   f_s      [Hz]  the sensing rate
    """

    control_step: float
    physics_step: float
    sample_rate: float

    def __post_init__(self) -> None:
        require_positive("Clocks", control_step=self.control_step, physics_step=self.physics_step,
                         sample_rate=self.sample_rate)
        sample_period = 1.0 / self.sample_rate
        for period, what in ((self.control_step, f"the control step {self.control_step:g} s"),
                             (sample_period, f"the sampling period {sample_period:g} s ({self.sample_rate:g} Hz)")):
            ratio = period / self.physics_step
            require(round(ratio) >= 1 and abs(ratio - round(ratio)) <= TOLERANCE * max(1.0, ratio), "PhysicsParams",
                    "timestep", self.physics_step, f"a whole fraction of {what}")
        require(self.substeps <= MAX_SUBSTEPS, "PhysicsParams", "timestep", self.physics_step,
                f">= {self.control_step / MAX_SUBSTEPS:g} s (at most {MAX_SUBSTEPS} physics steps per control step)")

    @property
    def substeps(self) -> int:
        """Physics steps per control step, Δt / Δt_phys."""
        return round(self.control_step / self.physics_step)

    @property
    def sample_every(self) -> int:
        """Physics steps per sample, 1 / (f_s Δt_phys)."""
        return round(1.0 / (self.sample_rate * self.physics_step))

    def samples(self, done: int) -> list[int]:
        """The substeps j in 1..substeps of the next control step after which the state is sampled, `done`
        physics steps having run before it."""
        return [j for j in range(1, self.substeps + 1) if (done + j) % self.sample_every == 0]
