"""The physics scene's decisions replayed open loop through the two kinematic twins ("judge same
physics open loop on replayed commands").

Closed loop, the simulators drift apart chaotically; open loop they answer how well each kinematic model
reproduces what MuJoCo did with the same commands. The scene runs with its controller and records every
decision (v_ref, φ_ref) of every HAV; the actuated twin (`pj_mujoco.harness.actuated.actuated_twin`: shaper, the
identified servo lags, the physics' substep) and the ideal twin (`pj_core.kinematics.step` with the decision
held over Δt, as `pj_core.twin` does) then drive the same fleet through exactly those decisions, and their
rear axles are compared with the physics' at every control step.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pj_core import kinematics
from pj_core.params import ControllerParams
from pj_core.run import FleetState, RunParams
from pj_core.scenario import Scenario
from pj_mujoco.harness.actuated import actuated_twin
from pj_mujoco.params import PhysicsParams
from pj_mujoco.sim.scene import PhysicsScene


@dataclass(frozen=True)
class ReplayErrors:
    """Rear-axle error ‖p_twin − p_physics‖ [m] over a replay, per HAV (arrays of shape (H,)).

    steps: control steps replayed; physics: (steps+1, H, 2) rear axles of the physics run;
    actuated, ideal: the same of the two twins
    """

    steps: int
    physics: np.ndarray
    actuated: np.ndarray
    ideal: np.ndarray

    def errors(self, twin: str) -> np.ndarray:
        """(steps+1, H) rear-axle distance of "actuated" or "ideal" from the physics [m]."""
        return np.linalg.norm(getattr(self, twin) - self.physics, axis=-1)

    def max(self, twin: str) -> np.ndarray:
        return self.errors(twin).max(axis=0)

    def mean(self, twin: str) -> np.ndarray:
        return self.errors(twin).mean(axis=0)


def ideal_replay(scenario: Scenario, speeds, steerings, dt: float) -> np.ndarray:
    """(K+1, H, 2) rear axles of the ideal twin's kinematics driven through K decisions (K, H) held Δt each."""
    state = FleetState(scenario)
    rear_axles = [state.rear_axle.copy()]
    for speed, steering in zip(speeds, steerings, strict=True):
        state.rear_axle, state.headings = kinematics.step(state.rear_axle, state.headings, state.lengths,
                                                          speed, steering, dt)
        rear_axles.append(state.rear_axle.copy())
    return np.array(rear_axles)


def replay_errors(scenario: Scenario, params: ControllerParams, max_steps: int,
                  physics: PhysicsParams | None = None) -> ReplayErrors:
    """Run the scene for up to `max_steps` control steps, replay its decisions through both twins."""
    physics = physics or PhysicsParams()
    speeds, steerings = [], []

    def keep(_step, decision):
        speeds.append(decision.speed.copy())
        steerings.append(decision.steering.copy())

    result = PhysicsScene(scenario, params, RunParams(max_steps=max_steps), physics).run(on_step=keep)
    n = len(scenario.havs)
    trace = result.trace
    measured = np.stack([trace["x"], trace["y"]], axis=-1).reshape(-1, n, 2)
    actuated, _ = actuated_twin(scenario, params, physics=physics).replay(speeds, steerings)
    ideal = ideal_replay(scenario, speeds, steerings, params.dt)
    return ReplayErrors(steps=len(speeds), physics=measured, actuated=actuated, ideal=ideal)
