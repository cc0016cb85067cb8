"""One run of a study: a task with a stable id, executed in the kinematic twin, summarized as one row.

A run id names the study, the cell and the scenario seed, e.g. ``swarm/n5-rho0.10/seed00042``; the same
design always produces the same ids, so a study folder can be resumed by id. `execute_task` is a plain
top-level function of one picklable argument: any `concurrent.futures.Executor` (process pool, Dask) can
run it. It never raises for a failing run: the exception becomes a row with outcome "error".

Row columns (see `pj_studies.store.SCHEMA` for types):
    run_id, study, cell        identity; cell is the folder name of the run's part
    n_havs, density, seed      N_H, ρ, scenario seed (`pj_core.scenario_random.random_scenario`)
    parameter, value           params study only: the varied parameter ("baseline", "tuned") and its value
    max_steps                  step cap (livelock beyond)
    outcome, error, traceback  "success" | "deadlock" | "livelock" | "error"; error text for "error"
    steps, sim_time_s, wall_time_s, jackknife_events, collision_events, chain_collision_events, replans,
    recheck_fallbacks          from the twin's summary
    affected_fraction          share of HAVs that did not reach all goals in a failed run (0 for success)
    n_affected                 their number
    mean_path_deviation        mean over HAVs of distance / planned Dubins length [-]
    mean_avg_speed             mean over HAVs of distance / driving time [m/s]
    hav_*                      per-HAV lists: n_trailers, radius [m], reached goals, distance [m],
                               avg_speed [m/s], path_deviation [-]
"""

from __future__ import annotations

import math
import time
import traceback
from dataclasses import dataclass, field
from typing import Any

import pj_kernels


def format_density(density: float) -> str:
    """ρ as it appears in a cell name: two decimals when that is exact (0.10), else repr (0.125)."""
    return f"{density:.2f}" if abs(density - round(density, 2)) < 1e-12 else repr(float(density))


def grid_cell(n_havs: int, density: float) -> str:
    """The cell name of a swarm or avoid-jack run, e.g. ``n5-rho0.10``."""
    return f"n{n_havs}-rho{format_density(density)}"


def make_run_id(study: str, cell: str, seed: int) -> str:
    """``study/cell/seedNNNNN`` (seed zero-padded to five digits, longer if it needs more)."""
    if "/" in cell or not cell:
        raise ValueError(f"cell name must be non-empty and contain no '/'; got {cell!r}")
    return f"{study}/{cell}/seed{seed:05d}"


@dataclass(frozen=True)
class RunTask:
    """One run: which scenario, which controller parameters, which cap.

    params is a `ControllerParams.to_dict()` mapping (plain data, cheap to pickle to a cluster); controller a
    `pj_core.protocol.ControllerSpec.to_dict()` ({"path": "package.module:Class", "params": {...}}), None =
    PreventJack with `params`.
    """

    study: str
    cell: str
    n_havs: int
    density: float
    seed: int
    max_steps: int
    params: dict[str, Any] = field(hash=False, compare=False)
    world: str = "torus"
    n_goals: int = 2
    parameter: str | None = None
    value: float | None = None
    controller: dict[str, Any] | None = field(default=None, hash=False, compare=False)

    @property
    def run_id(self) -> str:
        return make_run_id(self.study, self.cell, self.seed)


def _identity(task: RunTask) -> dict[str, Any]:
    return {
        "run_id": task.run_id, "study": task.study, "cell": task.cell, "n_havs": task.n_havs,
        "density": float(task.density), "parameter": task.parameter,
        "value": None if task.value is None else float(task.value), "seed": task.seed,
        "max_steps": task.max_steps,
    }


def execute_task(task: RunTask) -> dict[str, Any]:
    """Run `task` in the kinematic twin and return its row; an exception becomes an "error" row."""
    from pj_core.params import ControllerParams
    from pj_core.protocol import ControllerSpec
    from pj_core.run import RunParams
    from pj_core.scenario_random import random_scenario
    from pj_core.twin import Twin

    pj_kernels.install()  # a pool or Dask worker runs the compiled kernels as the `pj` command does
    started = time.perf_counter()
    try:
        scenario = random_scenario(task.n_havs, task.density, world=task.world, seed=task.seed,
                                   n_goals=task.n_goals)
        params = ControllerParams.from_dict(task.params)
        controller = None if task.controller is None else ControllerSpec.from_dict(task.controller)
        result = Twin(scenario, params, RunParams(max_steps=task.max_steps), controller=controller).run(
            record_trace=False)
    except Exception as error:  # a failing run is data, not a reason to stop the study
        return error_row(task, error, time.perf_counter() - started)
    return summary_row(task, result.summary)


def error_row(task: RunTask, error: BaseException | str, wall_time_s: float = math.nan) -> dict[str, Any]:
    """The row of a run that raised (or whose worker died): outcome "error" and the message."""
    if isinstance(error, BaseException):
        message = f"{type(error).__name__}: {error}".splitlines()[0]
        trace = "".join(traceback.format_exception(error))
    else:
        message, trace = error, None
    return {**_identity(task), "outcome": "error", "error": message, "traceback": trace,
            "wall_time_s": float(wall_time_s)}


def _mean(values: list[float | None]) -> float | None:
    finite = [v for v in values if v is not None and math.isfinite(v)]
    return sum(finite) / len(finite) if finite else None


def summary_row(task: RunTask, summary: dict[str, Any]) -> dict[str, Any]:
    """The row of a finished run, from the twin's JSON summary."""
    havs = summary["havs"]
    n_goals = task.n_goals
    reached = [int(h["reached"]) for h in havs]
    failed = summary["outcome"] != "success"
    return {
        **_identity(task),
        "outcome": summary["outcome"],
        "error": None,
        "traceback": None,
        "steps": int(summary["steps"]),
        "sim_time_s": float(summary["sim_time_s"]),
        "wall_time_s": float(summary["wall_time_s"]),
        "jackknife_events": int(summary["jackknife_events"]),
        "collision_events": int(summary["collision_events"]),
        "chain_collision_events": int(summary["chain_collision_events"]),
        "replans": int(summary["replans"]),
        "recheck_fallbacks": int(summary["recheck_fallbacks"]),
        "affected_fraction": float(summary["affected_fraction"]),
        "n_affected": sum(r < n_goals for r in reached) if failed else 0,
        "mean_path_deviation": _mean([h["path_deviation"] for h in havs]),
        "mean_avg_speed": _mean([h["avg_speed"] for h in havs]),
        "hav_n_trailers": [len(h["lengths"]) - 1 for h in havs],
        "hav_radius": [float(h["radius"]) for h in havs],
        "hav_reached": reached,
        "hav_distance": [float(h["distance"]) for h in havs],
        "hav_avg_speed": [None if h["avg_speed"] is None else float(h["avg_speed"]) for h in havs],
        "hav_path_deviation": [None if h["path_deviation"] is None else float(h["path_deviation"]) for h in havs],
    }
