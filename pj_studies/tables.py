"""The per-cell, per-run and per-HAV tables of a study, and their text form (see `pj_studies.report`)."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pandas as pd

from pj_core.events import SAFETY_EVENTS
from pj_studies.loading import StudyData
from pj_studies.stats import clustered_share_interval, wilson_interval
from pj_studies.studies import PAPER_AVOID_JACK, pick_optima

SAFETY_STEMS = tuple(kind.summary_key.removesuffix("_events") for kind in SAFETY_EVENTS)
"""The safety events' column stems in the study tables, from the run summary's count names: jackknife, collision
(footprint onsets), chain_collision ({stem}_runs, {stem}_run_count)."""

OUTCOMES = ("success", "deadlock", "livelock")


def hav_table(runs: pd.DataFrame, n_goals: int = 2) -> pd.DataFrame:
    """One row per HAV of every finished run: identity columns plus n_trailers, radius, reached, distance,
    avg_speed, path_deviation, and affected (did not reach all goals in a failed run)."""
    finished = runs[runs["outcome"] != "error"]
    per_hav = ["hav_n_trailers", "hav_radius", "hav_reached", "hav_distance", "hav_avg_speed",
               "hav_path_deviation"]
    keep = ["run_id", "study", "cell", "n_havs", "density", "parameter", "value", "seed", "outcome"]
    if finished.empty:
        return pd.DataFrame(columns=[*keep, "hav", *(c[4:] for c in per_hav), "affected"])
    exploded = finished[keep + per_hav].explode(per_hav, ignore_index=True)
    exploded = exploded.rename(columns={c: c[4:] for c in per_hav})
    exploded["hav"] = exploded.groupby("run_id").cumcount()
    for column in ("n_trailers", "reached"):
        exploded[column] = exploded[column].astype("int64")
    for column in ("radius", "distance", "avg_speed", "path_deviation"):
        exploded[column] = pd.to_numeric(exploded[column], errors="coerce").astype("float64")
    exploded["affected"] = (exploded["outcome"] != "success") & (exploded["reached"] < n_goals)
    return exploded


# --- tables ----------------------------------------------------------------------------------------


def cell_table(runs: pd.DataFrame, keys: list[str]) -> pd.DataFrame:
    """The per-cell table (see the module docstring); one row per distinct value of `keys`."""
    records = []
    for cell_keys, group in runs.groupby(keys, sort=False, dropna=False):
        cell_keys = cell_keys if isinstance(cell_keys, tuple) else (cell_keys,)
        finished = group[group["outcome"] != "error"]
        n = len(finished)
        record: dict[str, Any] = dict(zip(keys, cell_keys, strict=True))
        record["cell"] = group["cell"].iloc[0]
        record["runs"] = n
        record["errors"] = int((group["outcome"] == "error").sum())
        for outcome in OUTCOMES:
            k = int((finished["outcome"] == outcome).sum())
            low, high = wilson_interval(k, n)
            record[outcome] = k / n if n else math.nan
            record[f"{outcome}_lo"], record[f"{outcome}_hi"] = float(low), float(high)
        affected = finished["affected_fraction"].to_numpy(dtype=float)
        stranded_per_run = np.array([_stranded_fraction(reached) for reached in finished["hav_reached"]], dtype=float)
        for outcome in ("deadlock", "livelock"):
            is_outcome = (finished["outcome"] == outcome).to_numpy()
            mean, low, high = clustered_share_interval(np.where(is_outcome, affected, 0.0), finished["n_havs"])
            record[f"hav_{outcome}"], record[f"hav_{outcome}_lo"], record[f"hav_{outcome}_hi"] = mean, low, high
            record[f"affected_in_{outcome}ed"] = float(affected[is_outcome].mean()) if is_outcome.any() else math.nan
            stranded = stranded_per_run[is_outcome]
            _, low, high = clustered_share_interval(stranded, finished["n_havs"][is_outcome]) if stranded.size \
                else (math.nan, math.nan, math.nan)
            record[f"stranded_in_{outcome}ed"] = float(stranded.mean()) if stranded.size else math.nan
            record[f"stranded_in_{outcome}ed_lo"], record[f"stranded_in_{outcome}ed_hi"] = low, high
            mean, low, high = clustered_share_interval(np.where(is_outcome, stranded_per_run, 0.0),
                                                       finished["n_havs"])
            record[f"hav_stranded_{outcome}"] = mean
            record[f"hav_stranded_{outcome}_lo"], record[f"hav_stranded_{outcome}_hi"] = low, high
        record["hav_success"] = 1.0 - record["hav_deadlock"] - record["hav_livelock"] if n else math.nan
        record["hav_stranded_success"] = (1.0 - record["hav_stranded_deadlock"] - record["hav_stranded_livelock"]
                                          if n else math.nan)
        record["path_deviation"] = float(finished["mean_path_deviation"].mean()) if n else math.nan
        record["avg_speed"] = float(finished["mean_avg_speed"].mean()) if n else math.nan
        for kind, event in zip(SAFETY_EVENTS, SAFETY_STEMS, strict=True):
            count = int((finished[kind.summary_key] > 0).sum())
            record[f"{event}_runs"] = count / n if n else math.nan
            record[f"{event}_run_count"] = count
        record["mean_steps"] = float(finished["steps"].mean()) if n else math.nan
        record["wall_time_s"] = float(group["wall_time_s"].sum())
        records.append(record)
    return pd.DataFrame.from_records(records)


def _stranded_fraction(reached) -> float:
    """Fraction of HAVs not standing at their current goal (goal index min(reached)) at the end of a run."""
    reached = np.asarray(list(reached), dtype=int)
    return float(np.mean(reached == reached.min()))


def avoid_jack_comparison(cells: pd.DataFrame) -> pd.DataFrame:
    """Task completion, jackknifing and collisions per N_H beside the paper's Table "Comparison to Avoid-Jack"."""
    rows = []
    for row in cells.itertuples():
        paper = PAPER_AVOID_JACK.get(int(row.n_havs), {})
        rows.append({
            "n_havs": int(row.n_havs), "density": row.density, "runs": row.runs,
            "completion": row.success, "completion_lo": row.success_lo, "completion_hi": row.success_hi,
            "jackknife_runs": row.jackknife_runs, "collision_runs": row.collision_runs,
            "chain_collision_runs": row.chain_collision_runs, "jackknife_run_count": row.jackknife_run_count,
            "collision_run_count": row.collision_run_count, "chain_collision_run_count": row.chain_collision_run_count,
            "deadlock": row.deadlock, "livelock": row.livelock,
            "paper_prevent_jack": paper.get("prevent_jack", math.nan),
            "paper_avoid_jack": paper.get("avoid_jack", math.nan),
        })
    return pd.DataFrame.from_records(rows)


def _pct(value: float, low: float | None = None, high: float | None = None) -> str:
    if value is None or not np.isfinite(value):
        return "-"
    text = f"{100 * value:.1f}"
    if low is not None and np.isfinite(low) and np.isfinite(high):
        text += f" [{100 * low:.1f}, {100 * high:.1f}]"
    return text


def _num(value: float, digits: int = 2) -> str:
    return "-" if value is None or not np.isfinite(value) else f"{value:.{digits}f}"


def format_cells(cells: pd.DataFrame, keys: list[str]) -> str:
    """The per-cell table as aligned text: shares in %, 95 % intervals in brackets."""
    shown = pd.DataFrame({key: cells[key] for key in keys})
    if "value" in shown:
        shown["value"] = [("" if not np.isfinite(v) else f"{v:g}") for v in cells["value"]]
    shown["runs"] = cells["runs"].astype(int)
    if cells["errors"].any():
        shown["errors"] = cells["errors"].astype(int)
    for outcome in OUTCOMES:
        shown[f"{outcome} %"] = [_pct(r[outcome], r[f"{outcome}_lo"], r[f"{outcome}_hi"]) for _, r in cells.iterrows()]
    for outcome in ("deadlock", "livelock"):
        shown[f"HAVs {outcome[:4]}. %"] = [_pct(r[f"hav_{outcome}"], r[f"hav_{outcome}_lo"], r[f"hav_{outcome}_hi"])
                                          for _, r in cells.iterrows()]
    shown["path dev"] = [_num(v) for v in cells["path_deviation"]]
    shown["speed m/s"] = [_num(v) for v in cells["avg_speed"]]
    # Counts, not shares: one run in 2,500 is a finding, and "0.0 %" would hide it.
    shown["jk/coll/chain runs"] = [f"{j}/{c}/{h}" for j, c, h in zip(
        cells["jackknife_run_count"], cells["collision_run_count"], cells["chain_collision_run_count"], strict=True)]
    if "selected" in cells:
        shown["picked"] = np.where(cells["selected"].fillna(False).astype(bool), "*", "")
    return shown.to_string(index=False)


def format_comparison(comparison: pd.DataFrame) -> str:
    shown = pd.DataFrame({
        "N_H": comparison["n_havs"], "rho": comparison["density"], "runs": comparison["runs"],
        "completion %": [_pct(r.completion, r.completion_lo, r.completion_hi) for r in comparison.itertuples()],
        "paper PJ %": [_pct(v) for v in comparison["paper_prevent_jack"]],
        "Avoid-Jack %": [_pct(v) for v in comparison["paper_avoid_jack"]],
        "jackknife runs": comparison["jackknife_run_count"],
        "footprint overlap runs": comparison["collision_run_count"],
        "chain collision runs": comparison["chain_collision_run_count"],
    })
    return shown.to_string(index=False)


def format_optima(optima: pd.DataFrame, runs_per_value: int) -> str:
    """One line per parameter: every candidate value with its failures/deadlocks, the selected one starred
    (none while some value has fewer than `runs_per_value` runs)."""
    lines = []
    for parameter, group in optima.groupby("parameter", sort=False):
        items = [f"{'*' if r.selected else ' '}{r.value:g}{' (b)' if r.value == r.baseline_value else ''}: "
                 + (f"{r.failures}/{r.deadlocks}" if r.runs else "–") for r in group.sort_values("value").itertuples()]
        missing = "" if group["complete"].all() else \
            f"   (undecided: {int(group['runs'].sum())} of {len(group) * runs_per_value} runs so far)"
        lines.append(f"  {parameter:<22} " + "   ".join(items) + missing)
    return "\n".join(lines)


def format_selected_against_baseline(optima: pd.DataFrame) -> str:
    """One line per selected non-baseline value: fixed, broke and the paired test's p."""
    chosen = optima[optima["selected"] & (optima["value"] != optima["baseline_value"])]
    if chosen.empty:
        return "  every selected value is the baseline's"
    return "\n".join(f"  {r.parameter}={r.value:g}: fixed {r.fixed}, broke {r.broke}, p = {r.p_paired:.2g}"
                     for r in chosen.itertuples())


def study_cells(data: StudyData) -> tuple[pd.DataFrame, list[str]]:
    """The per-cell table of a loaded study and its key columns."""
    if data.study == "params":
        keys = ["parameter", "value"]
        cells = cell_table(data.runs, keys)
        if not cells.empty:
            first = data.runs[data.runs["parameter"] != "tuned"]
            optima = pick_optima(first, data.design)
            data.extra["optima"] = optima
            picked = {(r.parameter, r.value) for r in optima[optima["selected"]].itertuples()}
            cells["selected"] = [(p, v) in picked for p, v in zip(cells["parameter"], cells["value"], strict=True)]
        return cells, keys
    keys = ["n_havs", "density"]
    cells = cell_table(data.runs, keys)
    if not cells.empty:
        cells = cells.sort_values(keys).reset_index(drop=True)
    return cells, keys
