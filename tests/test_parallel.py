"""Independent simulations side by side in processes: the same results as one after the other, bit
for bit, and one BLAS thread per pool worker."""

import numpy as np
import pandas as pd
import pytest

from pj_app import scenarios
from pj_core.params import load_preset
from pj_core.run import RunParams
from pj_mujoco.harness import compare
from pj_mujoco.params import PhysicsParams
from pj_studies.executors import ProcessPoolBackend

PARAMS = load_preset("baggage-tractor")
RUN = RunParams(max_steps=150)


@pytest.fixture(scope="module")
def pool():
    with ProcessPoolBackend(2) as backend:
        yield backend.executor


def blas_threads() -> list[int]:
    from threadpoolctl import threadpool_info

    return [info["num_threads"] for info in threadpool_info() if info["user_api"] == "blas"]


def assert_same_comparison(a: compare.Comparison, b: compare.Comparison) -> None:
    assert list(a.runs) == list(b.runs) and a.errors == b.errors
    for name in a.runs:
        assert a.runs[name].summary["steps"] == b.runs[name].summary["steps"], name
        for column, values in a.runs[name].trace.items():
            assert np.array_equal(values, b.runs[name].trace[column], equal_nan=True), (name, column)
    pd.testing.assert_frame_equal(a.per_pair, b.per_pair, check_exact=True)
    pd.testing.assert_frame_equal(a.per_hav, b.per_hav, check_exact=True)


def same_row(a: dict, b: dict) -> bool:
    """Equal rows, NaN equal to NaN, the wall-clock real-time factor left out."""
    keys = set(a) - {"physics_real_time_factor"}
    return keys == set(b) - {"physics_real_time_factor"} and all(
        a[k] == b[k] or (isinstance(a[k], float) and np.isnan(a[k]) and np.isnan(b[k])) for k in keys)


def test_a_comparison_in_processes_is_the_serial_one_bit_for_bit(pool):
    scenario = scenarios.find("three-havs")
    serial = compare.compare(scenario, PARAMS, RUN, context_hav=None)
    parallel = compare.compare(scenario, PARAMS, RUN, context_hav=None, executor=pool)
    assert set(parallel.runs) == {"twin", "actuated", "physics"}
    assert_same_comparison(serial, parallel)


def test_a_sweep_in_processes_is_the_serial_one_bit_for_bit(pool):
    scenario = scenarios.find("three-havs")
    settings = [PhysicsParams(acceleration=1.0), PhysicsParams(acceleration=4.0)]
    serial = list(compare.compare_settings(scenario, PARAMS, RUN, settings, context_hav=None,
                                           simulators=("twin", "physics")))
    parallel = list(compare.compare_settings(scenario, PARAMS, RUN, settings, context_hav=None,
                                             simulators=("twin", "physics"), executor=pool))
    assert len(serial) == len(parallel) == 2
    # the settings differ, so a mix-up of the runs would show
    assert not np.array_equal(serial[0].physics.trace["x"], serial[1].physics.trace["x"])
    for a, b in zip(serial, parallel, strict=True):
        assert_same_comparison(a, b)
        assert same_row(a.run_summary(), b.run_summary())


def test_progress_callbacks_are_refused_with_an_executor(pool):
    with pytest.raises(ValueError, match="executor=None"):
        compare.compare(scenarios.find("three-havs"), PARAMS, RUN, on_step=lambda *a: None, executor=pool)


def test_a_pool_worker_runs_blas_on_one_thread(pool):
    assert all(n == 1 for n in pool.submit(blas_threads).result())
    assert pool.submit(blas_threads).result()  # numpy's BLAS was found at all
