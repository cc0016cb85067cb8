"""Real-time factor of the physics scene with the controller in the loop, against its physics-only floor (issues
4 and 11).

    .venv/bin/python benchmarks/bench_scene.py [--steps 400] [--timestep 0.01]
        [--scenes three-havs,ten-havs,ten-havs-4cart]
        [--variants fleet,split,split2] [--repeats 1] [--profile]

Scenes: three-havs, ten-havs (2- and 4-cart tractors alternating), and ten-havs-4cart (every tractor towing
4 carts: the issues' 10-HAV, 4-cart scene). Variants, measured side by side in one run, interleaved per scene:

    fleet-numpy  the fleet model with the numpy controller (PJ_KERNELS=numpy): the scene before the split model
                 and the compiled kernels
    fleet        one MjModel of the whole fleet, mj_step (the default, PhysicsParams())
    split        one MjModel per vehicle on mujoco.batch, one thread (PhysicsParams(split_vehicles=True))
    split2       the same on two threads (threads=2)

All but fleet-numpy run the compiled kernels (pj_kernels, installed here as the `pj` command does).

Each runs `--steps` control steps (20 Hz) with the controller; then its physics-only floor: the same
physics (same model, same timestep, the command shaper, the brake controller and the 50 Hz sensing) driven
open loop through the run's recorded decisions (`PhysicsScene.replay`), without the controller or the judge.
Reported per variant: RTF = simulated s / wall s of the run, floor = the same of the replay, RTF/floor (how
much of the physics-only speed the closed loop keeps), cpu RTF (simulated s / CPU s of this process, all
threads: on a loaded machine the wall figures fall with the load, the CPU ones much less), and the run's
split into MuJoCo stepping (with shaper and sensing) and controller, and the time to log the run to Rerun
(RTF+log: the run's RTF counting it). Each figure is the median of `--repeats` interleaved rounds; the
machine's load (benchmarks/machine.py) is printed before and after: a 2-core machine shared with other jobs
gives each run only part of a core, and its speed drifts, which RTF/floor (measured side by side) cancels.
`--profile` adds a cProfile of one ten-havs-4cart split2 run (where the time goes).
"""

from __future__ import annotations

import argparse
import cProfile
import dataclasses
import os
import pstats
import tempfile
import time
from pathlib import Path

import numpy as np
from machine import Machine

import pj_kernels
from pj_app import scenarios
from pj_app.recording import write_recording
from pj_core import kernel_seam
from pj_core.params import load_preset
from pj_core.run import RunParams
from pj_core.scenario import Scenario
from pj_core.vehicle import HAVGeometry
from pj_mujoco.sim.scene import PhysicsParams, PhysicsScene

VARIANTS = {
    "fleet-numpy": {},
    "fleet": {},
    "split": {"split_vehicles": True},
    "split2": {"split_vehicles": True, "threads": 2},
}


def all_four_carts(scenario: Scenario) -> Scenario:
    geometry = HAVGeometry(scenarios.preset_lengths("baggage-4cart"))
    havs = tuple(dataclasses.replace(h, geometry=geometry, preset="baggage-4cart") for h in scenario.havs)
    return dataclasses.replace(scenario, havs=havs, name=f"{scenario.name}-4cart")


def load_scene(name: str) -> Scenario:
    return all_four_carts(scenarios.find(name.removesuffix("-4cart"))) if name.endswith("-4cart") \
        else scenarios.find(name)


def measure(scenario: Scenario, steps: int, timestep: float, variant: str) -> dict:
    os.environ[kernel_seam.ENVIRONMENT] = "numpy" if variant.endswith("-numpy") else "auto"
    physics = PhysicsParams(timestep=timestep, **VARIANTS[variant])
    params = load_preset("baggage-tractor")
    speeds, steerings = [], []

    def keep(_step, decision):
        speeds.append(decision.speed.copy())
        steerings.append(decision.steering.copy())

    scene = PhysicsScene(scenario, params, RunParams(max_steps=steps), physics)
    cpu = time.process_time()
    result = scene.run(on_step=keep)
    cpu = time.process_time() - cpu
    s = result.summary
    floor_scene = PhysicsScene(scenario, params, RunParams(max_steps=steps), physics)
    wall, floor_cpu = time.perf_counter(), time.process_time()
    floor_scene.replay(speeds, steerings)
    wall, floor_cpu = time.perf_counter() - wall, time.process_time() - floor_cpu
    logging = time.perf_counter()
    with tempfile.TemporaryDirectory() as folder:
        havs = scenario.havs
        write_recording(Path(folder) / "bench.rrd", [{
            "sim": "physics", "trace": result.trace, "lengths": [h.geometry.lengths for h in havs],
            "goals": [h.goals for h in havs], "world": scenario.world, "events": result.events,
            "paths": result.paths}])
    logging = time.perf_counter() - logging
    simulated = s["sim_time_s"]
    rtf, floor = simulated / s["wall_time_s"], simulated / wall
    return {"scene": scenario.name, "variant": variant, "vehicles": len(scenario.havs), "steps": s["steps"],
            "outcome": result.outcome, "rtf": rtf, "floor": floor, "of_floor": rtf / floor,
            "cpu_rtf": simulated / cpu, "cpu_floor": simulated / floor_cpu,
            "physics_s": s["physics_s"], "controller_s": s["controller_s"], "wall_s": s["wall_time_s"],
            "logging_s": logging, "rtf_with_logging": simulated / (s["wall_time_s"] + logging)}


def profile(steps: int, timestep: float) -> None:
    scene = PhysicsScene(load_scene("ten-havs-4cart"), load_preset("baggage-tractor"), RunParams(max_steps=steps),
                         PhysicsParams(timestep=timestep, split_vehicles=True, threads=2))
    profiler = cProfile.Profile()
    profiler.enable()
    scene.run()
    profiler.disable()
    print("\nten-havs-4cart, split2: where the time goes (cProfile, wall clock, sorted by own time)")
    pstats.Stats(profiler).sort_stats("tottime").print_stats(20)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--steps", type=int, default=400)
    parser.add_argument("--timestep", type=float, default=PhysicsParams.timestep)
    parser.add_argument("--scenes", default="three-havs,ten-havs,ten-havs-4cart")
    parser.add_argument("--variants", default=",".join(VARIANTS))
    parser.add_argument("--repeats", type=int, default=3, help="rounds over the variants (interleaved); medians")
    parser.add_argument("--profile", action="store_true")
    args = parser.parse_args()
    variants = args.variants.split(",")
    unknown = [v for v in variants if v not in VARIANTS]
    if unknown:
        parser.error(f"--variants: unknown {unknown}; known {list(VARIANTS)}")
    pj_kernels.install()
    machine = Machine()
    print(f"timestep {args.timestep * 1e3:g} ms, {args.steps} control steps per run, {args.repeats} rounds; before: "
          f"{machine.line()}")
    warm_up = load_scene("three-havs")
    for variant in variants:  # numba's cache and MuJoCo's first calls, outside the figures
        measure(warm_up, 5, args.timestep, variant)
    print(f"{'scene':>15} {'variant':>11} {'veh':>3} {'steps':>5} {'outcome':>9} {'RTF':>6} {'floor':>6} "
          f"{'RTF/floor':>9} {'cpu RTF':>8} {'cpu floor':>9} {'physics s':>9} {'control s':>9} {'logging s':>9} "
          f"{'RTF+log':>7}")
    for name in args.scenes.split(","):
        scenario = load_scene(name)
        rows: dict[str, list[dict]] = {v: [] for v in variants}
        for _ in range(args.repeats):
            for variant in variants:
                rows[variant].append(measure(scenario, args.steps, args.timestep, variant))
        for variant in variants:
            runs = rows[variant]
            r = runs[0]
            median = {k: float(np.median([run[k] for run in runs])) for k in
                      ("rtf", "floor", "of_floor", "cpu_rtf", "cpu_floor", "physics_s", "controller_s", "logging_s",
                       "rtf_with_logging")}
            print(f"{r['scene']:>15} {variant:>11} {r['vehicles']:>3} {r['steps']:>5} {r['outcome']:>9} "
                  f"{median['rtf']:>5.1f}x {median['floor']:>5.1f}x {median['of_floor']:>9.2f} "
                  f"{median['cpu_rtf']:>7.1f}x {median['cpu_floor']:>8.1f}x {median['physics_s']:>9.2f} "
                  f"{median['controller_s']:>9.2f} {median['logging_s']:>9.2f} {median['rtf_with_logging']:>6.1f}x")
    print(f"\nafter: {machine.line()}")
    if args.profile:
        profile(args.steps, args.timestep)


if __name__ == "__main__":
    main()
