"""`pj sweep`: the comparison over acceleration limits (and steering rates, a second axis).

    pj sweep --scenario ten-havs --accel 0.5,1,2,4,inf --out out/sweep
    pj sweep --scenario three-havs --accel 1,4 --steer-rate 20,35,inf --out out/sweep

The ideal twin runs once; the other simulators (--simulators) once per setting, all of them side by side in
--workers processes (the same results as one after the other). One row per setting,
written as sweep.parquet and printed. The paper saw paths grow more similar as the allowed acceleration
grows (section 5.3): the columns say whether ours do, with measures that are not the start-up lag
(pj_mujoco/harness/compare.py): per pair the median over HAVs of the equal-arc Fréchet distance and of the
time-aligned error while both runs still take the same decisions (*_before_split), the equal-arc
Fréchet distance and directed Hausdorff distance of the whole runs, and the first split step.
"""

from __future__ import annotations

import argparse
import dataclasses
import math

from pj_app.commands.compare import add_physics_arguments


def _values(text: str, option: str) -> list[float]:
    """A comma-separated list of limits > 0 (inf = none), each once; ValueError naming the option."""
    parts = [v.strip() for v in text.split(",")]
    try:
        values = [float(v) for v in parts]
    except ValueError:
        raise ValueError(f"{option} must be a comma-separated list of numbers (inf allowed); got {text!r}") from None
    if any(not v > 0 for v in values):
        raise ValueError(f"{option} must list values > 0 (inf = no limit); got {text!r}")
    if len(set(values)) != len(values):
        raise ValueError(f"{option} lists a value twice; got {text!r}")
    return values


def register(subparsers) -> None:
    parser = subparsers.add_parser("sweep", help="compare twin and physics over acceleration / steering-rate limits",
                                   description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    add_physics_arguments(parser)
    parser.add_argument("--accel", default="0.5,1,2,4,inf", help="acceleration limits [m/s²] (default 0.5,1,2,4,inf)")
    parser.add_argument("--steer-rate", default=None, help="steering-rate limits [deg/s] (default: the preset's)")
    parser.set_defaults(run=run_command)


def run_command(args) -> int:
    from pathlib import Path

    import pandas as pd
    from tqdm import tqdm

    from pj_app import scenarios
    from pj_app.commands import controller_spec
    from pj_app.commands.compare import check_writable, parse_simulators, progress_bars, simulator_pool
    from pj_core.params import load_preset
    from pj_mujoco.harness import compare
    from pj_mujoco.params import COMPARISON_RUN, PhysicsParams

    controller = controller_spec(args)
    simulators = parse_simulators(args.simulators)
    accelerations = _values(args.accel, "--accel")
    rates = [None] if args.steer_rate is None else [math.radians(v) for v in _values(args.steer_rate, "--steer-rate")]
    scenario = scenarios.find(args.scenario)
    out = Path(args.out)
    check_writable(out)
    params, run_params = load_preset(args.params), dataclasses.replace(COMPARISON_RUN, max_steps=args.max_steps)
    bars = None if args.no_progress else progress_bars(run_params.max_steps)
    rows = []
    settings = [(a, r) for r in rates for a in accelerations]
    physics = [PhysicsParams(timestep=args.timestep, acceleration=a, steering_rate=r,
                             split_vehicles=args.split_vehicles, threads=args.threads) for a, r in settings]
    quiet = True if args.no_progress else None  # None: a bar only on a terminal
    # The ideal twin once; every other run of every setting is independent: side by side with --workers
    # (a bar per run only when they run here, one after the other).
    runs = 1 + len(settings) * len([s for s in simulators if s != "twin"])
    with simulator_pool(args.workers, runs) as executor:
        results = compare.compare_settings(scenario, params, run_params, physics, context_hav=None,
                                           simulators=simulators, progress=bars if executor is None else None,
                                           controller=controller, executor=executor)
        for (_, rate), result in zip(tqdm(settings, desc="settings", unit="setting", disable=quiet), results,
                                     strict=True):
            row = result.run_summary()
            row["steering_rate_deg_s"] = None if rate is None else math.degrees(rate)
            row["physics_error"] = result.physics_error
            rows.append(row)
            pd.DataFrame(rows).to_parquet(out / "sweep.parquet", index=False)  # after every setting: nothing is lost
    table = pd.DataFrame(rows)
    print(format_sweep(table, simulators))
    print(f"\nsweep table: {out / 'sweep.parquet'}")
    return 0


def format_sweep(table, simulators) -> str:
    """The sweep table: outcomes and events per simulator, then per pair the bias-free measures (medians)."""
    columns = ["acceleration", "steering_rate_deg_s"]
    columns += [f"{sim}_{what}" for sim in simulators for what in ("outcome", "steps", "footprint_events",
                                                                   "jackknife_events")]
    pairs = [c.removesuffix("_frechet_before_split_median") for c in table.columns
             if c.endswith("_frechet_before_split_median")]
    for pair in pairs:
        columns += [f"{pair}_{m}" for m in ("first_split_step", "mean_error_before_split_median",
                                            "frechet_before_split_median", "frechet_median", "hausdorff_median")]
    shown = table[[c for c in columns if c in table]]
    return shown.to_string(index=False, float_format=lambda v: f"{v:.2f}")
