"""What a validation study lets a user of kinematic results say: agreement beside the chaos ceiling, and transfer.

Closed-loop swarm runs are chaotic: two runs of one simulator whose starts differ by a centimetre end differently
in a share of scenarios. So a twin's run-level agreement with physics is read against that ceiling, and what a
user needs is whether a study's shares carry over to physics:

    agreement   per controller preset and N_H (and over all sizes): how often the outcomes agree, run by run, for
                twin–physics and actuated–physics, and for each simulator with itself from a moved start (the
                ceiling: `pj_studies.validation` CEILING_PAIRS); each with a 95 % Wilson interval, and each twin's
                agreement minus physics' own (the same scenarios, Newcombe's paired interval), judged against
                the margin: "as predictive as physics itself" (the 90 % interval inside ±margin), "below the
                ceiling" or "above the ceiling" (the 95 % interval leaves out 0), or undecided (with the runs
                that would decide it)
    transfer    per preset and N_H: the shares of success, deadlock, livelock and safety events (a run with at
                least one jackknife, footprint or chain onset) in each simulator, each twin's share minus the
                physics' share on the same scenarios (Newcombe's paired interval) and the equivalence verdict
                at the margin (two one-sided tests): "transfers", "differs" or "undecided"

Written by `pj report` of a validation study as report/agreement.csv, report/transfer.csv and transfer.png (a
forest plot); `sentences` says the result as a user would quote it.

Columns of agreement.csv: preset, n_havs ("all" pooled), runs, then per pair ({twin,actuated}_physics,
{twin,actuated,physics}_perturbed) {pair}_agree, {pair}_agree_share, _low, _high; then per twin (twin, actuated)
{twin}_minus_ceiling, _low, _high (95 %), _low90, _high90, {twin}_ceiling_verdict, {twin}_runs_to_decide.
Columns of transfer.csv: preset, n_havs, share (success, deadlock, livelock, safety), runs, per simulator
{sim}_share, _low, _high; per twin {twin}_minus_physics, _low, _high, _low90, _high90, {twin}_verdict,
{twin}_runs_to_decide; margin.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from pj_studies.stats import equivalence, wilson_interval
from pj_studies.validation import CEILING_PAIRS, EVENTS, SIMULATORS

MARGIN = 0.05
"""The default equivalence margin, a share: ±5 points (`pj report --margin`)."""

TWINS = ("twin", "actuated")
"""The simulators whose verdicts a user reads against physics."""

SHARES = ("success", "deadlock", "livelock", "safety")
"""The study shares whose transfer is judged: three outcomes and the share of runs with a safety event."""

TWIN_NAMES = {"twin": "the ideal twin", "actuated": "the actuated twin"}
VERDICTS = {"equivalent": "transfers", "different": "differs", "undecided": "undecided"}
CEILING_VERDICTS = {"equivalent": "as predictive as physics itself", "undecided": "undecided"}


def _finished(runs: pd.DataFrame) -> pd.DataFrame:
    return runs[runs["outcome"] != "error"]


def _groups(runs: pd.DataFrame):
    """(preset, n_havs or "all", rows) for every preset and size, and the sizes pooled."""
    for preset, group in runs.groupby("preset", sort=False):
        for n, sized in group.groupby("n_havs", sort=True):
            yield preset, int(n), sized
        if group["n_havs"].nunique() > 1:
            yield preset, "all", group


def _share(mask) -> tuple[int, float, float, float]:
    mask = np.asarray(mask, dtype=bool)
    k, n = int(mask.sum()), len(mask)
    if n == 0:
        return 0, np.nan, np.nan, np.nan
    low, high = wilson_interval(k, n)
    return k, k / n, float(low), float(high)


def indicator(runs: pd.DataFrame, simulator: str, share: str, suffix: str = "") -> np.ndarray:
    """(n,) bools: the runs whose `simulator` run (its perturbed run with suffix "_perturbed") has `share`: an
    outcome, or "safety" = at least one safety-event onset."""
    if share == "safety":
        return np.logical_or.reduce([runs[f"{simulator}{suffix}_{e}_events"].fillna(0).to_numpy() > 0
                                     for e in EVENTS])
    return (runs[f"outcome_{simulator}{suffix}"] == share).to_numpy()


def has_ceiling(runs: pd.DataFrame) -> bool:
    """The runs carry the chaos ceiling (a study made with a perturbation)."""
    return "physics_perturbed_outcome_agree" in runs and runs["physics_perturbed_outcome_agree"].notna().any()


def _verdict_columns(prefix: str, result, names: dict[str, str]) -> dict:
    return {f"{prefix}": result.difference, f"{prefix}_low": result.low, f"{prefix}_high": result.high,
            f"{prefix}_low90": result.low90, f"{prefix}_high90": result.high90}, names.get(result.verdict)


def agreement_table(runs: pd.DataFrame, margin: float = MARGIN) -> pd.DataFrame:
    """Run-level outcome agreement per preset and N_H beside the chaos ceiling (module docstring)."""
    done = _finished(runs)
    ceiling = has_ceiling(done)
    pairs = ["twin_physics", "actuated_physics"] + (list(CEILING_PAIRS) if ceiling else [])
    records = []
    for preset, n, group in _groups(done):
        if ceiling:
            group = group[group["physics_perturbed_outcome_agree"].notna()]
        records.append({"preset": preset, "n_havs": n} | agreement_columns(group, pairs, margin))
    return pd.DataFrame.from_records(records)


def agreement_columns(group: pd.DataFrame, pairs, margin: float) -> dict:
    """One row of `agreement_table` for the runs `group`: each pair's agreement, and with the ceiling among the
    pairs each twin's agreement against it."""
    record = {"runs": len(group)}
    agree = {pair: group[f"{pair}_outcome_agree"].astype(bool).to_numpy() for pair in pairs}
    for pair in pairs:
        k, share, low, high = _share(agree[pair])
        record |= {f"{pair}_agree": k, f"{pair}_agree_share": share, f"{pair}_agree_low": low,
                   f"{pair}_agree_high": high}
    if "physics_perturbed" in pairs:
        for twin in TWINS:
            result = equivalence(agree[f"{twin}_physics"], agree["physics_perturbed"], margin)
            columns, verdict = _verdict_columns(f"{twin}_minus_ceiling", result, CEILING_VERDICTS)
            if verdict is None:
                verdict = "above the ceiling" if result.low > 0 else "below the ceiling"
            record |= columns | {f"{twin}_ceiling_verdict": verdict, f"{twin}_runs_to_decide": result.runs_to_decide}
    return record | {"margin": margin}


def transfer_table(runs: pd.DataFrame, margin: float = MARGIN) -> pd.DataFrame:
    """Each study share in each simulator, and each twin's paired difference to physics with its verdict."""
    records = []
    for preset, n, group in _groups(_finished(runs)):
        for share in SHARES:
            record = {"preset": preset, "n_havs": n, "share": share, "runs": len(group)}
            marks = {sim: indicator(group, sim, share) for sim in SIMULATORS}
            for sim in SIMULATORS:
                _, value, low, high = _share(marks[sim])
                record |= {f"{sim}_share": value, f"{sim}_low": low, f"{sim}_high": high}
            for twin in TWINS:
                result = equivalence(marks[twin], marks["physics"], margin)
                columns, verdict = _verdict_columns(f"{twin}_minus_physics", result, VERDICTS)
                record |= columns | {f"{twin}_verdict": verdict, f"{twin}_runs_to_decide": result.runs_to_decide}
            records.append(record | {"margin": margin})
    return pd.DataFrame.from_records(records)


def _points(value: float) -> str:
    return f"{100 * value:+.1f}"


def _interval(row, prefix: str) -> str:
    return f"{_points(row[prefix])} points [{_points(row[prefix + '_low'])}, {_points(row[prefix + '_high'])}]"


def _percent(row, prefix: str) -> str:
    return (f"{100 * row[prefix + '_share']:.1f} % [{100 * row[prefix + '_low']:.1f}, "
            f"{100 * row[prefix + '_high']:.1f}]")


def sentences(agreement: pd.DataFrame, transfer: pd.DataFrame, perturbation: float | None) -> list[str]:
    """What a user can quote, per preset over all its sizes (or its one size): which shares transfer to physics at
    the margin, and each twin's run-level agreement beside physics' own."""
    lines = []
    pooled = transfer[transfer["n_havs"].astype(str) == "all"]
    if pooled.empty:
        pooled = transfer
    for (preset, n), group in pooled.groupby(["preset", "n_havs"], sort=False):
        sizes = "all sizes" if str(n) == "all" else f"N_H = {n}"
        margin = 100 * group["margin"].iloc[0]
        for twin in TWINS:
            parts = []
            for row in group.to_dict("records"):
                verdict = row[f"{twin}_verdict"]
                detail = _interval(row, f"{twin}_minus_physics")
                if verdict == "undecided" and row[f"{twin}_runs_to_decide"] is not None and \
                        np.isfinite(row[f"{twin}_runs_to_decide"]):
                    detail += f"; about {int(row[f'{twin}_runs_to_decide']):,} runs would decide it"
                parts.append(f"{row['share']} {verdict} ({detail})")
            lines.append(f"{preset}, {sizes}, {group['runs'].iloc[0]} runs, margin ±{margin:g} points: "
                         f"{TWIN_NAMES[twin]}'s shares against physics: " + "; ".join(parts) + ".")
    if "twin_minus_ceiling" in agreement:
        rows = agreement[agreement["n_havs"].astype(str) == "all"]
        rows = rows if not rows.empty else agreement
        eps = f"{100 * perturbation:g} cm" if perturbation else "the perturbation"
        for row in rows.to_dict("records"):
            ceiling = _percent(row, "physics_perturbed_agree")
            for twin in TWINS:
                share = _percent(row, f"{twin}_physics_agree")
                lines.append(f"{row['preset']}, {row['runs']} runs: {TWIN_NAMES[twin]} ends as physics does in "
                             f"{share} of runs, physics as itself from a start moved by {eps} in {ceiling}: "
                             f"{row[f'{twin}_ceiling_verdict']} ({_interval(row, f'{twin}_minus_ceiling')}).")
    return lines


def forest_figure(transfer: pd.DataFrame):
    """Each twin's paired difference to physics per share, preset and N_H: the point, its 95 % (thin) and 90 %
    (thick) intervals, the margin shaded; one panel per preset, rows laid out for any study shape."""
    from matplotlib.figure import Figure

    presets = list(dict.fromkeys(transfer["preset"]))
    rows = transfer[transfer["preset"] == presets[0]][["n_havs", "share"]].drop_duplicates()
    height = 1.2 + 0.32 * len(rows) * len(TWINS)
    fig = Figure(figsize=(4.2 * len(presets) + 1.6, height), dpi=110, layout="constrained")
    axes = fig.subplots(1, len(presets), squeeze=False, sharey=True)[0]
    colours = {"twin": "#1f77b4", "actuated": "#2ca02c"}
    labels = [f"{'all N_H' if str(n) == 'all' else f'N_H {n}'}, {share}" for n, share in rows.itertuples(index=False)]
    for ax, preset in zip(axes, presets, strict=True):
        table = transfer[transfer["preset"] == preset].reset_index(drop=True)
        margin = 100 * table["margin"].iloc[0]
        ax.axvspan(-margin, margin, color="0.9", zorder=0, label=f"±{margin:g} points")
        ax.axvline(0, color="0.5", lw=0.8)
        for k, twin in enumerate(TWINS):
            y = np.arange(len(table)) * len(TWINS) + k
            d = 100 * table[f"{twin}_minus_physics"].to_numpy(dtype=float)
            low, high = (100 * table[f"{twin}_minus_physics_{s}"].to_numpy(dtype=float) for s in ("low", "high"))
            low90, high90 = (100 * table[f"{twin}_minus_physics_{s}"].to_numpy(dtype=float)
                             for s in ("low90", "high90"))
            ax.hlines(y, low, high, color=colours[twin], lw=1.0)
            ax.hlines(y, low90, high90, color=colours[twin], lw=3.0)
            ax.plot(d, y, "o", color=colours[twin], ms=4, label=f"{TWIN_NAMES[twin]} − physics")
        ax.set_title(preset, fontsize="medium")
        ax.set_xlabel("difference of the share [points]")
        ax.invert_yaxis()
    axes[0].set_yticks(np.arange(len(labels)) * len(TWINS) + 0.5, labels, fontsize="small")
    handles, names = axes[0].get_legend_handles_labels()
    fig.legend(handles, names, loc="outside lower center", ncols=3, fontsize="small")
    fig.suptitle("Do the twins' study shares transfer to physics? (paired, 95 % thin / 90 % thick)",
                 fontsize="medium")
    return fig
