"""`pj report DIR`: the tables and figures of a study folder (paper 5.2, 5.4, 5.5).

Per cell (swarm / avoid-jack: N_H × ρ; params: parameter × value), over the finished runs that did not
raise (error runs are counted apart):

    success, deadlock, livelock        share of runs, with a 95 % Wilson score interval (`stats.wilson_interval`)
    hav_success, hav_deadlock,         HAV-level shares (paper 5.1 "Metrics"): per run, the fraction of HAVs
    hav_livelock                       that did not reach all goals in a deadlocked (livelocked) run, 0
                                       otherwise; macro-averaged over runs (the paper's averaging; within a
                                       cell every run has N_H HAVs, so this is also the pooled HAV share),
                                       with a 95 % Wilson interval at the effective sample size of runs as
                                       clusters (`stats.clustered_share_interval`). The three add up to 1
    affected_in_deadlocked,            the same fraction averaged over deadlocked (livelocked) runs only:
    affected_in_livelocked             "of the HAVs in deadlocked runs, x % did not arrive" (paper 5.5)
    stranded_in_deadlocked,            a milder reading of the paper's measure: the fraction of HAVs *not
    stranded_in_livelocked             standing at their current goal* when the run ends (goals advance
                                       together, so the current goal is goal min(reached); a HAV that
                                       reached its first goal in a run stuck before the second hand-out is
                                       not stranded), averaged over deadlocked (livelocked) runs; *_lo, *_hi
                                       its 95 % interval with those runs as clusters
    hav_stranded_success,              the HAV-level shares in the stranded reading (the paper's Fig. b: its
    hav_stranded_deadlock,             rates rise "more gradually" than the runs', which the strict reading
    hav_stranded_livelock              cannot, as it strands every HAV of a run stopped before the second
                                       hand-out), with the cluster-adjusted 95 % intervals
    path_deviation, avg_speed          per run the mean over HAVs, then the mean over runs
    jackknife_runs, collision_runs,    share of runs with at least one such event (the tables print the
    chain_collision_runs               counts, *_run_count: a single run in thousands must not round to 0)

Written to DIR/report/: cells.csv and cells.parquet (that table), runs.parquet (one row per run),
havs.parquet (one row per HAV), and PNG figures (`pj_studies.figures`); avoid-jack adds comparison.csv
(against the paper's Table "Comparison to Avoid-Jack"), swarm adds paper_claims.csv (the paper's section 5.5
statement by statement, `pj_studies.paper_swarm`), params adds optima.csv.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import pandas as pd

from pj_studies import figures as figs
from pj_studies import validation
from pj_studies.loading import load_study
from pj_studies.paper_swarm import format_claims, swarm_claims
from pj_studies.stats import paired_outcomes
from pj_studies.studies import describe_optima
from pj_studies.tables import (
    avoid_jack_comparison,
    format_cells,
    format_comparison,
    format_optima,
    format_selected_against_baseline,
    hav_table,
    study_cells,
)


@dataclass
class Report:
    text: str
    files: list[Path]
    cells: pd.DataFrame
    out: Path | None = None
    """The folder the tables and figures went to."""


def write_report(root: str | Path, out: str | Path | None = None, figures: bool = True,
                 margin: float | None = None) -> Report:
    """Tables and figures of the study in `root`, written to `out` (default DIR/report); margin: the equivalence
    margin of a validation study's transfer verdicts (a share, default `pj_studies.verdicts.MARGIN`)."""
    data = load_study(root)
    out = Path(out) if out is not None else data.root / "report"
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        raise ValueError(f"cannot write the report to {str(out)!r}: {error.strerror or error}") from None
    design = data.design
    header = [f"{data.study} study in {data.root}: {len(data.runs):,} of {data.expected:,} runs finished"
              + (f" ({data.missing:,} missing: rerun `pj study` to finish)" if data.missing else "")]
    if data.bad_parts:
        header.append(f"{len(data.bad_parts)} bad part(s) skipped (rerun `pj study`: it quarantines them and "
                      "redoes their runs): " + "; ".join(str(bad) for bad in data.bad_parts[:5])
                      + (" ..." if len(data.bad_parts) > 5 else ""))
    if data.runs.empty:
        return Report("\n".join(header + ["no finished runs yet"]), [], pd.DataFrame(), out)
    if data.study in validation.STUDIES:
        from pj_studies.validation_report import write_validation_report

        report = write_validation_report(data, out, figures=figures, margin=margin)
        text = "\n".join(header) + "\n" + report.text
        text += "\n\nWritten: " + ", ".join(str(f.relative_to(out)) for f in report.files) + f" in {out}"
        return Report(text, report.files, report.events, out)
    controller = getattr(design, "controller", None)
    header.append((f"controller {controller['path']} {json.dumps(controller['params'])}; " if controller else "")
                  + f"controller params: {design.params_name}; cap {design.max_steps:,} steps; world {design.world}; "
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
    if data.study == "swarm":
        claims = swarm_claims(cells, data.runs, havs, design.max_steps)
        claims.to_csv(out / "paper_claims.csv", index=False)
        files.append(out / "paper_claims.csv")
        sections.append("The paper's section 5.5, statement by statement (pj_studies.paper_swarm):\n"
                        + format_claims(claims))
    if data.study == "params" and "optima" in data.extra:
        optima = data.extra["optima"]
        optima.to_csv(out / "optima.csv", index=False)
        files.append(out / "optima.csv")
        sections.append("Optima (failures / deadlocks of the runs per value; * = selected):\n"
                        + format_optima(optima, design.runs) + f"\nTuned set: {describe_optima(optima)}")
        if optima["selected"].any():
            text = format_selected_against_baseline(optima)
            tuned = data.runs[data.runs["parameter"] == "tuned"]
            if len(tuned):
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
