"""`pj compare`: one scenario in the ideal twin, the actuated twin and MuJoCo, and how far the runs diverge.

    pj compare --scenario three-havs --out out/three-havs
    pj compare --scenario my_scene.json --accel 2 --out out/mine
    pj compare --scenario ten-havs --simulators twin,physics --out out/ten
    pj compare --scenario three-havs --out out/three-havs --video out/three-havs/physics.mp4
    pj compare --scenario three-havs --controller pj_core.reference:PathFollowing --out out/reference

Writes summary.parquet (per HAV and pair), havs.parquet, one trace per simulator ({sim}_trace.parquet),
run.json and recording.rrd into --out, prints the outcomes and the per-pair table, and how to open the
recording; with --video also a film of the physics run (pj_app/video.py). The measures are explained in
pj_mujoco/harness/compare.py and docs/comparison.md.
"""

from __future__ import annotations

import argparse
import dataclasses
import math

from pj_app.commands import add_controller_arguments, add_viewer_arguments, controller_spec, default, viewer_from_args
from pj_mujoco.harness import simulators as registry
from pj_mujoco.params import COMPARISON_RUN, PhysicsParams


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
    parser.add_argument("--simulators", default=",".join(registry.NAMES),
                        help=f"comma-separated, at least two of {','.join(registry.NAMES)} (default %(default)s)")
    add_controller_arguments(parser)
    parser.add_argument("--out", required=True, help="output folder")
    parser.add_argument("--no-progress", action="store_true", help="no progress bars")
    parser.add_argument("--workers", type=int, default=None, metavar="N",
                        help="processes that run the simulators side by side (default: the CPUs available; "
                             "1 = one after the other in this process, with a progress bar per run); the results "
                             "are the same bit for bit")
    parser.add_argument("--split-vehicles", action="store_true",
                        help="physics: one MuJoCo model per vehicle on mujoco.batch (faster on several cores; "
                             "open loop within 1 mm of the fleet model, not bit-identical)")
    parser.add_argument("--threads", type=int, default=default(PhysicsParams, "threads"),
                        help="physics threads with --split-vehicles (default %(default)s)")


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


def register(subparsers) -> None:
    parser = subparsers.add_parser("compare", help="run a scenario in the twin and in MuJoCo and compare",
                                   description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    add_physics_arguments(parser)
    parser.add_argument("--accel", type=float, default=None,
                        help="longitudinal acceleration limit [m/s²] (default: the vehicle preset's; inf = none)")
    parser.add_argument("--steer-rate", type=float, default=None,
                        help="steering-rate limit [deg/s] (default: the vehicle preset's)")
    parser.add_argument("--context-hav", type=int, default=0,
                        help="HAV the recording follows and opens on (every HAV's context maps are recorded)")
    parser.add_argument("--no-recording", action="store_true", help="skip the Rerun recording")
    add_video_arguments(parser)
    add_viewer_arguments(parser)
    parser.set_defaults(run=run_command)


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
    from pj_core.params import load_preset
    from pj_mujoco.harness import compare

    controller = controller_spec(args)
    simulators = parse_simulators(args.simulators)
    viewer = viewer_from_args(args)
    if viewer is not None and args.no_recording:
        raise ValueError("--spawn, --connect and --serve show the recording: drop --no-recording")
    scenario = scenarios.find(args.scenario)
    out = Path(args.out)
    check_writable(out)
    if not 0 <= args.context_hav < len(scenario.havs):
        raise ValueError(f"--context-hav must be a HAV index in [0, {len(scenario.havs) - 1}]; got {args.context_hav}")
    steer_rate = None if args.steer_rate is None else math.radians(args.steer_rate)
    physics = PhysicsParams(timestep=args.timestep, acceleration=args.accel, steering_rate=steer_rate,
                            split_vehicles=args.split_vehicles, threads=args.threads)
    run = dataclasses.replace(COMPARISON_RUN, max_steps=args.max_steps)
    params = load_preset(args.params)
    if args.video and args.split_vehicles:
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
                                                "viewer": viewer})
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
    lines.append("(split_step: first control step with a different decision (evading, arrived, goal or speed), -1 "
                 "none; *_before_split: up to it; frechet: equal arc length; hausdorff: from the shorter path; lengths "
                 "in m, delay in s)")
    for sim, run in result.runs.items():
        events = [event for event in run.events if event.kind.is_safety]
        for event in events[:10]:
            other = f" and HAV {event.other}" if event.other is not None else ""
            lines.append(f"{sim} {event.kind.value} at step {event.step}: HAV {event.hav}{other}")
    return "\n".join(lines)
