"""The parts of the split physics model's control step, each against what it replaced, in one process.

    .venv/bin/python benchmarks/bench_split_parts.py [--pairs 20] [--steps 300]

On ten-havs-4cart (ten 4-cart tractors) after 100 closed-loop control steps, timed in turn (A, B, A, B, ...):

    end-of-step read   mj_kinematics on one MjData per vehicle (SplitBackend) vs Batch.forward to the position
                       stage (what it replaced), µs per control step
    command shaper     CommandShaper.ramp over the 5 substeps (compiled) vs 5 calls of CommandShaper.step
    vehicle step       the ten vehicles' mj_step from the scene's state (one thread, the controls held), CPU
                       µs per vehicle step: MuJoCo's own Jacobian choice (dense) vs the fleet model's
                       (sparse); and split.physics_model (drawn-only geoms dropped, island discovery off) vs the
                       same vehicles with them; then the largest state difference after 1,000 substeps
                       (0 = bit for bit)

Per pair the ratio B/A (or new/old); printed: the medians of each and of the ratios, and the machine's load.
"""

from __future__ import annotations

import argparse
import copy
import statistics
import time

import mujoco
import numpy as np
from bench_scene import load_scene
from machine import Machine
from mujoco import batch as mujoco_batch

import pj_kernels
from pj_core.params import load_preset
from pj_core.run import RunParams
from pj_mujoco.model import mjcf
from pj_mujoco.sim.scene import PhysicsParams, PhysicsScene


def per_call(function, calls: int) -> float:
    """Wall µs per call of `function` over `calls` calls."""
    started = time.perf_counter()
    for _ in range(calls):
        function()
    return 1e6 * (time.perf_counter() - started) / calls


def batch_of(models: list[mujoco.MjModel]) -> mujoco_batch.Batch:
    """One-thread batch of `models`, one simulation each."""
    batch = mujoco_batch.Batch(models[0], len(models), 1)
    batch.set_models(models)
    return batch


def vehicle_step(batch: mujoco_batch.Batch, state: np.ndarray, steps: int) -> float:
    """CPU µs per vehicle per mj_step of `steps` substeps from `state` (the controls as they are)."""
    batch.state[...] = state
    started = time.process_time()
    batch.rollout(steps, None, record=())
    return 1e6 * (time.process_time() - started) / (steps * batch.nsim)


def paired(label: str, old, new, pairs: int) -> None:
    """Time old() and new() in turn `pairs` times; print medians and the median ratio new/old."""
    olds, news = [], []
    for _ in range(pairs):
        olds.append(old())
        news.append(new())
    ratios = [b / a for a, b in zip(olds, news, strict=True)]
    quartiles = statistics.quantiles(ratios, n=4)
    print(f"{label:<58} {statistics.median(olds):9.1f} {statistics.median(news):9.1f} "
          f"{statistics.median(ratios):7.3f}  [{quartiles[0]:.3f}, {quartiles[2]:.3f}]")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--pairs", type=int, default=20)
    parser.add_argument("--steps", type=int, default=50, help="substeps per vehicle-step timing")
    args = parser.parse_args()
    pj_kernels.install()
    machine = Machine()
    print(f"{args.pairs} pairs, in turn; before: {machine.line()}")
    scene = PhysicsScene(load_scene("ten-havs-4cart"), load_preset("baggage-tractor"), RunParams(max_steps=100),
                         PhysicsParams(split_vehicles=True, threads=2))
    scene.run()
    group = scene.backend.groups[0]
    shaper = scene._shaper()
    v_ref, phi_ref = np.full(scene.backend.n, 2.0), np.full(scene.backend.n, 0.1)
    print(f"\n{'part (µs; ratio new/old, its quartiles)':<58} {'old':>9} {'new':>9} {'ratio':>7}")
    paired("end-of-step read, per control step: forward vs kinematics",
           lambda: per_call(lambda: group.batch.forward(stage=mujoco.mjtStage.mjSTAGE_POS), 50),
           lambda: per_call(group.read, 50), args.pairs)
    paired("command shaper, per control step: 5 x step vs ramp",
           lambda: per_call(lambda: [shaper.step(v_ref, phi_ref, 0.01) for _ in range(5)], 50),
           lambda: per_call(lambda: shaper.ramp(v_ref, phi_ref, 0.01, 5), 50), args.pairs)

    # The scene's ten vehicles from its state after 100 steps, as the split model builds them (dense Jacobian,
    # drawn geoms dropped, island discovery off), against the fleet's sparse choice and against the models
    # with their drawn geoms and island discovery on.
    models, state = group.models, group.batch.state.copy()
    sparse = [copy.copy(model) for model in models]
    for model in sparse:
        model.opt.jacobian = mujoco.mjtJacobian.mjJAC_SPARSE
    drawn = []
    for model, hav, spec in zip(models, scene.scenario.havs, scene.specs, strict=True):
        full = mjcf.fleet_spec([spec], [hav.start], [hav.goals[0]], timestep=model.opt.timestep).compile()
        full.stat.meaninertia = model.stat.meaninertia
        drawn.append(full)
    batches = {name: batch_of(group) for name, group in (("split", models), ("sparse", sparse), ("drawn", drawn))}
    paired("vehicle step, scene state (CPU): sparse vs dense Jacobian",
           lambda: vehicle_step(batches["sparse"], state, args.steps),
           lambda: vehicle_step(batches["split"], state, args.steps), args.pairs)
    paired("vehicle step, scene state (CPU): drawn geoms vs physics_model",
           lambda: vehicle_step(batches["drawn"], state, args.steps),
           lambda: vehicle_step(batches["split"], state, args.steps), args.pairs)
    finals = {}
    for name, batch in batches.items():
        batch.state[...] = state
        batch.rollout(1000, None, record=())
        finals[name] = batch.state.copy()
    print(f"\nafter 1,000 substeps from that state, max |Δ state|: physics_model vs drawn geoms "
          f"{np.abs(finals['split'] - finals['drawn']).max():g}, dense vs sparse "
          f"{np.abs(finals['split'] - finals['sparse']).max():g}")
    print(f"after: {machine.line()}")


if __name__ == "__main__":
    main()
