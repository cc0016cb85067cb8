"""Real-time factor of the kinematic twin (simulated s / wall s, one core), issues 2 and 11.

    .venv/bin/python benchmarks/bench_twin.py [--steps 600] [--sizes 1,2,5,10,20] [--paths numpy,compiled]
                                              [--repeats 3] [--profile]

Each fleet is N_H HAVs with 8 trailers each (l0 = 6 m, lj = 5 m, d_i = 40 m), placed at random on a
torus of density ρ = 0.12 with the scenario sampler, driving to their first goals. The paper's Python
simulator ran at 1.95x real time; the testbed's goals are 200x with 10 HAVs, 100x with 20 and 500x with one
(docs/results/speed.md).

Both control paths are timed side by side in one process, interleaved (numpy, compiled, numpy, ...) so
that a drift in the machine's load hits both alike; each figure is the median of `--repeats` runs. The
compiled path (pj_kernels, numba, installed into pj_core) is selected with PJ_KERNELS per run. Its first
call compiles the kernels, or loads them from numba's cache: that time is printed apart and not in the
figures. The machine's load (benchmarks/machine.py) is printed with the table. Each run is timed in wall
seconds and in this process's CPU seconds: on a loaded machine the wall figure includes the time spent
waiting for a core, the CPU figure is what one core costs. OPENBLAS_NUM_THREADS defaults to 1 here (one
core). `--profile` adds where the time goes (wall-clock timers around each part of the control step), for
each path.
"""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # one core: BLAS must not spread the upsampling matmul

import argparse
import statistics
import time

import numpy as np
from machine import Machine

import pj_kernels
from pj_core import kernel_seam
from pj_core.params import ControllerParams
from pj_core.run import RunParams
from pj_core.scenario import Scenario
from pj_core.scenario_random import place_fleet
from pj_core.twin import Twin
from pj_core.vehicle import HAVGeometry
from pj_kernels import kernels, plugin

EIGHT_TRAILERS = HAVGeometry((6.0,) + (5.0,) * 8)


def fleet(n: int, seed: int = 0) -> Scenario:
    """N_H eight-trailer HAVs at random non-overlapping poses (ρ = 0.12, torus)."""
    return place_fleet([EIGHT_TRAILERS] * n, 0.12, "torus", np.random.default_rng(seed), name=f"bench-{n}")


def measure(n: int, steps: int) -> dict:
    twin = Twin(fleet(n), run=RunParams(max_steps=steps))
    started, cpu = time.perf_counter(), time.process_time()
    result = twin.run()
    wall, cpu = time.perf_counter() - started, time.process_time() - cpu
    count = result.summary["steps"]
    return {"havs": n, "steps": count, "wall_s": wall, "rtf": count * twin.params.dt / wall,
            "ms_per_step": 1e3 * wall / count, "cpu_ms_per_step": 1e3 * cpu / count}


def use_path(path: str) -> None:
    """Select the control path of the twins built from now on (PJ_KERNELS, read when one is built)."""
    os.environ[kernel_seam.ENVIRONMENT] = path


def first_call(path: str) -> float:
    """Wall seconds of the first short run on `path`: for the compiled path the kernels' compilation or
    their load from numba's cache (the first call in a process); measured before any timed run."""
    use_path(path)
    started = time.perf_counter()
    measure(2, 3)
    return time.perf_counter() - started


def split(n: int, steps: int, path: str) -> dict[str, float]:
    """Microseconds per step spent in each part of a twin step (timers wrapped around the methods)."""
    from pj_core import context_map, controller, run, twin

    spent: dict[str, float] = {}
    if path == "numpy":
        patches = [(controller.PreventJack, "decide", "controller.decide (all)"),
                   (controller.PreventJack, "_follow", "  path following + replans"),
                   (controller, "plan", "    Dubins planning"),
                   (context_map.Upsampler, "__call__", "  upsampling (matmul)"),
                   (twin.kinematics, "step", "kinematics.step"),
                   (run.RunMonitor, "judge", "judging (safety, arrival)"),
                   (run.RunMonitor, "record", "trace")]
    else:
        patches = [(controller.PreventJack, "decide", "controller.decide (all)"),
                   (kernels, "follow", "  kernels.follow"),
                   (controller, "plan", "  Dubins planning"),
                   (plugin, "sample_path", "  kernels.sample_path"),
                   (kernels, "maps", "  kernels.maps"),
                   (context_map.Upsampler, "__call__", "  upsampling (numpy matmul)"),
                   (kernels, "select", "  kernels.select"),
                   (plugin, "step", "kernels.step (eq. 1-2)"),
                   (run.RunMonitor, "judge", "judging (safety, arrival)"),
                   (plugin, "judge", "  kernels.judge"),
                   (run.RunMonitor, "record", "trace")]
    originals = []
    for owner, name, label in patches:
        original = getattr(owner, name)
        originals.append((owner, name, original))

        def timed(*args, _original=original, _label=label, **kwargs):
            started = time.perf_counter()
            try:
                return _original(*args, **kwargs)
            finally:
                spent[_label] = spent.get(_label, 0.0) + time.perf_counter() - started

        setattr(owner, name, timed)
    try:
        twin_run = Twin(fleet(n), run=RunParams(max_steps=steps))
        started = time.perf_counter()
        result = twin_run.run()
        wall = time.perf_counter() - started
    finally:
        for owner, name, original in originals:
            setattr(owner, name, original)
    count = result.summary["steps"]
    return {"whole step": 1e6 * wall / count,
            **{label: 1e6 * spent.get(label, 0.0) / count for _, _, label in patches}}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--steps", type=int, default=600)
    parser.add_argument("--sizes", default="1,2,5,10,20")
    parser.add_argument("--paths", default="numpy,compiled" if kernels.numba is not None else "numpy",
                        help="control paths to time, among numpy and compiled (PJ_KERNELS)")
    parser.add_argument("--repeats", type=int, default=3, help="runs per size and path; the median is shown")
    parser.add_argument("--profile", action="store_true")
    args = parser.parse_args()
    pj_kernels.install()
    sizes = [int(s) for s in args.sizes.split(",")]
    paths = [p.strip() for p in args.paths.split(",")]
    for path in paths:
        if path not in ("numpy", "compiled"):
            parser.error(f"--paths: each must be numpy or compiled; got {path!r}")
        if path == "compiled" and kernels.numba is None:
            parser.error("--paths compiled needs numba (pip install numba); it is not installed")
    started = {path: first_call(path) for path in reversed(paths)}
    for path in paths:
        note = " (compiles the kernels, or loads them from numba's cache)" if path == "compiled" else ""
        print(f"first call, {path}: {started[path]:.2f} s{note}")
    machine = Machine()
    print(f"before: {machine.line()}")
    print("x real time = simulated s / wall s (CPU s in brackets), median of the repeats")
    print(f"{'HAVs':>5} {'steps':>6} " + " ".join(f"{p + ' ms/step':>18} {p + ' x real time':>27}" for p in paths)
          + ("   compiled speed-up" if len(paths) == 2 else ""))
    dt = ControllerParams().dt
    for n in sizes:
        rows: dict[str, list[dict]] = {path: [] for path in paths}
        for _ in range(args.repeats):
            for path in paths:
                use_path(path)
                rows[path].append(measure(n, args.steps))
        wall = {path: statistics.median(r["ms_per_step"] for r in rows[path]) for path in paths}
        cpu = {path: statistics.median(r["cpu_ms_per_step"] for r in rows[path]) for path in paths}
        steps = rows[paths[0]][0]["steps"]
        line = f"{n:>5} {steps:>6} " + " ".join(
            f"{wall[p]:>18.3f} {1e3 * dt / wall[p]:>15.0f}x ({1e3 * dt / cpu[p]:>6.0f}x)" for p in paths)
        if len(paths) == 2:
            line += f"   {wall[paths[0]] / wall[paths[1]]:>8.1f}x ({cpu[paths[0]] / cpu[paths[1]]:.1f}x)"
        print(line, flush=True)
    print(f"after: {machine.line()}")
    if args.profile:
        n = 10 if 10 in sizes else sizes[-1]
        for path in paths:
            use_path(path)
            print(f"\nwhere the time goes, {n} HAVs, {path} (wall-clock timers around each part, per step):")
            for part, share in split(n, args.steps, path).items():
                print(f"{part:>28}: {share:7.0f} us")


if __name__ == "__main__":
    main()
