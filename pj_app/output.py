"""File output of a comparison: the tables, traces, run record and recording a `pj compare` leaves behind.

    summary.parquet          per HAV and pair: the divergence measures (`pj_mujoco.harness.compare`)
    havs.parquet             per HAV: goals reached, rest overshoot and safety events per simulator
    twin_trace.parquet       the ideal twin's trace (contract: `pj_core.run`)
    actuated_trace.parquet   the actuated twin's trace, same columns (when it ran)
    physics_trace.parquet    the physics scene's trace, same columns
    run.json                 outcomes, event counts per simulator, summaries and events (`Event.to_dict`, replans
                             left out); strict JSON (non-finite numbers are null)
    config.json              the run, physics and controller parameters, a `--config` file that reruns them
                             (`pj_app.commands.config`; infinite limits as "inf")
    recording.rrd            the runs side by side for the Rerun viewer (`pj_app.recording`)
"""

from __future__ import annotations

import json
from pathlib import Path

import pandas as pd

from pj_core.checks import strict_json
from pj_core.events import SAFETY_EVENTS, EventKind
from pj_mujoco.harness.compare import Comparison


def write_comparison(comparison: Comparison, out: Path, recording: bool = True,
                     recording_options: dict | None = None, config: dict | None = None) -> dict[str, Path]:
    """summary.parquet, havs.parquet, {sim}_trace.parquet per simulator, run.json, config.json (with `config`)
    and recording.rrd in `out`.

    recording_options: keyword arguments of `pj_app.recording.write_comparison_recording` (follow, limit, viewer).
    config: the comparison's parameters as a --config mapping (`Settings.to_config`).
    """
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    paths = {"summary": out / "summary.parquet", "havs": out / "havs.parquet"}
    comparison.per_pair.to_parquet(paths["summary"], index=False)
    comparison.per_hav.to_parquet(paths["havs"], index=False)
    for sim, result in comparison.runs.items():
        paths[f"{sim}_trace"] = out / f"{sim}_trace.parquet"
        pd.DataFrame(result.trace).to_parquet(paths[f"{sim}_trace"], index=False)
    paths["run"] = out / "run.json"
    record = {
        "scenario": comparison.scenario.name,
        "outcomes": comparison.outcomes(),
        "errors": comparison.errors,
        "physics_error": comparison.physics_error,
        "events": {sim: {kind.value: result.summary[kind.summary_key] for kind in SAFETY_EVENTS}
                   for sim, result in comparison.runs.items()},
        "run": comparison.run_summary(),
        **{sim: result.summary for sim, result in comparison.runs.items()},
        **{f"{sim}_events": [e.to_dict() for e in result.events if e.kind is not EventKind.REPLAN]
           for sim, result in comparison.runs.items() if sim != "twin"},
    }
    paths["run"].write_text(json.dumps(strict_json(record), indent=2, allow_nan=False) + "\n")
    if config is not None:
        paths["config"] = out / "config.json"
        paths["config"].write_text(json.dumps(config, indent=2, allow_nan=False) + "\n")
    if recording:
        from pj_app.recording import write_comparison_recording

        paths["recording"] = out / "recording.rrd"
        write_comparison_recording(paths["recording"], comparison, **(recording_options or {}))
    return paths
