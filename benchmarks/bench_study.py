"""The full swarm study's time (paper 5.5: 15,000 runs) estimated from measured per-step costs.

    .venv/bin/python benchmarks/bench_study.py [--steps 300] [--seeds 2] [--density 0.15] [--workers 2]
        [--efficiency 0.95] [--sizes 2,3,5,7,10,20,30,40]

Measures the twin's cost per control step c(N_H) (CPU s of this process per step, all its threads) on random
scenarios of the study's kind (torus, ρ = --density, `--seeds` scenarios of `--steps` steps per size), with
numpy's BLAS on its default threads and on one thread (what a study's pool workers use,
`pj_studies.executors.one_blas_thread`), interleaved per size. Then

    T_serial = Σ_cells runs · S̄(N_H) · c(N_H),   T_K = T_serial / (K · e)

over the grid N_H ∈ {2,3,5,7,10,20} × 5 densities × 500 runs, with S̄ the mean steps per run: measured in
docs/results/studies.md's quick look for N_H ≤ 10 (4,153 … 11,265 steps), 16,000 assumed for N_H = 20. K = --workers,
e = --efficiency (1.9x on 2 idle cores, docs/results/studies.md). CPU time, not wall time: on a loaded machine the
wall time of one run measures the other jobs; the machine's load is printed. The twin runs the compiled
kernels where numba is installed, as the studies' workers do (PJ_KERNELS=numpy: the numpy reference).
"""

from __future__ import annotations

import argparse
import time

from machine import Machine
from threadpoolctl import threadpool_limits

import pj_kernels
from pj_core import kernel_seam
from pj_core.run import RunParams
from pj_core.scenario_random import random_scenario
from pj_core.twin import Twin

GRID_SIZES = (2, 3, 5, 7, 10, 20)
GRID_DENSITIES = 5
GRID_RUNS = 500
MEAN_STEPS = {2: 4153, 3: 6758, 5: 8164, 7: 8958, 10: 11265, 20: 16000}
"""S̄(N_H) of the swarm grid's quick look (docs/results/studies.md, 20,000-step cap); N_H = 20 assumed."""


def step_cost(n_havs: int, density: float, seeds: int, steps: int) -> float:
    """CPU seconds per control step of the twin over `seeds` random scenarios."""
    cpu, total = 0.0, 0
    for seed in range(seeds):
        twin = Twin(random_scenario(n_havs, density, seed=seed), run=RunParams(max_steps=steps))
        started = time.process_time()
        result = twin.run(record_trace=False)
        cpu += time.process_time() - started
        total += result.summary["steps"]
    return cpu / total


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--steps", type=int, default=300)
    parser.add_argument("--seeds", type=int, default=2)
    parser.add_argument("--density", type=float, default=0.15)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--efficiency", type=float, default=0.95)
    parser.add_argument("--sizes", default="2,3,5,7,10,20,30,40")
    args = parser.parse_args()
    sizes = [int(v) for v in args.sizes.split(",")]
    pj_kernels.install()  # as the study workers do (pj_studies.runs)
    path = "numpy" if kernel_seam.kernels() is None else "compiled"
    step_cost(sizes[0], args.density, 1, 5)  # numba's cache, outside the figures
    machine = Machine()
    print(f"twin ({path} kernels, PJ_KERNELS), torus, ρ = {args.density}, {args.seeds} scenarios x {args.steps} "
          f"steps per size; before: {machine.line()}\n")
    print(f"{'N_H':>4} {'c [ms/step], BLAS default':>26} {'c [ms/step], 1 BLAS thread':>27}")
    costs = {}
    for n in sizes:
        default = step_cost(n, args.density, args.seeds, args.steps)
        with threadpool_limits(limits=1):
            one = step_cost(n, args.density, args.seeds, args.steps)
        costs[n] = one
        print(f"{n:>4} {1e3 * default:>26.2f} {1e3 * one:>27.2f}")
    missing = [n for n in GRID_SIZES if n not in costs]
    if missing:
        print(f"\n(no estimate: the grid's sizes {missing} were not measured)")
        return
    serial = sum(GRID_DENSITIES * GRID_RUNS * MEAN_STEPS[n] * costs[n] for n in GRID_SIZES)
    parallel = serial / (args.workers * args.efficiency)
    goal = (f"inside the 8 h goal ({8 * 3600 / parallel:.1f}x margin)" if parallel <= 8 * 3600 else
            f"the 8 h goal needs c reduced {parallel / (8 * 3600):.1f}x")
    print(f"\n15,000-run swarm grid: T_serial ≈ {serial / 3600:.1f} h, on {args.workers} workers "
          f"(e = {args.efficiency}) ≈ {parallel / 3600:.1f} h; {goal}")
    print(f"after: {machine.line()}")


if __name__ == "__main__":
    main()
