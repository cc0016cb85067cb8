"""The viewer screenshots in docs/figures/: `pj compare`'s three-havs recording in Rerun's real web viewer.

    PYTHONPATH=. python tools/viewer_figures.py --out docs/figures

Runs the comparison of `make demo` (three-havs, baggage-tractor controller, all three simulators), writes
its recording following the HAV of the first physics collision, and screenshots it with
tools/viewer_check.py (the web viewer opens a recording at its end):

    viewer_default.png    the default layout, the whole recording
    viewer_collision.png  the follow view alone (blueprint "follow") in the recording cut 4 steps after that
                          collision (`until_step`): footprints red while they overlap
    viewer_signals.png    that HAV's plots and context maps (blueprint "signals"), the same cut recording

Each screenshot is taken once its views are drawn (the simulators' colours show in them).
"""

from __future__ import annotations

import argparse
import importlib.util
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).parents[1]


def _viewer_check():
    spec = importlib.util.spec_from_file_location("viewer_check", ROOT / "tools" / "viewer_check.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def first_collision(comparison, simulator: str = "physics") -> tuple[int, int]:
    """(step, hav) of the first footprint collision of `simulator`'s run (else of any run; else (last step, 0))."""
    from pj_core.events import EventKind

    for sim in (simulator, *comparison.runs):
        events = [e for e in comparison.runs[sim].events if e.kind is EventKind.FOOTPRINT]
        if events:
            return events[0].step, events[0].hav
    return int(comparison.runs[simulator].summary["steps"]), 0


SHOTS = {
    "viewer_default.png": ("default", [(0.03, 0.10, 0.57, 0.46), (0.62, 0.10, 0.97, 0.46), (0.02, 0.56, 0.74, 0.92)]),
    "viewer_collision.png": ("follow", [(0.05, 0.10, 0.70, 0.90)]),
    "viewer_signals.png": ("signals", [(0.02, 0.08, 0.48, 0.30), (0.52, 0.08, 0.98, 0.30)]),
}
"""File -> (blueprint layout, regions that must show the simulators' colours)."""


def until_step(comparison, last: int):
    """The comparison cut after control step `last`: traces, events, paths, context maps and divergence up to
    it, no outcome (the runs go on). The web viewer opens a recording at its end, so a recording cut just
    after a collision opens on it; and it loads a short recording in full, also on a loaded machine."""
    import dataclasses
    from types import SimpleNamespace

    import numpy as np

    runs = {}
    dt = next(iter(comparison.runs.values())).summary["dt"]
    for sim, run in comparison.runs.items():
        keep = np.asarray(run.trace["step"]) <= last
        maps = dict(run.context_maps) if run.context_maps else None
        if maps is not None:
            inside = np.asarray(maps["steps"]) <= last
            for key in ("steps", "filtered", "blocked", "fleet_filtered", "fleet_blocked"):
                maps[key] = np.asarray(maps[key])[inside]
        runs[sim] = dataclasses.replace(
            run, summary=None, trace={k: np.asarray(v)[keep] for k, v in run.trace.items()},
            events=[e for e in run.events if e["step"] <= last], paths=[p for p in run.paths if p["step"] <= last],
            context_maps=maps)
    divergence = comparison.divergence[comparison.divergence["t"] <= last * dt + 1e-9]
    per_pair = comparison.per_pair[comparison.per_pair["split_step"] <= last]
    return SimpleNamespace(scenario=comparison.scenario, runs=runs, divergence=divergence, per_pair=per_pair,
                           errors={})


def make_figures(comparison, out: Path, folder: Path, tools=None, skip=()) -> dict[str, list[str]]:
    """Write the recording of `comparison` and its blueprints into `folder`, the screenshots into `out`;
    returns the check lines per screenshot (`skip`: files to keep where they exist). The collision and signal
    figures come from the recording cut four control steps after the first physics collision (`until_step`)."""
    from pj_app import recording as rl
    from pj_core.params import load_preset

    tools = tools or _viewer_check()
    step, hav = first_collision(comparison)
    limit = load_preset("baggage-tractor").jackknife.limit
    cut = until_step(comparison, step + 4)
    full = rl.write_comparison_recording(folder / "recording.rrd", comparison, follow=hav, limit=limit)
    short = rl.write_comparison_recording(folder / "collision.rrd", cut, follow=hav, limit=limit)
    runs = rl.comparison_runs(cut, limit)
    colours = [rl._colour(sim, None) for sim in comparison.runs]
    report = {}
    for name, (layout, regions) in SHOTS.items():
        if (out / name).exists() and name in skip:
            continue
        rrd = full if layout == "default" else short
        blueprint = None
        if layout != "default":
            blueprint = folder / f"{layout}.rbl"
            rl.recording_blueprint(runs, cut.divergence, follow=hav, layout=layout).save("prevent-jack", blueprint)

        def ready(png, regions=regions):
            return all(passed for passed, _ in tools.check(png, regions, colours))

        png = tools.capture(rrd, out / name, 1600, 1000, min_wait=60.0, timeout=900.0, blueprint=blueprint,
                            ready=ready)
        report[name] = [line for _, line in tools.check(png, regions, colours)]
    return report


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", type=Path, default=ROOT / "docs" / "figures")
    args = parser.parse_args(argv)
    tools = _viewer_check()
    if tools.find_chromium() is None or tools.find_rerun() is None:
        print("viewer figures need chromium (apt-get install -y chromium) and the rerun CLI (rerun-sdk)")
        return 2
    from pj_app import scenarios
    from pj_core.params import load_preset
    from pj_mujoco.harness import compare
    from pj_mujoco.params import COMPARISON_RUN

    comparison = compare.compare(scenarios.find("three-havs"), load_preset("baggage-tractor"), COMPARISON_RUN,
                                 context_hav=0)
    with tempfile.TemporaryDirectory() as folder:
        report = make_figures(comparison, args.out, Path(folder), tools)
    for name, lines in report.items():
        print(name, *lines, sep="\n  ")
    return 0


if __name__ == "__main__":
    sys.exit(main())
