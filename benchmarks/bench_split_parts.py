"""The parts of the split physics model's control step, each against what it replaced, in one process (issue 11).

    .venv/bin/python benchmarks/bench_split_parts.py [--pairs 20] [--steps 300]

On ten-havs-4cart (ten 4-cart tractors) after 100 closed-loop control steps, timed in turn (A, B, A, B, ...):

    end-of-step read   mj_kinematics on one MjData per vehicle (SplitFleet) vs Batch.forward to the position
                       stage (what it replaced), µs per control step
    command shaper     CommandShaper.ramp over the 5 substeps (compiled) vs 5 calls of CommandShaper.step
    vehicle step       one 4-cart vehicle's mj_step (a seeded steering sine at 3 m/s), CPU time: MuJoCo's own
                       Jacobian choice (dense) vs the fleet model's (sparse); and split.physics_model (drawn-only
                       geoms dropped, island discovery off) vs the same model with them, with the largest
                       qpos difference at the end (0 = bit for bit)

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

import pj_kernels
from pj_core.params import load_preset
from pj_core.run import RunParams
from pj_mujoco import mjcf, split
from pj_mujoco.scene import PhysicsParams, PhysicsScene
from pj_mujoco.vehicle_spec import preset


def per_call(function, calls: int) -> float:
    """Wall µs per call of `function` over `calls` calls."""
    started = time.perf_counter()
    for _ in range(calls):
        function()
    return 1e6 * (time.perf_counter() - started) / calls


def drive(model: mujoco.MjModel, steps: int) -> tuple[float, np.ndarray]:
    """(CPU µs per mj_step, final qpos) of one vehicle from rest under a seeded steering sine at 3 m/s."""
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    handles = mjcf_handles(model)
    started = time.process_time()
    for k in range(steps):
        data.ctrl[handles[0]] = 3.0
        data.ctrl[handles[1:]] = 0.3 * np.sin(k / 50)
        mujoco.mj_step(model, data)
    return 1e6 * (time.process_time() - started) / steps, data.qpos.copy()


def mjcf_handles(model: mujoco.MjModel) -> list[int]:
    """Actuator ids of v0's drive and its two steering servos."""
    names = mjcf.VehicleNames(0)
    return [mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, names(part))
            for part in ("drive", "steer_left", "steer_right")]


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
    parser.add_argument("--steps", type=int, default=300, help="mj_steps per vehicle-step timing")
    args = parser.parse_args()
    pj_kernels.install()
    machine = Machine()
    print(f"{args.pairs} pairs, in turn; before: {machine.line()}")
    scene = PhysicsScene(load_scene("ten-havs-4cart"), load_preset("baggage-tractor"), RunParams(max_steps=100),
                         PhysicsParams(split_vehicles=True, threads=2))
    scene.run()
    group = scene.split.groups[0]
    shaper = scene._shaper()
    v_ref, phi_ref = np.full(scene.split.n, 2.0), np.full(scene.split.n, 0.1)
    print(f"\n{'part (µs; ratio new/old, its quartiles)':<58} {'old':>9} {'new':>9} {'ratio':>7}")
    paired("end-of-step read, per control step: forward vs kinematics",
           lambda: per_call(lambda: group.batch.forward(stage=mujoco.mjtStage.mjSTAGE_POS), 50),
           lambda: per_call(group.read, 50), args.pairs)
    paired("command shaper, per control step: 5 x step vs ramp",
           lambda: per_call(lambda: [shaper.step(v_ref, phi_ref, 0.01) for _ in range(5)], 50),
           lambda: per_call(lambda: shaper.ramp(v_ref, phi_ref, 0.01, 5), 50), args.pairs)

    vehicle = mjcf.fleet_spec([preset("baggage-4cart")], [(0.0, 0.0, 0.0)], timestep=0.01, name="v")
    dense = vehicle.compile()
    sparse = copy.copy(dense)
    sparse.opt.jacobian = mujoco.mjtJacobian.mjJAC_SPARSE
    paired("one 4-cart vehicle step (CPU): sparse vs dense Jacobian",
           lambda: drive(sparse, args.steps)[0], lambda: drive(dense, args.steps)[0], args.pairs)
    stripped = split.physics_model(vehicle.copy())  # the copy loses its drawn geoms
    paired("one 4-cart vehicle step (CPU): drawn geoms vs physics_model",
           lambda: drive(dense, args.steps)[0], lambda: drive(stripped, args.steps)[0], args.pairs)
    same = np.abs(drive(dense, 2000)[1] - drive(stripped, 2000)[1]).max()
    moved = np.abs(drive(dense, 2000)[1] - drive(sparse, 2000)[1]).max()
    print(f"\nafter 2,000 steps: physics_model vs the model with drawn geoms, max |Δqpos| = {same:g}; "
          f"dense vs sparse {moved:g}")
    print(f"after: {machine.line()}")


if __name__ == "__main__":
    main()
