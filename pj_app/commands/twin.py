"""`pj twin`: run one scenario in the kinematic twin and summarize it.

    pj twin --havs 5 --density 0.12 --world torus --seed 7 --max-steps 10000
    pj twin --scenario FILE.json [--json] [--trace trace.parquet]
    pj twin --config mine.json --set controller.evade.weight=3 --set run.max_steps=2000

Parameters: --params, --config, the flags and --set, in that order (pj_app/commands/config.py).
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from pj_app.commands import (
    add_controller_arguments,
    add_viewer_arguments,
    check_output_file,
    controller_spec,
    step_bar,
    viewer_from_args,
)
from pj_app.commands.config import (
    PRESET_RULE,
    Bases,
    add_config_arguments,
    add_field_flag,
    add_params_argument,
    settings_from,
)
from pj_core.run import RunParams


def register(subparsers) -> None:
    parser = subparsers.add_parser("twin", help="run one scenario in the kinematic twin",
                                   description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    source = parser.add_argument_group("scenario (random unless --scenario is given)")
    source.add_argument("--scenario", help="a scenario JSON file or a shipped name (three-havs, ten-havs, ...)")
    source.add_argument("--havs", type=int, default=5, help="number of HAVs N_H (default 5)")
    source.add_argument("--density", type=float, default=0.12, help="density ρ in (0, 1) (default 0.12)")
    source.add_argument("--world", choices=("torus", "plane"), default="torus", help="world (default torus)")
    source.add_argument("--seed", type=int, default=0, help="scenario seed (default 0)")
    run = parser.add_argument_group("run (precedence: --params < --config < the flags < --set)")
    add_params_argument(run, PRESET_RULE + "; baseline for a random scenario")
    add_config_arguments(parser, Bases(run=RunParams()), group=run)
    add_field_flag(parser, "run.max_steps", unit="steps", type=int, group=run, help="step cap, livelock beyond")
    add_field_flag(parser, "run.arrival_distance", unit="m", group=run, help="arrival tolerance of the rear axle")
    add_field_flag(parser, "run.arrival_heading", unit="rad", group=run, help="arrival tolerance of the heading")
    add_controller_arguments(run)
    out = parser.add_argument_group("output")
    out.add_argument("--json", action="store_true", help="print the summary as JSON")
    out.add_argument("--trace", metavar="FILE.parquet", help="write the per-step trace")
    out.add_argument("--rrd", metavar="FILE.rrd", help="write a Rerun recording of the run")
    out.add_argument("--context-hav", type=int, default=0,
                     help="HAV the recording follows and opens on (every HAV's context maps are recorded)")
    out.add_argument("--no-progress", action="store_true", help="no progress bar")
    add_viewer_arguments(parser)
    parser.set_defaults(run=run_command)


def scenario_arg(args):
    """The scenario named by --scenario, or a random one from --havs/--density/--world/--seed."""
    from pj_core.scenario_random import random_scenario

    if args.scenario:
        from pj_app.scenarios import find as find_scenario

        return find_scenario(args.scenario)  # a file, or a shipped name; vehicle presets resolve to lengths
    return random_scenario(args.havs, args.density, world=args.world, seed=args.seed)


def run_command(args) -> int:
    from pj_core.checks import strict_json
    from pj_core.twin import Twin

    controller = controller_spec(args)
    check_output_file(args.trace, "--trace")
    check_output_file(args.rrd, "--rrd")
    viewer = viewer_from_args(args)
    if viewer is not None and not args.rrd:
        raise ValueError("--spawn, --connect and --serve need --rrd FILE (the recording is also written there)")
    scenario = scenario_arg(args)
    settings = settings_from(args, [hav.preset for hav in scenario.havs])
    params, run = settings.controller, settings.run
    if args.rrd and not 0 <= args.context_hav < len(scenario.havs):
        raise ValueError(f"--context-hav must be a HAV index in [0, {len(scenario.havs) - 1}]; got {args.context_hav}")
    with step_bar(run.max_steps, "twin", disable=args.no_progress) as tick:
        result = Twin(scenario, params, run, controller=controller).run(
            context_hav=args.context_hav if args.rrd else None, on_step=tick)
    if args.trace:
        import pandas as pd

        Path(args.trace).parent.mkdir(parents=True, exist_ok=True)
        pd.DataFrame(result.trace).to_parquet(args.trace, index=False)
    if args.rrd:
        from pj_app.recording import write_twin_recording

        write_twin_recording(args.rrd, scenario, result, follow=args.context_hav, limit=params.jackknife.limit,
                             viewer=viewer)
    if args.json:
        print(json.dumps(strict_json(result.summary), indent=2, allow_nan=False))
    else:
        print(format_summary(result.summary))
        if args.trace:
            print(f"trace: {args.trace} ({len(result.trace['step'])} rows)")
        if args.rrd:
            print(f"recording: {args.rrd} (open with: rerun {args.rrd})")
    return 0


def format_summary(summary: dict) -> str:
    """A few readable lines and a per-HAV table."""
    world = summary["world"]
    size = f"{world['size']:.1f} m" if world["size"] else "unbounded"
    lines = [
        f"outcome   {summary['outcome']} after {summary['steps']} steps ({summary['sim_time_s']:.1f} s simulated, "
        f"{summary['real_time_factor']:.0f}x real time)",
        f"world     {world['kind']}, {size}",
        f"safety    {summary['jackknife_events']} jackknife, {summary['collision_events']} footprint and "
        f"{summary['chain_collision_events']} chain collisions",
        f"controller {summary['replans']} replans, {summary['recheck_fallbacks']} re-check fallbacks",
        "",
        f"{'hav':>3} {'trailers':>8} {'d_i [m]':>8} {'reached':>7} {'avg v [m/s]':>11} {'path dev':>8}",
    ]
    for i, hav in enumerate(summary["havs"]):
        speed = "-" if hav["avg_speed"] is None else f"{hav['avg_speed']:.2f}"
        deviation = "-" if hav["path_deviation"] is None else f"{hav['path_deviation']:.3f}"
        lines.append(f"{i:>3} {len(hav['lengths']) - 1:>8} {hav['radius']:>8.1f} {hav['reached']:>7} {speed:>11} "
                     f"{deviation:>8}")
    return "\n".join(lines)
