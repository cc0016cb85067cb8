"""The actuated twin: identified lags, open-loop replay errors against MuJoCo, cost per control step.

    PYTHONPATH=. python benchmarks/bench_actuated.py

Replay: the physics scene runs each shipped scene closed loop (baggage-tractor controller) and records its
decisions; both twins drive the same fleet through them open loop (`pj_mujoco.harness.replay`). Cost: closed-loop
runs of the same scenario in the ideal and in the actuated twin, no trace, wall time per control step
(controller included; the actuated twin's own substeps reported apart).
"""

from __future__ import annotations

import os
import time

import numpy as np

from pj_app.scenarios import find as find_scenario
from pj_core.params import load_preset
from pj_core.run import RunParams
from pj_core.twin import Twin
from pj_mujoco.harness.actuated import actuated_twin
from pj_mujoco.harness.replay import replay_errors
from pj_mujoco.identify.actuators import identify


def main() -> None:
    params = load_preset("baggage-tractor")
    print("Identified servos (10 ms):")
    for name in ("baggage-2cart", "baggage-4cart"):
        item = identify(name)
        print(f"  {name}: tau_v {item.speed_lag:.4f} s, T_v {item.speed_delay:.3f} s, K_v {item.speed_gain:.4f}, "
              f"rms {item.speed_rms:.4f} m/s; tau_phi {item.steering_lag:.4f} s, T_phi {item.steering_delay:.3f} s, "
              f"K_phi {item.steering_gain:.4f}, rms {np.degrees(item.steering_rms):.4f} deg")
    for name in ("three-havs", "ten-havs"):
        replay = replay_errors(find_scenario(name), params, max_steps=8000)
        print(f"\n{name}: replay of {replay.steps} physics decisions, rear-axle error per HAV [m]")
        for twin in ("actuated", "ideal"):
            print(f"  {twin:<8} max  {np.array2string(replay.max(twin), precision=3, max_line_width=200)}")
            print(f"  {twin:<8} mean {np.array2string(replay.mean(twin), precision=3, max_line_width=200)}")
    print(f"\nCost per control step (closed loop, no trace; load average {os.getloadavg()[0]:.1f}):")
    for name in ("three-havs", "ten-havs"):
        scenario, run = find_scenario(name), RunParams(max_steps=2000)
        started = time.perf_counter()
        ideal = Twin(scenario, params, run).run(record_trace=False)
        ideal_cost = (time.perf_counter() - started) / ideal.summary["steps"]
        twin = actuated_twin(scenario, params, run)
        started = time.perf_counter()
        actuated = twin.run(record_trace=False)
        steps = actuated.summary["steps"]
        cost = (time.perf_counter() - started) / steps
        print(f"  {name}: ideal {ideal_cost * 1e3:.3f} ms ({ideal.summary['steps']} steps), actuated "
              f"{cost * 1e3:.3f} ms ({steps} steps; of it actuators + kinematics "
              f"{actuated.summary['actuated_s'] / steps * 1e3:.3f} ms)")


if __name__ == "__main__":
    main()
