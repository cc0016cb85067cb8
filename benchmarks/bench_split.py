"""Open-loop equivalence of the split physics model (one MjModel per vehicle) and the fleet model.

    .venv/bin/python benchmarks/bench_split.py [--steps 1000] [--scenes three-havs,ten-havs,ten-havs-4cart]

Per scene: the fleet scene runs closed loop for `--steps` control steps and records its decisions; they are
replayed open loop (`PhysicsScene.replay`) through the fleet model, through the split model, and through
the fleet model with every tractor's start moved by 1e-12 m, four times: along +x, −x, +y and −y (the model's
own sensitivity: what a last-bit difference grows to; which HAV a nudge sets off depends on its direction).
Printed: the max rear-axle distance from the fleet replay over the run, per HAV, of the split model and of
the nudged fleet model (the largest of the four nudges), and the first step at which the split model's
worst HAV is more than 1 µm off.
"""

from __future__ import annotations

import argparse

import mujoco
import numpy as np
from bench_scene import load_scene

from pj_core.params import load_preset
from pj_core.run import RunParams
from pj_mujoco.sim.scene import PhysicsParams, PhysicsScene

NUDGE_M = 1e-12


NUDGES = ((0, NUDGE_M), (0, -NUDGE_M), (1, NUDGE_M), (1, -NUDGE_M))
"""(free-joint coordinate: 0 = x, 1 = y; the amount [m]) of each nudge."""


def perturbed_replay(scenario, params, speeds, steerings, axis: int = 0, amount: float = NUDGE_M) -> np.ndarray:
    """The fleet model's replay with every tractor's free joint moved by `amount` along x (axis 0) or y (1) at the
    start."""
    scene = PhysicsScene(scenario, params)
    start = scene._start
    model = scene.model
    tractors = [model.jnt_qposadr[model.body_jntadr[h.segment_bodies[0]]] + axis for h in scene.backend.handles]

    def nudged():
        begun = start()
        scene.data.qpos[tractors] += amount
        mujoco.mj_forward(scene.model, scene.data)
        return begun

    scene._start = nudged
    return scene.replay(speeds, steerings)


def decisions(scenario, params, steps: int) -> tuple[list, list]:
    """The fleet scene's decisions (speeds, steerings), one (H,) array per control step of a closed-loop run."""
    speeds, steerings = [], []

    def keep(_step, decision):
        speeds.append(decision.speed.copy())
        steerings.append(decision.steering.copy())

    PhysicsScene(scenario, params, RunParams(max_steps=steps)).run(on_step=keep)
    return speeds, steerings


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--steps", type=int, default=1000)
    parser.add_argument("--scenes", default="three-havs,ten-havs,ten-havs-4cart")
    args = parser.parse_args()
    params = load_preset("baggage-tractor")
    np.set_printoptions(precision=2, linewidth=150)
    for name in args.scenes.split(","):
        scenario = load_scene(name)
        speeds, steerings = decisions(scenario, params, args.steps)
        fleet = PhysicsScene(scenario, params).replay(speeds, steerings)
        split = PhysicsScene(scenario, params, physics=PhysicsParams(split_vehicles=True)).replay(speeds, steerings)
        split_error = np.linalg.norm(split - fleet, axis=-1)
        nudged_error = np.max([np.linalg.norm(perturbed_replay(scenario, params, speeds, steerings, axis, amount)
                                              - fleet, axis=-1) for axis, amount in NUDGES], axis=0)
        worst = int(split_error.max(axis=0).argmax())
        off = np.flatnonzero(split_error[:, worst] > 1e-6)
        print(f"{name}, {len(speeds)} steps replayed: split max {split_error.max():.3g} m; "
              f"fleet nudged by ±{NUDGE_M:g} m in x or y max {nudged_error.max():.3g} m; worst HAV {worst} "
              f"> 1 µm from step {int(off[0]) if len(off) else 'never'}")
        print(f"  split vs fleet, per HAV [m]:  {split_error.max(axis=0)}")
        print(f"  nudged vs fleet, per HAV [m]: {nudged_error.max(axis=0)}")


if __name__ == "__main__":
    main()
