"""Physics-only real-time factors of the generated baggage fleets, and the largest good timestep.

    .venv/bin/python benchmarks/bench_physics.py            # full table (about a minute)
    .venv/bin/python benchmarks/bench_physics.py --quick    # fewer steps

Real-time factor = simulated seconds / wall seconds of `mj_step` alone (one core, no controller, no
Python per step beyond the loop: the commands are set once), for 1, 3 and 10 vehicles with 2 and 4 carts
driving a steady 12° turn at 3 m/s; beside the 4-cart fleet model, the split model of the same vehicles (one
MjModel each, `pj_mujoco.sim.split`) stepped by `mujoco.batch` five substeps a call on one and on two threads:
the physics-only floors of benchmarks/bench_scene.py's variants. The machine's load is printed: on a shared
2-core machine the wall figures fall with it, and the two-thread one only gains on an idle second core.
The timestep sweep drives one 4-cart vehicle through the same turn
(with the CommandShaper, like the tests) and reports the largest steady-state articulation error
against the kinematic model; a timestep is "good" while that stays below the tests' 0.1° tolerance and
no MuJoCo warning fires. Beside it: the speed and steering step responses (peak acceleration over
a_max, peak steering rate over its limit), which a timestep must also keep near 1.
"""

from __future__ import annotations

import argparse
import math
import time

import mujoco
import numpy as np
from machine import Machine
from mujoco import batch as mujoco_batch

from pj_core.actuation import CommandShaper
from pj_core.vehicle import articulation
from pj_mujoco.model import mjcf
from pj_mujoco.model.vehicle_spec import hitch_offsets, kinematic_lengths, preset, steady_state_articulation
from pj_mujoco.params import PhysicsParams
from pj_mujoco.sim import split, state

PHI = math.radians(12.0)
SPEED = 3.0
TOLERANCE_DEG = 0.1
STEP_TOLERANCE = 0.05
"""A step response may exceed its limit by 5 % (the tests allow 2 % at the default timestep)."""
TIMESTEPS = (0.002, 0.005, 0.01, 0.02, 0.03, 0.04, 0.05)


def real_time_factor(name: str, n_vehicles: int, timestep: float, seconds: float) -> tuple[float, float]:
    """(real-time factor, solver iterations per step) of mj_step for a fleet in a steady turn."""
    spec = preset(name)
    model = mjcf.fleet_spec(spec, mjcf.side_by_side_poses(n_vehicles, spec), timestep=timestep).compile()
    data = mujoco.MjData(model)
    for handles in state.fleet_handles(model):
        state.write_command(data, handles, SPEED, PHI)
    for _ in range(round(1.0 / timestep)):  # spin up: the ramps are not what we time
        mujoco.mj_step(model, data)
    steps = round(seconds / timestep)
    iterations = 0
    start = time.perf_counter()
    for _ in range(steps):
        mujoco.mj_step(model, data)
        iterations += data.solver_niter[0]
    wall = time.perf_counter() - start
    warnings = sum(w.number for w in data.warning)
    if warnings:
        raise RuntimeError(f"{name} x{n_vehicles} at {timestep} s: {warnings} MuJoCo warnings")
    return steps * timestep / wall, iterations / steps


def split_real_time_factor(name: str, n_vehicles: int, timestep: float, seconds: float, threads: int) -> float:
    """Real-time factor of the same fleet as one model per vehicle in a mujoco.batch, 5 substeps per call (each
    model as `pj_mujoco.sim.split` builds it: `split.physics_model`)."""
    spec = preset(name)
    models = [split.physics_model(mjcf.fleet_spec(spec, [pose], timestep=timestep))
              for pose in mjcf.side_by_side_poses(n_vehicles, spec)]
    batch = mujoco_batch.Batch(models[0], n_vehicles, threads)
    batch.set_models(models)
    batch.reset()
    data = mujoco.MjData(models[0])
    state.write_command(data, state.vehicle_handles(models[0], 0), SPEED, PHI)
    batch.bind("ctrl")[:] = data.ctrl
    substeps = 5
    batch.step(nstep=round(1.0 / timestep))  # spin up
    calls = max(1, round(seconds / timestep / substeps))
    start = time.perf_counter()
    for _ in range(calls):
        batch.step(nstep=substeps)
    wall = time.perf_counter() - start
    if (batch.warning[..., 1] > 0).any():
        raise RuntimeError(f"{name} x{n_vehicles} split at {timestep} s: MuJoCo warnings")
    return calls * substeps * timestep / wall


def steady_state_error(timestep: float, duration: float = 30.0) -> tuple[float, int]:
    """(max |articulation error| [deg], number of warnings) of one 4-cart vehicle after `duration` of turning."""
    spec = preset("baggage-4cart")
    model = mjcf.vehicle_spec_model(spec, timestep=timestep).compile()
    data = mujoco.MjData(model)
    handles = state.vehicle_handles(model, 0)
    shaper = CommandShaper(spec.actuators, spec.tractor.steering_range)
    while data.time < duration:
        state.write_command(data, handles, *shaper.step(SPEED, PHI, timestep))
        mujoco.mj_step(model, data)
    lengths = kinematic_lengths(spec)
    reference = steady_state_articulation(lengths, hitch_offsets(spec), lengths[0] / math.tan(PHI))
    physical = articulation(state.read_state(model, data, handles).headings)
    error = float(np.degrees(np.max(np.abs(physical - np.array(reference)))))
    return error, int(sum(w.number for w in data.warning))


def step_responses(timestep: float) -> tuple[float, float]:
    """(peak acceleration / a_max, peak steering rate / limit) of one 2-cart vehicle: a speed step
    0 -> 3 m/s and then a steering step 0 -> 25°, both through the CommandShaper (as in the tests)."""
    spec = preset("baggage-2cart")
    model = mjcf.vehicle_spec_model(spec, timestep=timestep).compile()
    data = mujoco.MjData(model)
    handles = state.vehicle_handles(model, 0)
    shaper = CommandShaper(spec.actuators, spec.tractor.steering_range)
    speeds, steering = [], []
    while data.time < 7.0:
        phi = math.radians(25.0) if data.time > 5.0 else 0.0
        state.write_command(data, handles, *shaper.step(SPEED, phi, timestep))
        mujoco.mj_step(model, data)
        observed = state.read_state(model, data, handles)
        speeds.append(observed.speed)
        steering.append(observed.steering)
    window = max(1, round(0.05 / timestep))
    speeds, steering = np.array(speeds), np.array(steering)
    acceleration = (speeds[window:] - speeds[:-window]) / (window * timestep)
    rate = np.diff(steering) / timestep
    return float(acceleration.max() / spec.actuators.acceleration), float(rate.max() / spec.actuators.steering_rate)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="time 2 simulated seconds per cell instead of 10")
    parser.add_argument("--timestep", type=float, default=PhysicsParams.timestep)
    args = parser.parse_args()
    seconds = 2.0 if args.quick else 10.0

    machine = Machine()
    print(f"Real-time factors (sim s / wall s), timestep {args.timestep * 1e3:g} ms, "
          f"{SPEED} m/s, {math.degrees(PHI):g}° turn; before: {machine.line()}")
    print(f"{'vehicles':>8} | {'2 carts':>16} | {'4 carts':>16} | {'4 carts split':>13} | {'split 2 thr':>11}")
    for n in (1, 3, 10):
        cells = []
        for name in ("baggage-2cart", "baggage-4cart"):
            rtf, iterations = real_time_factor(name, n, args.timestep, seconds)
            cells.append(f"{rtf:7.1f}x ({iterations:.1f} it)")
        split = [f"{split_real_time_factor('baggage-4cart', n, args.timestep, seconds, t):7.1f}x" for t in (1, 2)]
        print(f"{n:>8} | {cells[0]:>16} | {cells[1]:>16} | {split[0]:>13} | {split[1]:>11}")
    print(f"after: {machine.line()}")

    print(f"\nSteady-state articulation error, 4 carts, vs timestep (good: < {TOLERANCE_DEG}°, no warnings)")
    print(f"{'dt [ms]':>8} | {'max error [deg]':>15} | {'warnings':>8} | {'a_peak/a_max':>12} | "
          f"{'rate/limit':>10} | {'10x4 RTF':>8}")
    largest_steady, largest_good = None, None
    steady_so_far = good_so_far = True
    for timestep in TIMESTEPS:
        try:
            error, warnings = steady_state_error(timestep)
        except Exception as failure:  # a diverged run is a bad timestep, not a crash of the benchmark
            print(f"{timestep * 1e3:>8g} | {'failed':>15} | {type(failure).__name__}")
            steady_so_far = good_so_far = False
            continue
        steady = math.isfinite(error) and error < TOLERANCE_DEG and warnings == 0
        try:
            rtf = f"{real_time_factor('baggage-4cart', 10, timestep, 2.0)[0]:7.1f}x"
        except RuntimeError:
            rtf = "warns"
        accel, rate = step_responses(timestep)
        good = steady and accel <= 1 + STEP_TOLERANCE and rate <= 1 + STEP_TOLERANCE
        print(f"{timestep * 1e3:>8g} | {error:>15.4f} | {warnings:>8} | {accel:>12.3f} | {rate:>10.3f} | "
              f"{rtf:>8}{'' if good else '  (steps off)' if steady else '  (bad)'}")
        # "Largest good" means good at every smaller timestep of the sweep as well.
        steady_so_far = steady_so_far and steady
        good_so_far = good_so_far and good
        largest_steady = timestep if steady_so_far else largest_steady
        largest_good = timestep if good_so_far else largest_good
    for label, value in (("steady-state angles within tolerance", largest_steady),
                         (f"those and step responses within {STEP_TOLERANCE:.0%} of their limits", largest_good)):
        print(f"largest timestep with {label}: " + (f"{value * 1e3:g} ms" if value else "none"))


if __name__ == "__main__":
    main()
