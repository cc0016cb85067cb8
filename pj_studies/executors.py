"""Where runs execute: every backend is a `concurrent.futures.Executor`, so the runner has one loop.

    workers=1                  `InProcessExecutor`: runs each task at submit, in this process (serial;
                               a debugger and monkeypatching work)
    workers=N (N > 1)          the stdlib `ProcessPoolExecutor` (spawned processes, ~0.1 ms per task)
    scheduler="local"          a Dask `LocalCluster` with N single-threaded worker processes
    scheduler="tcp://host:port" an existing Dask scheduler: `Client(address).get_executor()` (~1.5 ms per
                               task); its workers need this package installed (pip install -e . there)

Each pool worker runs BLAS and OpenMP on one thread (`one_blas_thread`): the workers already fill the CPUs,
and OpenBLAS's own threads made the controller's upsampling matmul about 3x dearer in CPU from ~30 HAVs on
(docs/results/speed.md). Dask's nanny sets the same variables for its workers (OMP_NUM_THREADS=1 and the like) itself.
Dask is imported only on the Dask paths. `Backend.window()` is how many tasks the runner keeps in flight
(twice the workers, so none idles); `Backend.recreate()` replaces a process pool that a dead worker broke.
Pool workers die with their parent: each one watches its parent's pid (`exit_with_parent`), so a SIGKILL
of `pj study` leaves neither workers nor, once they are gone, multiprocessing's resource tracker behind.
"""

from __future__ import annotations

import logging
import multiprocessing
import os
import threading
import time
from concurrent.futures import Executor, Future, ProcessPoolExecutor


def default_workers() -> int:
    """The CPUs this process may use (the `--workers` default)."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not Linux
        return os.cpu_count() or 1


PARENT_POLL_S = 0.2
"""How often a pool worker checks that its parent is alive [s]: an orphan exits within this time."""


def exit_with_parent(parent_pid: int) -> None:
    """Pool-worker initializer: exit at once when process `parent_pid` is no longer this one's parent.

    A daemon thread polls os.getppid() (an orphan is re-parented to init or a subreaper), which works on
    every POSIX system and does not depend on which thread of the parent spawned the worker (Linux's
    PR_SET_PDEATHSIG fires when that thread ends, not the process).
    """
    if os.getppid() != parent_pid:
        os._exit(1)

    def watch() -> None:
        while True:
            time.sleep(PARENT_POLL_S)
            if os.getppid() != parent_pid:
                os._exit(1)

    threading.Thread(target=watch, name="exit-with-parent", daemon=True).start()


BLAS_THREAD_VARIABLES = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "BLIS_NUM_THREADS",
                         "VECLIB_MAXIMUM_THREADS", "NUMEXPR_NUM_THREADS")
"""The environment variables that size the BLAS / OpenMP thread pools of numpy's and scipy's libraries."""


def one_blas_thread() -> None:
    """Pool-worker initializer: one BLAS / OpenMP thread in this process. The variables cover a library not
    loaded yet, threadpoolctl one that is (a spawned worker has imported numpy by the time it runs this)."""
    from threadpoolctl import threadpool_limits

    for name in BLAS_THREAD_VARIABLES:
        os.environ[name] = "1"
    threadpool_limits(limits=1)


def init_worker(parent_pid: int) -> None:
    """The process pools' initializer: `exit_with_parent` and `one_blas_thread`."""
    exit_with_parent(parent_pid)
    one_blas_thread()


class InProcessExecutor(Executor):
    """Runs each submitted call immediately in the calling process; the future is already done."""

    def submit(self, fn, /, *args, **kwargs) -> Future:
        future: Future = Future()
        try:
            future.set_result(fn(*args, **kwargs))
        except Exception as error:
            future.set_exception(error)
        return future


class Backend:
    """An executor plus what the runner needs to know about it."""

    recreatable = False

    def __init__(self, executor: Executor, description: str, slots: int):
        self.executor = executor
        self.description = description
        self.slots = slots

    def window(self) -> int:
        return max(1, 2 * self.slots) if self.slots > 1 else 1

    def recreate(self) -> None:
        raise RuntimeError(f"{self.description} cannot be recreated")

    def close(self) -> None:
        self.executor.shutdown(wait=True, cancel_futures=True)

    def __enter__(self) -> Backend:
        return self

    def __exit__(self, *exc) -> None:
        self.close()


class ProcessPoolBackend(Backend):
    recreatable = True

    def __init__(self, workers: int):
        self.context = multiprocessing.get_context("spawn")
        super().__init__(self._new_pool(workers), f"process pool with {workers} workers", workers)

    def _new_pool(self, workers: int) -> ProcessPoolExecutor:
        return ProcessPoolExecutor(max_workers=workers, mp_context=self.context, initializer=init_worker,
                                   initargs=(os.getpid(),))

    def recreate(self) -> None:
        self.executor.shutdown(wait=False, cancel_futures=True)
        self.executor = self._new_pool(self.slots)

    def close(self) -> None:
        self.executor.shutdown(wait=True, cancel_futures=True)


class DaskBackend(Backend):
    """A Dask client's executor; `slots` follows the cluster's thread count (workers may join later)."""

    def __init__(self, client, cluster=None):
        self.client, self.cluster = client, cluster
        self._checked = 0.0
        where = "local Dask cluster" if cluster is not None else f"Dask scheduler {client.scheduler.address}"
        super().__init__(client.get_executor(), where, self._threads())
        self.description = f"{where} ({self.slots} worker threads)"

    def _threads(self) -> int:
        return max(1, sum(self.client.nthreads().values()))

    def window(self) -> int:
        now = time.monotonic()
        if now - self._checked > 5.0:
            self.slots, self._checked = self._threads(), now
        return 2 * self.slots

    def close(self) -> None:
        try:
            self.executor.shutdown(wait=False)
        finally:
            self.client.close()
            if self.cluster is not None:
                self.cluster.close()


def open_backend(workers: int | None = None, scheduler: str | None = None, timeout: float = 5.0) -> Backend:
    """The backend for `--workers` / `--scheduler` (see the module docstring).

    Raises ValueError for bad values, a missing Dask, or a scheduler not reached within `timeout` [s].
    """
    workers = default_workers() if workers is None else workers
    if not (isinstance(workers, int) and workers >= 1):
        raise ValueError(f"workers must be an integer >= 1; got {workers!r}")
    if scheduler is None:
        return Backend(InProcessExecutor(), "in-process, serial", 1) if workers == 1 \
            else ProcessPoolBackend(workers)
    try:
        from dask.distributed import Client, LocalCluster
    except ImportError:
        raise ValueError("--scheduler needs Dask: pip install 'prevent-jack-testbed[dask]'") from None
    if scheduler == "local":
        cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                               dashboard_address=None, silence_logs=logging.ERROR)
        return DaskBackend(Client(cluster), cluster)
    if not (timeout > 0):
        raise ValueError(f"scheduler timeout must be > 0 s; got {timeout!r}")
    try:
        client = Client(scheduler, timeout=timeout)
    except (OSError, TimeoutError) as error:
        reason = str(error).splitlines()[0] if str(error) else type(error).__name__
        raise ValueError(f"cannot reach the Dask scheduler at {scheduler!r} within {timeout:g} s ({reason})") \
            from None
    except (TypeError, ValueError) as error:
        raise ValueError(f"bad Dask scheduler address {scheduler!r}: {error}") from None
    return DaskBackend(client)
