"""`pj report DIR`: the tables and figures of a study folder (paper 5.2, 5.4, 5.5).

Per cell (swarm / avoid-jack: N_H × ρ; params: parameter × value), over the finished runs that did not
raise (error runs are counted apart):

    success, deadlock, livelock        share of runs, with a 95 % Wilson score interval (`wilson_interval`)
    hav_success, hav_deadlock,         HAV-level shares (paper 5.1 "Metrics"): per run, the fraction of HAVs
    hav_livelock                       that did not reach all goals in a deadlocked (livelocked) run, 0
                                       otherwise; macro-averaged over runs (the paper's averaging; within a
                                       cell every run has N_H HAVs, so this is also the pooled HAV share),
                                       with a 95 % Wilson interval at the effective sample size of runs as
                                       clusters (`clustered_share_interval`). The three add up to 1
    affected_in_deadlocked,            the same fraction averaged over deadlocked (livelocked) runs only:
    affected_in_livelocked             "of the HAVs in deadlocked runs, x % did not arrive" (paper 5.5)
    stranded_in_deadlocked,            a milder reading of the paper's measure: the fraction of HAVs *not
    stranded_in_livelocked             standing at their current goal* when the run ends (goals advance
                                       together, so the current goal is goal min(reached); a HAV that
                                       reached its first goal in a run stuck before the second hand-out is
                                       not stranded), averaged over deadlocked (livelocked) runs
    path_deviation, avg_speed          per run the mean over HAVs, then the mean over runs
    jackknife_runs, collision_runs,    share of runs with at least one such event (the tables print the
    chain_collision_runs               counts, *_run_count: a single run in thousands must not round to 0)

Written to DIR/report/: cells.csv and cells.parquet (that table), runs.parquet (one row per run),
havs.parquet (one row per HAV), and PNG figures (`pj_studies.figures`); avoid-jack adds comparison.csv
(against the paper's Table "Comparison to Avoid-Jack"), params adds optima.csv.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

Z95 = 1.959963984540054
"""z for a two-sided 95 % interval."""

OUTCOMES = ("success", "deadlock", "livelock")


def wilson_interval(successes, trials, z: float = Z95) -> tuple[np.ndarray, np.ndarray]:
    """Wilson score interval of a binomial share k / n; (nan, nan) where n = 0."""
    k = np.asarray(successes, dtype=float)
    n = np.asarray(trials, dtype=float)
    with np.errstate(invalid="ignore", divide="ignore"):
        p = k / n
        denominator = 1 + z**2 / n
        centre = (p + z**2 / (2 * n)) / denominator
        half = z * np.sqrt(p * (1 - p) / n + z**2 / (4 * n**2)) / denominator
    return centre - half, centre + half


def clustered_share_interval(fractions, havs_per_run, z: float = Z95) -> tuple[float, float, float]:
    """(share, low, high) of a HAV-level share from per-run fractions: a Wilson interval at the effective size.

    The HAVs of one run are not independent (one deadlock strands several), so the number of trials is the
    Kish effective sample size of a cluster sample (runs are the clusters): n_eff = n_HAVs / deff with the
    design effect deff = (variance of the mean over runs) / (binomial variance over HAVs), kept between the
    number of runs and the number of HAVs. Where the share is 0 or 1 the runs are the trials.
    """
    f = np.asarray(fractions, dtype=float)
    m = np.asarray(havs_per_run, dtype=float)
    keep = np.isfinite(f)
    f, m = f[keep], m[keep]
    if f.size == 0:
        return math.nan, math.nan, math.nan
    total = m.sum()
    share = float((f * m).sum() / total)
    n_eff = float(f.size)
    if 0 < share < 1 and f.size > 1:
        # ratio-estimator variance of the pooled share, runs as clusters
        cluster_var = float(((m * (f - share)) ** 2).sum() / (f.size - 1) * f.size / total**2)
        binomial_var = share * (1 - share) / total
        n_eff = float(np.clip(total * binomial_var / cluster_var, f.size, total)) if cluster_var > 0 else total
    low, high = wilson_interval(share * n_eff, n_eff, z)
    return share, float(low), float(high)


# --- loading ---------------------------------------------------------------------------------------


@dataclass
class StudyData:
    """A study folder read back: manifest, design, and its runs (only those the design names)."""

    root: Path
    manifest: dict[str, Any]
    design: Any
    runs: pd.DataFrame
    expected: int
    extra: dict[str, Any] = field(default_factory=dict)

    @property
    def study(self) -> str:
        return self.manifest["study"]

    @property
    def missing(self) -> int:
        return self.expected - len(self.runs)


def load_study(root: str | Path) -> StudyData:
    """Read DIR/study.json and every run part under DIR/runs (ValueError if DIR is not a study folder)."""
    from pj_studies.runner import design_tasks
    from pj_studies.store import SCHEMA, StudyStore
    from pj_studies.studies import design_from_manifest

    store = StudyStore(root)
    if not store.root.is_dir():
        raise ValueError(f"no study folder {str(store.root)!r}")
    manifest = store.read_manifest()
    if manifest is None:
        raise ValueError(f"{str(store.root)!r} is not a study folder (no study.json); run `pj study ... --out` first")
    design = design_from_manifest(manifest)
    tasks = design_tasks(design, store)
    table = store.read_table()
    runs = table.to_pandas() if table is not None else SCHEMA.empty_table().to_pandas()
    runs = runs[runs["run_id"].isin({t.run_id for t in tasks})]
    order = {t.run_id: k for k, t in enumerate(tasks)}
    runs = runs.sort_values("run_id", key=lambda ids: ids.map(order)).reset_index(drop=True)
    return StudyData(store.root, manifest, design, runs, expected=len(tasks))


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
        for outcome in ("deadlock", "livelock"):
            is_outcome = (finished["outcome"] == outcome).to_numpy()
            mean, low, high = clustered_share_interval(np.where(is_outcome, affected, 0.0), finished["n_havs"])
            record[f"hav_{outcome}"], record[f"hav_{outcome}_lo"], record[f"hav_{outcome}_hi"] = mean, low, high
            record[f"affected_in_{outcome}ed"] = float(affected[is_outcome].mean()) if is_outcome.any() else math.nan
            stranded = [_stranded_fraction(reached) for reached in finished["hav_reached"][is_outcome]]
            record[f"stranded_in_{outcome}ed"] = float(np.mean(stranded)) if stranded else math.nan
        record["hav_success"] = 1.0 - record["hav_deadlock"] - record["hav_livelock"] if n else math.nan
        record["path_deviation"] = float(finished["mean_path_deviation"].mean()) if n else math.nan
        record["avg_speed"] = float(finished["mean_avg_speed"].mean()) if n else math.nan
        for event in ("jackknife", "collision", "chain_collision"):
            count = int((finished[f"{event}_events"] > 0).sum())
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
    from pj_studies.studies import PAPER_AVOID_JACK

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


# --- the whole report ------------------------------------------------------------------------------


@dataclass
class Report:
    text: str
    files: list[Path]
    cells: pd.DataFrame
    out: Path | None = None
    """The folder the tables and figures went to."""


def study_cells(data: StudyData) -> tuple[pd.DataFrame, list[str]]:
    """The per-cell table of a loaded study and its key columns."""
    if data.study == "params":
        from pj_studies.studies import pick_optima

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


def write_report(root: str | Path, out: str | Path | None = None, figures: bool = True) -> Report:
    """Tables and figures of the study in `root`, written to `out` (default DIR/report)."""
    from pj_studies import figures as figs

    data = load_study(root)
    out = Path(out) if out is not None else data.root / "report"
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        raise ValueError(f"cannot write the report to {str(out)!r}: {error.strerror or error}") from None
    design = data.design
    header = [f"{data.study} study in {data.root}: {len(data.runs):,} of {data.expected:,} runs finished"
              + (f" ({data.missing:,} missing: rerun `pj study` to finish)" if data.missing else "")]
    if data.runs.empty:
        return Report("\n".join(header + ["no finished runs yet"]), [], pd.DataFrame(), out)
    header.append(f"controller params: {design.params_name}; cap {design.max_steps:,} steps; world {design.world}; "
                  f"seeds {design.seed_base}..{design.seed_base + design.runs - 1}")
    errors = data.runs[data.runs["outcome"] == "error"]
    if len(errors):
        first = errors.iloc[0]
        header.append(f"{len(errors)} runs raised, e.g. {first['run_id']}: {first['error']}")

    cells, keys = study_cells(data)
    files = [out / "cells.csv", out / "cells.parquet", out / "runs.parquet", out / "havs.parquet"]
    cells.to_csv(files[0], index=False)
    cells.to_parquet(files[1], index=False)
    data.runs.to_parquet(files[2], index=False)
    havs = hav_table(data.runs, design.n_goals)
    havs.to_parquet(files[3], index=False)
    sections = ["\n".join(header), "Per cell (shares in %; 95 % Wilson intervals; HAV-level ones at the "
                "effective sample size, runs as clusters):\n" + format_cells(cells, keys)]

    if data.study == "avoid-jack":
        comparison = avoid_jack_comparison(cells)
        comparison.to_csv(out / "comparison.csv", index=False)
        files.append(out / "comparison.csv")
        sections.append("Comparison to Avoid-Jack (paper Table; task completion = success):\n"
                        + format_comparison(comparison))
    if data.study == "params" and "optima" in data.extra:
        from pj_studies.studies import describe_optima

        optima = data.extra["optima"]
        optima.to_csv(out / "optima.csv", index=False)
        files.append(out / "optima.csv")
        sections.append("Optima (failures / deadlocks of the runs per value; * = selected):\n"
                        + format_optima(optima, design.runs) + f"\nTuned set: {describe_optima(optima)}")
        if optima["selected"].any():
            text = format_selected_against_baseline(optima)
            tuned = data.runs[data.runs["parameter"] == "tuned"]
            if len(tuned):
                from pj_studies.paired import paired_outcomes

                base = data.runs[data.runs["parameter"] == "baseline"]
                final = paired_outcomes(base.set_index("seed")["outcome"], tuned.set_index("seed")["outcome"])
                text += (f"\n  final (tuned) set: {final['success']} vs {final['reference_success']} of "
                         f"{final['paired_runs']} completed; fixed {final['fixed']}, broke {final['broke']}, "
                         f"p = {final['p_paired']:.2g} (the same scenarios it was picked on: in-sample)")
            sections.append("Selected values against the baseline, scenario by scenario (fixed = baseline failed, "
                            "value completed; broke = the reverse; exact McNemar p):\n" + text)

    if figures:
        files += figs.draw_study(data.study, cells, havs, out, optima=data.extra.get("optima"))
    sections.append("Written: " + ", ".join(str(f.relative_to(out)) for f in files) + f" in {out}")
    return Report("\n\n".join(sections), files, cells, out)
