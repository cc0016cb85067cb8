"""`pj compare`: one scenario in the ideal twin, the actuated twin and MuJoCo, and how far the runs diverge.

    pj compare --scenario three-havs --out out/three-havs
    pj compare --scenario my_scene.json --accel 2 --out out/mine
    pj compare --scenario ten-havs --simulators twin,physics --out out/ten
    pj compare --scenario three-havs --controller pj_core.reference:PathFollowing --out out/reference

Writes summary.parquet (per HAV and pair), havs.parquet, one trace per simulator ({sim}_trace.parquet),
run.json and recording.rrd into --out, prints the outcomes and the per-pair table, and how to open the
recording. The measures are explained in pj_mujoco/compare.py and docs/comparison.md.
"""

from __future__ import annotations

import argparse
import dataclasses
import math

from pj_app.commands import add_controller_arguments, controller_spec, default
from pj_mujoco.params import COMPARISON_RUN, PhysicsParams

SIMULATORS = ("twin", "actuated", "physics")
"""The simulators `pj_mujoco.compare` knows (kept here so that --help needs no MuJoCo import)."""

DEFAULT_SIMULATORS = ("twin", "actuated", "physics")


def add_physics_arguments(parser) -> None:
    """Options shared by `pj compare` and `pj sweep`."""
    parser.add_argument("--scenario", default="three-havs",
                        help="shipped scenario name (three-havs, ten-havs) or a scenario JSON file")
    parser.add_argument("--params", default="baggage-tractor",
                        help="controller preset name or JSON file (default baggage-tractor: the baseline with "
                             "a one-wheelbase lookahead, see pj_core/data/presets/baggage-tractor.json)")
    parser.add_argument("--max-steps", type=int, default=COMPARISON_RUN.max_steps,
                        help="control-step cap (default %(default)s)")
    parser.add_argument("--timestep", type=float, default=default(PhysicsParams, "timestep"),
                        help="MuJoCo timestep [s] (default %(default)s)")
    parser.add_argument("--simulators", default=",".join(DEFAULT_SIMULATORS),
                        help=f"comma-separated, at least two of {','.join(SIMULATORS)} (default %(default)s)")
    add_controller_arguments(parser)
    parser.add_argument("--out", required=True, help="output folder")
    parser.add_argument("--no-progress", action="store_true", help="no progress bars")


def register(subparsers) -> None:
    parser = subparsers.add_parser("compare", help="run a scenario in the twin and in MuJoCo and compare",
                                   description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    add_physics_arguments(parser)
    parser.add_argument("--accel", type=float, default=None,
                        help="longitudinal acceleration limit [m/s²] (default: the vehicle preset's; inf = none)")
    parser.add_argument("--steer-rate", type=float, default=None,
                        help="steering-rate limit [deg/s] (default: the vehicle preset's)")
    parser.add_argument("--context-hav", type=int, default=0, help="HAV whose context maps are logged")
    parser.add_argument("--no-recording", action="store_true", help="skip the Rerun recording")
    parser.set_defaults(run=run_command)


def run_command(args) -> int:
    from pathlib import Path

    from pj_app import scenarios
    from pj_app.output import write_comparison
    from pj_core.params import load_preset
    from pj_mujoco import compare

    controller = controller_spec(args)
    simulators = parse_simulators(args.simulators)
    scenario = scenarios.load(args.scenario)
    out = Path(args.out)
    check_writable(out)
    if not 0 <= args.context_hav < len(scenario.havs):
        raise ValueError(f"--context-hav must be a HAV index in [0, {len(scenario.havs) - 1}]; got {args.context_hav}")
    steer_rate = None if args.steer_rate is None else math.radians(args.steer_rate)
    physics = PhysicsParams(timestep=args.timestep, acceleration=args.accel, steering_rate=steer_rate)
    run = dataclasses.replace(COMPARISON_RUN, max_steps=args.max_steps)
    result = compare.compare(scenario, load_preset(args.params), run, physics, context_hav=args.context_hav,
                             simulators=simulators, progress=None if args.no_progress else progress_bars(run.max_steps),
                             controller=controller)
    paths = write_comparison(result, out, recording=not args.no_recording)
    print(format_comparison(result))
    for name, path in paths.items():
        print(f"{name:>14}: {path}")
    if "recording" in paths:
        print(f"\nopen the recording with:  rerun {paths['recording']}")
    if result.physics_error:
        print(f"\nphysics stopped early: {result.physics_error}")
        return 1
    return 0


def check_writable(out) -> None:
    """Create the output folder, or fail with one line saying why."""
    try:
        out.mkdir(parents=True, exist_ok=True)
        probe = out / ".write-test"
        probe.write_text("")
        probe.unlink()
    except OSError as error:
        raise PermissionError(f"cannot write to output folder {str(out)!r}: {error.strerror}") from None


def progress_bars(max_steps: int):
    """A `compare(progress=...)` factory: one tqdm bar of control steps per simulator run (on stderr)."""
    import contextlib

    from tqdm import tqdm

    @contextlib.contextmanager
    def bar(simulator: str):
        with tqdm(total=max_steps, desc=f"{simulator:>8}", unit="step", leave=False) as steps:
            yield lambda k, decision: steps.update(1)

    return bar


def parse_simulators(text: str) -> tuple[str, ...]:
    """--simulators as a tuple; ValueError naming the option for an unknown or repeated name, or fewer than two."""
    names = tuple(name.strip() for name in text.split(","))
    unknown = [name for name in names if name not in SIMULATORS]
    if unknown or len(set(names)) != len(names) or len(names) < 2:
        raise ValueError(f"--simulators must list at least two different names of {','.join(SIMULATORS)}; got {text!r}")
    return names


PAIR_COLUMNS = ["hav", "name", "pair", "split_step", "mean_error_before_split_m", "max_error_before_split_m",
                "frechet_before_split_m", "frechet_m", "hausdorff_m", "arrival_delay_s", "overshoot_difference_m",
                "outcome_agree", "events_agree"]
"""The per-pair columns `pj compare` prints (summary.parquet has them all)."""


def format_comparison(result) -> str:
    lines = [f"scenario  {result.scenario.name}, controller {result.settings.get('controller', 'PreventJack')}"]
    for sim, run in result.runs.items():
        summary = run.summary
        speed = f", {summary['real_time_factor']:.1f}x real time" if "real_time_factor" in summary else ""
        lines.append(f"  {sim:<9} {result.outcome(sim)} after {summary['steps']} steps{speed}; safety "
                     f"{summary['jackknife_events']} jackknife, {summary['collision_events']} footprint, "
                     f"{summary['chain_collision_events']} chain")
    lines.append("")
    table = result.per_pair[PAIR_COLUMNS].rename(columns=lambda c: c.removesuffix("_m").removesuffix("_s"))
    lines.append(table.to_string(index=False, float_format=lambda v: f"{v:.2f}"))
    lines.append("(split_step: first control step with a different evasive decision, -1 none; *_before_split: "
                 "up to it; frechet: equal arc length; hausdorff: from the shorter path; lengths in m, delay in s)")
    for sim, run in result.runs.items():
        events = [e for e in run.events if e["event"] in ("jackknife", "collision", "chain_collision")]
        for event in events[:10]:
            other = f" and HAV {event['other']}" if "other" in event else ""
            lines.append(f"{sim} {event['event']} at step {event['step']}: HAV {event['hav']}{other}")
    return "\n".join(lines)
