"""The study runner: submit the runs not yet on disk to an Executor, write each one as it finishes.

Written against `concurrent.futures.Executor` only (see `pj_studies.executors` for the backends); the
scheduling is the executor's, this loop only keeps a bounded window of runs in flight so that finished
runs reach the disk at once and a dead worker costs little.

Failures, and what each costs:
    a run raises            `execute_task` returns an "error" row with the message; the others go on.
                            `retry_errors=True` (`--retry-errors`) runs such runs again.
    a pool worker dies      (SIGKILL, out of memory) the stdlib pool breaks and fails every run in flight
                            with BrokenProcessPool. Nothing of theirs was written; the runner makes a new
                            pool and runs those suspects again one at a time, so the run that kills its worker
                            is found and recorded as an "error" row while the bystanders finish normally.
    a Dask worker dies      Dask reschedules its task itself; after Dask gives up (KilledWorker) the run is
                            recorded as an "error" row.
    the main process dies   only the runs in flight are lost: every finished run is already a part on disk,
                            and the same command resumes with the rest. Pool workers notice that their
                            parent is gone and exit within a second (`executors.exit_with_parent`).
    a part is damaged       (truncated, another schema, another run's row) resuming finds it (every part is
                            read back, `StudyStore.verify`), moves it to DIR/quarantine/ and runs it again.
    two instances, one DIR  the folder is locked while a study runs (`StudyStore.locked`): the second one
                            says who holds it and stops, or waits with wait=True (`pj study --wait`).
"""

from __future__ import annotations

import sys
import time
from collections import Counter, deque
from collections.abc import Callable, Sequence
from concurrent.futures import FIRST_COMPLETED, CancelledError, Future, wait
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass, field
from typing import Any

from pj_core.checks import is_integer
from pj_core.params import load_preset, save_preset
from pj_studies.executors import Backend
from pj_studies.runs import RunTask, error_row, execute_task
from pj_studies.store import StudyStore, store_for
from pj_studies.studies import ParamsDesign, describe_optima, missing_runs, pick_optima, tuned_params

WORKER_DIED = "worker process died while running this run (killed, or out of memory)"


@dataclass
class RunnerResult:
    """What one `run_tasks` call did."""

    total: int
    done_before: int
    ran: int = 0
    outcomes: Counter = field(default_factory=Counter)
    pool_restarts: int = 0
    wall_s: float = 0.0


def run_tasks(tasks: Sequence[RunTask], store: StudyStore, backend: Backend, *,
              execute: Callable[[RunTask], dict[str, Any]] = execute_task, progress: bool = True,
              retry_errors: bool = False, description: str = "runs") -> RunnerResult:
    """Run every task whose part is not in `store` yet; return counts. Tasks must have distinct run ids.

    execute: a picklable top-level function RunTask -> row (`execute_task`; tests pass fakes).
    """
    from tqdm import tqdm

    ids = [task.run_id for task in tasks]
    if len(set(ids)) != len(ids):
        duplicated = sorted(k for k, c in Counter(ids).items() if c > 1)
        raise ValueError(f"duplicate run ids in the design: {duplicated[:3]}")
    study = tasks[0].study if tasks else ""
    done = store.done_ids(study, include_errors=not retry_errors) if tasks else set()
    todo = deque(task for task in tasks if task.run_id not in done)
    result = RunnerResult(total=len(tasks), done_before=len(tasks) - len(todo))
    if not todo:
        return result

    bar = tqdm(total=len(tasks), initial=result.done_before, desc=description, unit="run", file=sys.stderr,
               disable=not progress, dynamic_ncols=True, smoothing=0.05)
    suspects: deque[RunTask] = deque()
    in_flight: dict[Future, tuple[RunTask, bool]] = {}  # future -> (task, submitted alone)
    started = time.perf_counter()

    def record(row: dict[str, Any], task: RunTask) -> None:
        if row.get("run_id") != task.run_id:
            raise RuntimeError(f"execute returned run id {row.get('run_id')!r} for task {task.run_id!r}")
        store.write_row(row)
        result.ran += 1
        result.outcomes[row["outcome"]] += 1
        bar.update(1)
        bar.set_postfix({k: result.outcomes[k] for k in ("success", "deadlock", "livelock", "error")
                         if result.outcomes[k]}, refresh=False)

    def submit(task: RunTask, alone: bool) -> bool:
        try:
            in_flight[backend.executor.submit(execute, task)] = (task, alone)
            return True
        except BrokenProcessPool:
            (suspects if alone else todo).appendleft(task)
            return False

    try:
        while todo or suspects or in_flight:
            pool_ok = True
            if suspects:  # after a worker died: its runs again, one at a time, to find the killer
                if not in_flight:
                    pool_ok = submit(suspects.popleft(), alone=True)
            else:
                while pool_ok and todo and len(in_flight) < backend.window():
                    pool_ok = submit(todo.popleft(), alone=False)
            broken: list[tuple[RunTask, bool]] = []
            if in_flight:
                finished, _ = wait(in_flight, return_when=FIRST_COMPLETED)
                broken += _collect(finished, in_flight, record)
            if broken or not pool_ok:
                # A broken pool fails every future still in flight: gather them all, then start afresh.
                if in_flight:
                    finished, _ = wait(in_flight)
                    broken += _collect(finished, in_flight, record)
                for task, alone in broken:
                    if alone:
                        record(error_row(task, WORKER_DIED), task)
                    else:
                        suspects.append(task)
                if not backend.recreatable:
                    raise RuntimeError(f"{backend.description} broke and cannot be recreated")
                backend.recreate()
                result.pool_restarts += 1
    finally:
        result.wall_s = time.perf_counter() - started
        bar.close()
    return result


def _collect(finished, in_flight: dict, record) -> list[tuple[RunTask, bool]]:
    """Write the rows of finished futures; return the (task, alone) pairs lost to a broken pool."""
    broken = []
    for future in finished:
        task, alone = in_flight.pop(future)
        try:
            row = future.result()
        except BrokenProcessPool:
            broken.append((task, alone))
            continue
        except (CancelledError, OSError, TimeoutError):
            raise  # the executor itself failed (e.g. lost the Dask scheduler): what is written stays written
        except Exception as error:
            if type(error).__name__ == "KilledWorker":  # Dask gave up on a task whose workers kept dying
                row = error_row(task, f"{WORKER_DIED}; Dask: {error}")
            else:  # `execute` raised (execute_task catches its own errors; other execute functions may not)
                row = error_row(task, error)
        record(row, task)
    return broken


# --- a whole study into a folder -----------------------------------------------------------------------


@dataclass
class StudyOutcome:
    """What `run_study` did: per phase results, missing runs, and (params study) the optima."""

    results: list[RunnerResult]
    missing: int
    optima: Any = None
    tuned: Any = None
    preset_paths: tuple = ()


def open_study(design, out, log: Callable[[str], None] = print) -> StudyStore:
    """The study folder for `design`: created, writable, holding this design (or new), bad parts quarantined.

    Call it with the folder's lock held (`StudyStore.locked`), as `run_study` does.
    """
    store = store_for(design, out)
    store.prepare()
    store.check_or_write_manifest(design.study, design.identity(), design.runs)
    store.remove_stale_temp_files()
    store.verify(design.study, log=log)
    return store


def run_study(design, out, *, workers: int | None = None, scheduler: str | None = None,
              scheduler_timeout: float = 5.0, progress: bool = True, retry_errors: bool = False,
              execute: Callable[[RunTask], dict[str, Any]] | None = None, preset_paths: Sequence = (),
              log: Callable[[str], None] = print, wait: bool = False) -> StudyOutcome:
    """Run (or resume) `design` into folder `out` and, for the params study, pick and save the tuned set.

    design: a `GridDesign` or `ParamsDesign` (pj_studies.studies) or a `ValidationDesign` (pj_studies.validation);
    the backend comes from workers/scheduler (`pj_studies.executors.open_backend`). execute: the run function
    (default: the design's `execute`, else `execute_task`). preset_paths: the files the params study saves
    its tuned preset to (none: not saved; nothing is written outside `out` unless named here).
    wait: if another process holds the folder's lock, wait for it (else `StudyLocked`, a ValueError).
    """
    if workers is not None and not (is_integer(workers) and workers >= 1):
        raise ValueError(f"workers must be an integer >= 1; got {workers!r}")  # before the folder is made
    if execute is None:
        execute = getattr(design, "execute", execute_task)
    store = StudyStore(out)
    store.prepare()
    with store.locked(wait=wait, log=log):
        return _run_study(design, out, workers=workers, scheduler=scheduler, scheduler_timeout=scheduler_timeout,
                          progress=progress, retry_errors=retry_errors, execute=execute, preset_paths=preset_paths,
                          log=log)


def _run_study(design, out, *, workers, scheduler, scheduler_timeout, progress, retry_errors, execute,
               preset_paths, log) -> StudyOutcome:
    from pj_studies.executors import open_backend

    store = open_study(design, out, log=log)
    tasks = design.tasks()
    with open_backend(workers, scheduler, scheduler_timeout) as backend:
        log(f"{design.study} study: {len(tasks):,} runs in {len({t.cell for t in tasks})} cells "
            f"-> {store.root}; {backend.description}")
        first = run_tasks(tasks, store, backend, execute=execute, progress=progress, retry_errors=retry_errors,
                          description=design.study)
        outcome = StudyOutcome([first], missing=missing_runs(store, tasks))
        if not isinstance(design, ParamsDesign) or outcome.missing:
            return outcome

        rows = store.read_table(columns=["run_id", "parameter", "value", "seed", "outcome"]).to_pandas()
        rows = rows[rows["run_id"].isin({t.run_id for t in tasks})]
        optima = pick_optima(rows, design)
        tuned = tuned_params(optima, design)
        optima.to_csv(store.root / "optima.csv", index=False)
        log(f"tuned set: {describe_optima(optima)}")
        for path in preset_paths:
            save_preset(tuned, path, f"tuned by `pj study params` ({len(rows)} runs, {design.runs} "
                        f"scenarios of {design.n_havs} HAVs at rho={design.density:g}, cap {design.max_steps}): "
                        f"{describe_optima(optima)}")
            if load_preset(path) != tuned:
                raise RuntimeError(f"the preset saved to {path} does not load back as the tuned set")
            log(f"saved preset {path}")
        second = run_tasks(design.tuned_tasks(tuned), store, backend, execute=execute, progress=progress,
                           retry_errors=retry_errors, description="tuned")
        all_tasks = tasks + design.tuned_tasks(tuned)
        return StudyOutcome([first, second], missing_runs(store, all_tasks), optima, tuned, tuple(preset_paths))
