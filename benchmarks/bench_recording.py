"""What the Rerun recording costs, against the run it records: the 10-HAV scene (`ten-havs`) by default.

    PYTHONPATH=. python benchmarks/bench_recording.py
    PYTHONPATH=. python benchmarks/bench_recording.py --scenario three-havs --simulators twin,actuated,physics

Runs `pj compare`'s comparison (baggage-tractor controller, context maps of every HAV recorded, as the
command does) once, then writes its recording (`pj_app.recording.write_comparison_recording`) `--repeat`
times into a temporary folder and reports the best and median wall time, as a ratio to the comparison's
own wall time (the simulator runs and the measures), and the file size. Logging is bulk: one
`send_columns` per entity and component; the count of those calls is printed too. The load average is
printed beside the numbers: the machine is shared, compare ratios taken at similar load.
"""

from __future__ import annotations

import argparse
import os
import statistics
import tempfile
import time
from pathlib import Path
from unittest import mock

import rerun as rr

from pj_app import recording, scenarios
from pj_core.params import load_preset
from pj_mujoco.harness import compare
from pj_mujoco.params import COMPARISON_RUN


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--scenario", default="ten-havs")
    parser.add_argument("--simulators", default="twin,actuated,physics")
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    scenario = scenarios.find(args.scenario)
    simulators = tuple(args.simulators.split(","))
    load_before = os.getloadavg()[0]
    started = time.perf_counter()
    result = compare.compare(scenario, load_preset("baggage-tractor"), COMPARISON_RUN, context_hav=0,
                             simulators=simulators)
    run_time = time.perf_counter() - started
    steps = {sim: run.summary["steps"] for sim, run in result.runs.items()}
    print(f"{args.scenario}: {len(scenario.havs)} HAVs, steps {steps}; comparison {run_time:.1f} s "
          f"(load average {load_before:.1f})")

    times, size, calls = [], 0, 0
    with tempfile.TemporaryDirectory() as folder:
        for k in range(args.repeat):
            path = Path(folder) / f"recording{k}.rrd"
            with mock.patch.object(rr.RecordingStream, "send_columns", autospec=True,
                                   side_effect=rr.RecordingStream.send_columns) as counted:
                started = time.perf_counter()
                recording.write_comparison_recording(path, result, follow=0)
                times.append(time.perf_counter() - started)
            size, calls = path.stat().st_size, counted.call_count
    best, median = min(times), statistics.median(times)
    print(f"recording: best {best:.2f} s, median {median:.2f} s of {args.repeat} = {best / run_time:.3f} "
          f"(best) / {median / run_time:.3f} (median) of the comparison's time; {size / 1e6:.1f} MB, "
          f"{calls} send_columns calls (load average {os.getloadavg()[0]:.1f})")


if __name__ == "__main__":
    main()
