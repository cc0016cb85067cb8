"""`pj compare`: one scenario in the ideal twin, the actuated twin and MuJoCo, and how far the runs diverge; over
several physics limits, a sweep.

    pj compare --scenario three-havs --out out/three-havs
    pj compare --scenario my_scene.json --acceleration 2 --out out/mine
    pj compare --scenario ten-havs --simulators twin,physics --out out/ten
    pj compare --scenario three-havs --out out/three-havs --video out/three-havs/physics.mp4
    pj compare --scenario three-havs --controller pj_core.reference:PathFollowing --out out/reference
    pj compare --scenario three-havs --config mine.toml --set physics.timestep=0.005 --out out/mine
    pj compare --scenario ten-havs --acceleration 0.5,1,2,4,inf --out out/sweep              (a sweep)
    pj compare --scenario three-havs --acceleration 1,4 --steering-rate 0.35,0.61,inf --out out/sweep

One comparison writes summary.parquet (per HAV and pair), havs.parquet, one trace per simulator
({sim}_trace.parquet), run.json, config.json (its run, physics and controller parameters: a --config file that
reruns it) and recording.rrd into --out, prints the outcomes and the per-pair table, and how to open the
recording; with --video also a film of the physics run (pj_app/video.py). The measures are explained in
pj_mujoco/harness/compare.py and docs/comparison.md.

A sweep: where --acceleration, --steering-rate or --timestep lists more than one value, the comparison runs once
per combination (timestep, then steering rate, then acceleration), the ideal twin once for all of them, every
other run side by side in --workers processes (the same results as one after the other). One row per setting
is written as sweep.parquet (after every setting) and printed: outcomes and events per simulator, and per pair
the median over HAVs of the equal-arc Fréchet distance and of the time-aligned error while both runs still take
the same decisions (*_before_split), the equal-arc Fréchet and directed Hausdorff distances of the whole runs,
and the first split step (the paper saw paths grow more similar as the allowed acceleration grows, 5.3).

Parameters: --params, --config, the flags and --set, in that order (pj_app/commands/config.py).
"""

from __future__ import annotations

import argparse
import dataclasses
import math

from pj_app.commands import add_controller_arguments, add_viewer_arguments, controller_spec, default, viewer_from_args
from pj_app.commands.config import (
    PRESET_RULE,
    Bases,
    add_config_arguments,
    add_field_flag,
    add_params_argument,
    settings_from,
)
from pj_mujoco.harness import simulators as registry
from pj_mujoco.params import COMPARISON_RUN, PhysicsParams

SWEPT = ("timestep", "steering_rate", "acceleration")
"""The physics fields a list-valued flag sweeps, outermost first."""


def register(subparsers) -> None:
    parser = subparsers.add_parser("compare", help="run a scenario in the twins and in MuJoCo and compare (or sweep)",
                                   description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--scenario", default="three-havs",
                        help="shipped scenario name (three-havs, ten-havs, crossing-two, one-tug) or a scenario JSON "
                             "file (default %(default)s)")
    parser.add_argument("--simulators", default=",".join(registry.NAMES),
                        help=f"comma-separated, at least two of {','.join(registry.NAMES)} (default %(default)s)")
    parser.add_argument("--out", required=True, help="output folder")
    parameters = parser.add_argument_group("parameters (precedence: --params < --config < the flags < --set)")
    add_params_argument(parameters, PRESET_RULE + "; baggage-tractor for the shipped scenes")
    add_config_arguments(parser, Bases(run=COMPARISON_RUN, physics=PhysicsParams()), group=parameters)
    add_field_flag(parser, "run.max_steps", unit="steps", type=int, group=parameters, help="control-step cap",
                   source="pj_mujoco.params.COMPARISON_RUN")
    add_field_flag(parser, "physics.acceleration", unit="m/s²", listed=True, group=parameters,
                   none="the vehicle preset's", note="inf = no limit", help="longitudinal acceleration limit")
    add_field_flag(parser, "physics.steering_rate", unit="rad/s", listed=True, group=parameters,
                   none="the vehicle preset's", note="1.05 rad/s ≈ 60°/s; inf = no limit", help="steering-rate limit")
    add_field_flag(parser, "physics.timestep", unit="s", listed=True, group=parameters, help="MuJoCo timestep")
    add_field_flag(parser, "physics.split_vehicles", unit="-", group=parameters,
                   help="physics: one MuJoCo model per vehicle on mujoco.batch (faster on several cores; open loop "
                        "within 1 mm of the fleet model, not bit-identical)")
    add_field_flag(parser, "physics.threads", unit="-", type=int, group=parameters,
                   help="physics threads with --split-vehicles")
    add_controller_arguments(parser)
    parser.add_argument("--no-progress", action="store_true", help="no progress bars")
    parser.add_argument("--workers", type=int, default=None, metavar="N",
                        help="processes that run the simulators side by side (default: the CPUs available; "
                             "1 = one after the other in this process, with a progress bar per run); the results "
                             "are the same bit for bit")
    parser.add_argument("--context-hav", type=int, default=0,
                        help="HAV the recording follows and opens on (every HAV's context maps are recorded)")
    parser.add_argument("--no-recording", action="store_true", help="skip the Rerun recording")
    add_video_arguments(parser)
    add_viewer_arguments(parser)
    parser.set_defaults(run=run_command)


def simulator_pool(workers: int | None, jobs: int):
    """The executor for `workers` (None: the CPUs available) running `jobs` independent runs, as a context
    manager yielding None where one process is enough (serial, in this process)."""
    import contextlib

    from pj_studies.executors import default_workers, open_backend

    workers = default_workers() if workers is None else workers
    if not (isinstance(workers, int) and workers >= 1):
        raise ValueError(f"--workers must be an integer >= 1; got {workers!r}")
    if min(workers, jobs) <= 1:
        return contextlib.nullcontext(None)

    @contextlib.contextmanager
    def pool():
        with open_backend(min(workers, jobs)) as backend:
            yield backend.executor

    return pool()


def add_video_arguments(parser) -> None:
    """--video and its settings (pj_app/video.py), their defaults read from VideoParams."""
    from pj_app.video import VideoParams

    video = parser.add_argument_group("video of the physics run (MuJoCo's offscreen renderer, H.264 MP4)")
    video.add_argument("--video", default=None, metavar="OUT.mp4", help="film the physics run into this file")
    video.add_argument("--video-cameras", default="all", metavar="LIST",
                       help="'all' (default: the fleet camera, which frames every vehicle, and each vehicle's "
                            "tracking camera) or a comma-separated list of fleet, overview (the scene's fixed "
                            "camera), HAV indices and HAV names")
    video.add_argument("--video-fps", type=float, default=default(VideoParams, "fps"),
                       help="frames per second (default %(default)s)")
    video.add_argument("--video-speed", type=float, default=default(VideoParams, "speed"),
                       help="simulated seconds per video second (default %(default)s: real time)")
    video.add_argument("--video-tile", default=f"{default(VideoParams, 'tile_width')}x"
                                               f"{default(VideoParams, 'tile_height')}", metavar="WxH",
                       help="one camera's picture [px] (default %(default)s); the frame is a grid of them")


def video_recorder(args, scenario, simulators, dt: float):
    """The `PhysicsVideo` that --video asks for, checked before any run starts (None without --video)."""
    if args.video is None:
        return None
    from pj_app import video
    from pj_app.commands import check_output_file

    if "physics" not in simulators:
        raise ValueError(f"--video films the physics run; --simulators {','.join(simulators)} has none")
    check_output_file(args.video, "--video")
    width, _, height = args.video_tile.partition("x")
    if not (width.isdigit() and height.isdigit()):
        raise ValueError(f"--video-tile must be WIDTHxHEIGHT in pixels, e.g. 640x480; got {args.video_tile!r}")
    params = video.VideoParams(fps=args.video_fps, speed=args.video_speed, tile_width=int(width),
                               tile_height=int(height))
    params.every(dt)  # fps and speed that fall between control steps: one line now, not after the twins ran
    cameras = video.camera_names(args.video_cameras, [hav.name or str(i) for i, hav in enumerate(scenario.havs)])
    video.use_offscreen_gl()
    video.check_offscreen()
    return video.PhysicsVideo(args.video, cameras, params)


def run_command(args) -> int:
    from pathlib import Path

    if args.video is not None:
        from pj_app.video import use_offscreen_gl

        use_offscreen_gl()  # before mujoco is imported

    from pj_app import scenarios
    from pj_app.output import write_comparison
    from pj_mujoco.harness import compare

    controller = controller_spec(args)
    simulators = parse_simulators(args.simulators)
    viewer = viewer_from_args(args)
    if viewer is not None and args.no_recording:
        raise ValueError("--spawn, --connect and --serve show the recording: drop --no-recording")
    scenario = scenarios.find(args.scenario)
    settings = settings_from(args, [hav.preset for hav in scenario.havs])
    if settings.sweeps:
        return run_sweep(args, scenario, settings, simulators, controller, viewer)
    out = Path(args.out)
    check_writable(out)
    if not 0 <= args.context_hav < len(scenario.havs):
        raise ValueError(f"--context-hav must be a HAV index in [0, {len(scenario.havs) - 1}]; got {args.context_hav}")
    physics, run, params = settings.physics, settings.run, settings.controller
    if args.video and physics.split_vehicles:
        raise ValueError("--video films the fleet model (one MuJoCo model of the whole fleet): drop --split-vehicles")
    film = video_recorder(args, scenario, simulators, params.dt)

    def on_step(simulator, k, decision):
        if simulator == "physics":
            film.on_step(k)

    try:
        # A video films the physics scene in this process: with --video the simulators run here, in turn.
        with simulator_pool(1 if film is not None else args.workers, len(simulators)) as executor:
            bars = None if args.no_progress or executor is not None else progress_bars(run.max_steps)
            result = compare.compare(scenario, params, run, physics, context_hav=args.context_hav,
                                     simulators=simulators, progress=bars,
                                     on_scene=None if film is None else film.attach,
                                     on_step=None if film is None else on_step, controller=controller,
                                     executor=executor)
    finally:
        if film is not None:
            film.close()
    paths = write_comparison(result, out, recording=not args.no_recording,
                             recording_options={"follow": args.context_hav, "limit": params.jackknife.limit,
                                                "viewer": viewer}, config=settings.to_config())
    if film is not None:
        paths["video"] = Path(args.video)
    print(format_comparison(result))
    for name, path in paths.items():
        print(f"{name:>14}: {path}")
    if "recording" in paths:
        print(f"\nopen the recording with:  rerun {paths['recording']}")
    if result.physics_error:
        print(f"\nphysics stopped early: {result.physics_error}")
        return 1
    return 0


def sweep_settings(settings) -> list:
    """The PhysicsParams of a sweep: every combination of the listed values (SWEPT order, the last innermost),
    each checked when built, before any run."""
    import itertools

    axes = [settings.sweeps.get(name, (getattr(settings.physics, name),)) for name in SWEPT]
    return [dataclasses.replace(settings.physics, **dict(zip(SWEPT, values, strict=True)))
            for values in itertools.product(*axes)]


def run_sweep(args, scenario, settings, simulators, controller, viewer) -> int:
    """The comparison once per setting of the list-valued limits: sweep.parquet and the printed table."""
    from pathlib import Path

    import pandas as pd
    from tqdm import tqdm

    from pj_mujoco.harness import compare

    listed = ", ".join(f"--{name.replace('_', '-')}" for name in settings.sweeps)
    if args.video is not None or viewer is not None:
        raise ValueError(f"a sweep ({listed} with more than one value) writes a table, not a recording or a video: "
                         "drop --video, --spawn, --connect and --serve, or give one value")
    physics = sweep_settings(settings)
    out = Path(args.out)
    check_writable(out)
    run_params = settings.run
    bars = None if args.no_progress else progress_bars(run_params.max_steps)
    quiet = True if args.no_progress else None  # None: a bar only on a terminal
    # The ideal twin once; every other run of every setting is independent: side by side with --workers
    # (a bar per run only when they run here, one after the other).
    runs = 1 + len(physics) * len([s for s in simulators if s != "twin"])
    rows = []
    with simulator_pool(args.workers, runs) as executor:
        results = compare.compare_settings(scenario, settings.controller, run_params, physics, context_hav=None,
                                           simulators=simulators, progress=bars if executor is None else None,
                                           controller=controller, executor=executor)
        for setting, result in zip(tqdm(physics, desc="settings", unit="setting", disable=quiet), results,
                                   strict=True):
            row = result.run_summary()
            rate = setting.steering_rate
            row["steering_rate_deg_s"] = None if rate is None else math.degrees(rate)
            row["physics_error"] = result.physics_error
            rows.append(row)
            pd.DataFrame(rows).to_parquet(out / "sweep.parquet", index=False)  # after every setting: nothing is lost
    print(format_sweep(pd.DataFrame(rows), simulators))
    print(f"\nsweep table: {out / 'sweep.parquet'}")
    return 0


def format_sweep(table, simulators) -> str:
    """The sweep table: the settings, outcomes and events per simulator, then per pair the bias-free measures
    (medians)."""
    columns = ["timestep"] if table["timestep"].nunique() > 1 else []
    columns += ["acceleration", "steering_rate_deg_s"]
    columns += [f"{sim}_{what}" for sim in simulators for what in ("outcome", "steps", "footprint_events",
                                                                   "jackknife_events")]
    pairs = [c.removesuffix("_frechet_before_split_median") for c in table.columns
             if c.endswith("_frechet_before_split_median")]
    for pair in pairs:
        columns += [f"{pair}_{m}" for m in ("first_split_step", "mean_error_before_split_median",
                                            "frechet_before_split_median", "frechet_median", "hausdorff_median")]
    shown = table[[c for c in columns if c in table]]
    return shown.to_string(index=False, float_format=lambda v: f"{v:.2f}")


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
    from pj_app.commands import step_bar

    return lambda simulator: step_bar(max_steps, f"{simulator:>8}")


def parse_simulators(text: str) -> tuple[str, ...]:
    """--simulators as a tuple; ValueError naming the option for an unknown or repeated name, or fewer than two."""
    return registry.check_names((name.strip() for name in text.split(",")), "--simulators", at_least=2)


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
    lines.append("(split_step: first control step with a different decision (evading, arrived, goal, speed, a replan, "
                 "steering more than one upsampled cell apart), -1 none; *_before_split: up to it; frechet: equal arc "
                 "length; hausdorff: from the shorter path; lengths in m, delay in s)")
    for sim, run in result.runs.items():
        events = [event for event in run.events if event.kind.is_safety]
        for event in events[:10]:
            other = f" and HAV {event.other}" if event.other is not None else ""
            lines.append(f"{sim} {event.kind.value} at step {event.step}: HAV {event.hav}{other}")
    return "\n".join(lines)
