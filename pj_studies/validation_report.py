"""`pj report` of a validation study: does what the kinematic twin says happen in physics?

Over the finished runs whose task did not raise (outcome "error" counted apart), per controller preset:

    confusion        outcome of the twin (rows) against the physics (columns), for twin–physics and
                     actuated–physics: counts, and each count's share of the preset's runs with a 95 % Wilson
                     interval; agreement = the share on the diagonal, with its interval
    unpredicted      the share of physics runs with a safety event (jackknife, footprint overlap, chain
                     intersection) of a kind the twin run did not have: the number a user of the kinematic
                     results needs (the same against the actuated twin)
    per size         per N_H: runs, success share per simulator, outcome agreement per pair
    divergence       per pair the per-HAV equal-arc Fréchet distance, directed Hausdorff distance and the max
                     time-aligned error before the first differing decision: median and 90th percentile, and
                     their distributions as KDEs on a log10 axis (divergence.png, like the paper's path-deviation
                     figure), the presets side by side
    lateral          per bin of the largest commanded lateral acceleration over μ g (a_lat = v² tan|φ| / l0):
                     outcome agreement and the median Fréchet distance; above 1 the no-slip model asks the tyres for
                     more than Coulomb friction carries
    validity         (study "validity") the same against the parameter's value: agreement and unpredicted-event
                     curves with 95 % intervals and the divergence medians (validity.png), and per preset a
                     sentence saying where agreement first falls below `TRUST_AGREEMENT`

Written to DIR/report/: runs.parquet, confusion.csv, events.csv, sizes.csv, divergence.csv, lateral.csv (validity.csv),
and the PNGs.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd

from pj_studies.stats import wilson_interval
from pj_studies.validation import EVENTS, PAIRS, SIMULATORS, VALIDITY_PARAMETERS

OUTCOME_ORDER = ("success", "deadlock", "livelock", "diverged")
"""Rows and columns of a confusion matrix (error runs are left out of it)."""

CONFUSION_PAIRS = ("twin_physics", "actuated_physics")
"""The pairs with a confusion matrix: what the ideal twin and the actuated twin predict of the physics."""

DIVERGENCE = (("frechet", "equal-arc Fréchet distance [m]"), ("hausdorff", "directed Hausdorff distance [m]"),
              ("max_error_before_split", "max time-aligned error before the split [m]"))
"""The per-HAV measures of the divergence figure and table, with their axis labels."""

PAIR_LABELS = {"twin_physics": "ideal twin vs physics", "actuated_physics": "actuated twin vs physics",
               "twin_actuated": "ideal twin vs actuated twin"}

TRUST_AGREEMENT = 0.9
"""Outcome agreement below which the validity sentence says the twin stops being trustworthy [-]."""

MODEL_ERROR_BOUND = 0.30
"""[m] Median per-HAV time-aligned error of the actuated twin against MuJoCo before their first split above which
the validity sentence says the kinematic vehicle model stops describing the physical one: the 30 cm per-HAV
bound of the physics-validation issue (9). The actuated twin shares the physics' actuators, clocks and, up to
the split, its decisions, so this error is the vehicle model's alone (slip, hitch geometry, mass)."""

PRESET_COLORS = ("#1f77b4", "#d62728", "#2ca02c", "#9467bd")


@dataclass
class ValidationReport:
    text: str
    files: list[Path]
    confusion: pd.DataFrame
    events: pd.DataFrame
    divergence: pd.DataFrame
    validity: pd.DataFrame | None = None
    tables: dict[str, pd.DataFrame] = field(default_factory=dict)


def _share(k: int, n: int) -> tuple[float, float, float]:
    if n == 0:
        return np.nan, np.nan, np.nan
    low, high = wilson_interval(k, n)
    return k / n, float(low), float(high)


def _pct(share: float, low: float, high: float) -> str:
    if not np.isfinite(share):
        return "-"
    return f"{100 * share:.1f} % [{100 * low:.1f}, {100 * high:.1f}]"


def finished(runs: pd.DataFrame) -> pd.DataFrame:
    """The runs whose task did not raise (their three simulators ran)."""
    return runs[runs["outcome"] != "error"]


def confusion_table(runs: pd.DataFrame, pair: str) -> pd.DataFrame:
    """Per preset, one row per (A outcome, B outcome) with its count and share of the preset's runs (Wilson 95 %)."""
    a, b = pair.split("_")
    records = []
    for name, group in finished(runs).groupby("preset", sort=False):
        n = len(group)
        counts = group.groupby([f"outcome_{a}", f"outcome_{b}"]).size()
        for oa in OUTCOME_ORDER:
            for ob in OUTCOME_ORDER:
                k = int(counts.get((oa, ob), 0))
                share, low, high = _share(k, n)
                records.append({"preset": name, "pair": pair, "a": oa, "b": ob, "count": k, "runs": n,
                                "share": share, "low": low, "high": high})
    return pd.DataFrame.from_records(records)


def agreement(runs: pd.DataFrame, pair: str) -> tuple[int, int]:
    """(runs whose two outcomes agree, runs) of a pair."""
    a, b = pair.split("_")
    done = finished(runs)
    return int((done[f"outcome_{a}"] == done[f"outcome_{b}"]).sum()), len(done)


def unpredicted(runs: pd.DataFrame, reference: str = "twin") -> pd.Series:
    """Per run: the physics had a safety event of a kind the `reference` run did not have."""
    masks = [(runs[f"physics_{e}_events"] > 0) & (runs[f"{reference}_{e}_events"] == 0) for e in EVENTS]
    return np.logical_or.reduce(masks) if masks else pd.Series(False, index=runs.index)


def any_event(runs: pd.DataFrame, simulator: str) -> pd.Series:
    return np.logical_or.reduce([runs[f"{simulator}_{e}_events"] > 0 for e in EVENTS])


def event_table(runs: pd.DataFrame, keys: list[str]) -> pd.DataFrame:
    """Per group: runs with any safety event per simulator, and physics runs with an event the twin (actuated
    twin) did not have; shares with Wilson 95 % intervals."""
    records = []
    for key, group in finished(runs).groupby(keys, sort=False):
        key = key if isinstance(key, tuple) else (key,)
        n = len(group)
        record = dict(zip(keys, key, strict=True)) | {"runs": n}
        columns = {f"{sim}_event_runs": any_event(group, sim) for sim in SIMULATORS}
        columns["unpredicted_by_twin"] = unpredicted(group, "twin")
        columns["unpredicted_by_actuated"] = unpredicted(group, "actuated")
        for name, mask in columns.items():
            k = int(np.sum(mask))
            share, low, high = _share(k, n)
            record |= {name: k, f"{name}_share": share, f"{name}_low": low, f"{name}_high": high}
        for pair in PAIRS:
            k, _ = agreement(group, pair)
            share, low, high = _share(k, n)
            record |= {f"{pair}_agree": k, f"{pair}_agree_share": share, f"{pair}_agree_low": low,
                       f"{pair}_agree_high": high}
        for sim in SIMULATORS:
            record[f"{sim}_success_share"] = float((group[f"outcome_{sim}"] == "success").mean())
        records.append(record)
    return pd.DataFrame.from_records(records)


def hav_divergence(runs: pd.DataFrame) -> pd.DataFrame:
    """One row per (run, HAV, pair): preset, n_havs, parameter value and the per-HAV measures."""
    frames = []
    done = finished(runs)
    for pair in PAIRS:
        columns = [f"{pair}_{m}_hav" for m, _ in DIVERGENCE]
        part = done[["run_id", "preset", "n_havs", "value", *columns]].explode(columns)
        part = part.rename(columns={f"{pair}_{m}_hav": m for m, _ in DIVERGENCE}).assign(pair=pair)
        frames.append(part)
    table = pd.concat(frames, ignore_index=True)
    for measure, _ in DIVERGENCE:
        table[measure] = pd.to_numeric(table[measure], errors="coerce")
    return table


def divergence_table(havs: pd.DataFrame, keys: list[str]) -> pd.DataFrame:
    """Median and 90th percentile of each per-HAV measure per group and pair."""
    records = []
    for key, group in havs.groupby([*keys, "pair"], sort=False):
        record = dict(zip([*keys, "pair"], key, strict=True)) | {"havs": len(group)}
        for measure, _ in DIVERGENCE:
            values = group[measure].dropna().to_numpy(dtype=float)
            record[f"{measure}_median"] = float(np.median(values)) if len(values) else np.nan
            record[f"{measure}_p90"] = float(np.percentile(values, 90)) if len(values) else np.nan
        records.append(record)
    return pd.DataFrame.from_records(records)


LATERAL_BINS = (0.0, 0.25, 0.5, 0.75, 1.0, 1.25, 1.5, float("inf"))
"""Bin edges of the commanded lateral acceleration relative to μ g [-] (`lateral_table`)."""

GRAVITY = 9.81


def friction_of(runs: pd.DataFrame, nominal: float = 0.8) -> np.ndarray:
    """μ of each run's physics: the value of a friction validity map, else the presets' `nominal` (0.8)."""
    mu = np.full(len(runs), nominal)
    if "parameter" in runs:
        is_friction = (runs["parameter"] == "friction").to_numpy()
        mu[is_friction] = runs["value"].to_numpy(dtype=float)[is_friction]
    return mu


def lateral_table(runs: pd.DataFrame) -> pd.DataFrame:
    """Per preset and bin of the largest commanded lateral acceleration relative to what the ground can carry,
    a_lat / (μ g) with a_lat = max v_ref² tan|φ_ref| / l0 of the physics run's decisions (the references; the
    physical controller checks friction at the speed it can reach, below a rising reference, so for it this
    overstates what the tyres were asked for): runs, twin–physics and actuated–physics
    outcome agreement (Wilson 95 %), median whole-run equal-arc Fréchet distance (max over the run's HAVs)."""
    done = finished(runs)
    ratio = done["physics_max_lateral_acceleration"].to_numpy(dtype=float) / (friction_of(done) * GRAVITY)
    bins = pd.cut(ratio, LATERAL_BINS, right=False)
    records = []
    for (name, interval), group in done.groupby([done["preset"], bins], sort=True, observed=True):
        record = {"preset": name, "a_lat_over_mu_g": str(interval), "runs": len(group)}
        for pair in CONFUSION_PAIRS:
            k, n = agreement(group, pair)
            record[f"{pair}_agree_share"], record[f"{pair}_agree_low"], record[f"{pair}_agree_high"] = _share(k, n)
            record[f"{pair}_frechet_max_median"] = float(group[f"{pair}_frechet_max"].median())
        records.append(record)
    return pd.DataFrame.from_records(records)


def format_lateral(table: pd.DataFrame) -> str:
    lines = []
    for row in table.to_dict("records"):
        twin, actuated = (_pct(*(row[f"{pair}_agree{s}"] for s in ("_share", "_low", "_high")))
                          for pair in CONFUSION_PAIRS)
        row = pd.Series(row)
        lines.append(f"{row.preset}, a_lat/(μg) in {row.a_lat_over_mu_g}: {row.runs} runs; outcomes agree twin–physics "
                     f"{twin}, actuated–physics {actuated}; "
                     f"median Fréchet twin–physics {row.twin_physics_frechet_max_median:.2f} m, actuated–physics "
                     f"{row.actuated_physics_frechet_max_median:.2f} m")
    return "\n".join(lines)


# --- text ----------------------------------------------------------------------------------------------


def format_confusion(table: pd.DataFrame, runs: pd.DataFrame) -> str:
    lines = []
    for (name, pair), group in table.groupby(["preset", "pair"], sort=False):
        a, b = pair.split("_")
        present = [o for o in OUTCOME_ORDER if group.loc[(group["a"] == o) | (group["b"] == o), "count"].sum()]
        k, n = agreement(runs[runs["preset"] == name], pair)
        lines.append(f"{name}: {a} (rows) vs {b} (columns), {n} runs; outcomes agree in {k} = "
                     f"{_pct(*_share(k, n))}")
        width = max(len(o) for o in present) if present else 8
        cell = 24
        lines.append(" " * (width + 2) + "".join(f"{o:>{cell}}" for o in present))
        for oa in present:
            row = group[group["a"] == oa].set_index("b")
            texts = [f"{int(row.loc[ob, 'count'])} ({100 * row.loc[ob, 'share']:.0f} % "
                     f"[{100 * row.loc[ob, 'low']:.0f}, {100 * row.loc[ob, 'high']:.0f}])" for ob in present]
            lines.append(f"  {oa:<{width}}" + "".join(f"{t:>{cell}}" for t in texts))
        lines.append("")
    return "\n".join(lines).rstrip()


def format_events(table: pd.DataFrame, keys: list[str]) -> str:
    lines = []
    for row in table.itertuples(index=False):
        row = row._asdict()
        label = ", ".join(f"{k} {row[k]}" for k in keys)
        by_twin, by_actuated = (_pct(*(row[f"unpredicted_by_{ref}{suffix}"] for suffix in ("_share", "_low", "_high")))
                                for ref in ("twin", "actuated"))
        lines.append(f"{label} ({row['runs']} runs): safety events in twin {row['twin_event_runs']}, actuated "
                     f"{row['actuated_event_runs']}, physics {row['physics_event_runs']} runs; physics runs with an "
                     f"event the twin did not have: {row['unpredicted_by_twin']} = {by_twin}; the actuated twin did "
                     f"not have: {row['unpredicted_by_actuated']} = {by_actuated}")
    return "\n".join(lines)


def format_sizes(table: pd.DataFrame) -> str:
    columns = {"preset": "preset", "n_havs": "N_H", "runs": "runs", "twin_success_share": "twin ok",
               "actuated_success_share": "actuated ok", "physics_success_share": "physics ok",
               "twin_physics_agree_share": "agree twin-phys", "actuated_physics_agree_share": "agree act-phys"}
    shown = table[list(columns)].rename(columns=columns).copy()
    for column in ("twin ok", "actuated ok", "physics ok", "agree twin-phys", "agree act-phys"):
        shown[column] = (100 * shown[column]).map(lambda v: f"{v:.1f} %")
    return shown.to_string(index=False)


def format_divergence(table: pd.DataFrame) -> str:
    shown = table.copy()
    for measure, _ in DIVERGENCE:
        shown[measure] = [f"{m:.2f} / {p:.2f}" for m, p in zip(shown[f"{measure}_median"], shown[f"{measure}_p90"],
                                                                 strict=True)]
    keep = [c for c in shown.columns if not c.endswith(("_median", "_p90"))]
    return shown[keep].to_string(index=False)


# --- figures -------------------------------------------------------------------------------------------


def _figure(width: float, height: float):
    from matplotlib.figure import Figure

    return Figure(figsize=(width, height), dpi=130, layout="constrained")


def divergence_figure(havs: pd.DataFrame):
    """KDEs of the per-HAV measures on a log10 axis: one column per pair, one row per measure, one curve per
    controller preset (side by side in every panel)."""
    from pj_studies.figures import kde

    presets = list(dict.fromkeys(havs["preset"]))
    fig = _figure(4.2 * len(PAIRS), 2.8 * len(DIVERGENCE))
    axes = fig.subplots(len(DIVERGENCE), len(PAIRS), squeeze=False)
    for row, (measure, label) in enumerate(DIVERGENCE):
        values = havs[measure].to_numpy(dtype=float)
        positive = values[np.isfinite(values) & (values > 0)]
        low, high = (np.log10(positive.min()) - 0.3, np.log10(positive.max()) + 0.3) if len(positive) else (-3, 1)
        grid = np.linspace(low, high, 300)
        for col, pair in enumerate(PAIRS):
            ax = axes[row, col]
            for k, name in enumerate(presets):
                chosen = havs[(havs["pair"] == pair) & (havs["preset"] == name)][measure].to_numpy(dtype=float)
                chosen = chosen[np.isfinite(chosen) & (chosen > 0)]
                if len(chosen) == 0:
                    continue
                logs = np.log10(chosen)
                ax.plot(10**grid, kde(logs, grid), color=PRESET_COLORS[k % len(PRESET_COLORS)],
                        label=f"{name} (n = {len(chosen)}, median {np.median(chosen):.2g} m)")
                ax.axvline(np.median(chosen), color=PRESET_COLORS[k % len(PRESET_COLORS)], lw=0.8, ls=":")
            ax.set_xscale("log")
            ax.set_xlabel(label)
            ax.set_ylabel("density per decade of the value [-]")
            ax.set_title(PAIR_LABELS[pair], fontsize=10)
            ax.legend(fontsize=7, loc="upper left")
    fig.suptitle("Divergence per HAV between the simulators (KDE on a log axis; dotted: medians)")
    return fig


def confusion_figure(table: pd.DataFrame, runs: pd.DataFrame):
    """The confusion matrices as heatmaps: one row per pair, one column per preset; count and share per cell."""
    presets = list(dict.fromkeys(table["preset"]))
    fig = _figure(3.6 * len(presets), 3.2 * len(CONFUSION_PAIRS))
    axes = fig.subplots(len(CONFUSION_PAIRS), len(presets), squeeze=False)
    for row, pair in enumerate(CONFUSION_PAIRS):
        a, b = pair.split("_")
        for col, name in enumerate(presets):
            ax = axes[row, col]
            group = table[(table["pair"] == pair) & (table["preset"] == name)]
            matrix = np.array([[group[(group["a"] == oa) & (group["b"] == ob)]["count"].sum() for ob in OUTCOME_ORDER]
                               for oa in OUTCOME_ORDER])
            n = max(1, int(matrix.sum()))
            ax.imshow(matrix / n, cmap="Greys", vmin=0, vmax=1)
            for i in range(len(OUTCOME_ORDER)):
                for j in range(len(OUTCOME_ORDER)):
                    share = matrix[i, j] / n
                    ax.text(j, i, f"{matrix[i, j]}\n{100 * share:.0f} %", ha="center", va="center", fontsize=8,
                            color="white" if share > 0.5 else "black")
            ax.set_xticks(range(len(OUTCOME_ORDER)), OUTCOME_ORDER, fontsize=8)
            ax.set_yticks(range(len(OUTCOME_ORDER)), OUTCOME_ORDER, fontsize=8)
            ax.set_xlabel(f"outcome in {b}")
            ax.set_ylabel(f"outcome in the {'ideal twin' if a == 'twin' else 'actuated twin'}")
            k, total = agreement(runs[runs["preset"] == name], pair)
            ax.set_title(f"{name}: agree {_pct(*_share(k, total))}", fontsize=9)
    fig.suptitle("Outcome of the same scenario in a twin against MuJoCo (count, share of runs)")
    return fig


def validity_table(runs: pd.DataFrame, havs: pd.DataFrame) -> pd.DataFrame:
    """Per (preset, value): runs, agreement per pair and unpredicted-event shares with intervals, divergence medians,
    and the largest commanded lateral acceleration (median over runs)."""
    events = event_table(runs, ["preset", "value"])
    medians = divergence_table(havs, ["preset", "value"])
    wide = medians.pivot_table(index=["preset", "value"], columns="pair",
                               values=[f"{m}_median" for m, _ in DIVERGENCE]).reset_index()
    wide.columns = ["_".join(str(c) for c in col if c) if isinstance(col, tuple) else col for col in wide.columns]
    lateral = finished(runs).groupby(["preset", "value"])["physics_max_lateral_acceleration"].median()
    table = events.merge(wide, on=["preset", "value"], how="left")
    table["physics_max_lateral_acceleration_median"] = [lateral.get((p, v), np.nan)
                                                        for p, v in zip(table["preset"], table["value"], strict=True)]
    table = table.merge(model_error_tests(runs), on=["preset", "value"], how="left")
    from pj_studies import verdicts

    done = finished(runs)
    if verdicts.has_ceiling(done):  # the chaos ceiling per value: agreement below it is a model limit
        done = done[done["physics_perturbed_outcome_agree"].notna()]
        pairs = ["twin_physics", "actuated_physics", "physics_perturbed"]

        def ceiling_only(columns: dict) -> dict:  # the twins' own agreement is in the event table already
            return {key: item for key, item in columns.items() if key.startswith("physics_perturbed")
                    or "ceiling" in key or key.endswith("runs_to_decide")}

        ceiling = pd.DataFrame.from_records(
            [{"preset": preset, "value": value}
             | ceiling_only(verdicts.agreement_columns(group, pairs, verdicts.MARGIN))
             for (preset, value), group in done.groupby(["preset", "value"], sort=False)])
        table = table.merge(ceiling, on=["preset", "value"], how="left")
    return table.sort_values(["preset", "value"], ignore_index=True)


MODEL_ERROR = "actuated_physics_max_error_before_split_median"
"""The run-level column the validity map's model test reads: the median over the run's HAVs of the actuated twin's
max error against physics before their first differing decision [m]."""


def model_error_tests(runs: pd.DataFrame) -> pd.DataFrame:
    """Per (preset, value): the one-sided paired Wilcoxon signed-rank p that the actuated twin's error before the
    split (MODEL_ERROR) is larger than at the parameter's nominal value, over the scenarios (seeds) both ran; every
    value meets the same scenarios. NaN at the nominal, and with fewer than 6 differing pairs."""
    from scipy.stats import wilcoxon

    done = finished(runs)
    records = []
    if done.empty or MODEL_ERROR not in done or done["parameter"].isna().all():
        return pd.DataFrame(columns=["preset", "value", "model_error_pairs", "model_error_p"])
    nominal = VALIDITY_PARAMETERS[done["parameter"].dropna().iloc[0]].nominal
    for preset, group in done.groupby("preset", sort=False):
        wide = group.pivot_table(index="seed", columns="value", values=MODEL_ERROR, aggfunc="first")
        for value in wide.columns:
            p, pairs = np.nan, 0
            if value != nominal and nominal in wide.columns:
                both = wide[[value, nominal]].dropna()
                difference = (both[value] - both[nominal]).to_numpy(dtype=float)
                pairs = len(difference)
                if np.count_nonzero(difference) >= 6:
                    p = float(wilcoxon(difference, alternative="greater").pvalue)
            records.append({"preset": preset, "value": value, "model_error_pairs": pairs, "model_error_p": p})
    return pd.DataFrame(records)


def _share_errorbar(ax, x, group: pd.DataFrame, column: str, **style) -> None:
    """The share `{column}_share` of each row in % against x, whiskers to its Wilson interval (`_low`, `_high`)."""
    share = group[f"{column}_share"].to_numpy(dtype=float)
    err = np.vstack([share - group[f"{column}_low"], group[f"{column}_high"] - share])
    ax.errorbar(x, 100 * share, yerr=100 * err, marker="o", capsize=3, **style)


def validity_figure(table: pd.DataFrame, parameter: str):
    """Agreement and unpredicted events (95 % intervals) and the divergence medians against the parameter."""
    spec = VALIDITY_PARAMETERS[parameter]
    presets = list(dict.fromkeys(table["preset"]))
    fig = _figure(17, 4.0)
    values = table["value"].to_numpy(dtype=float)
    finite = values[np.isfinite(values)]
    dodge = 0.012 * (np.ptp(finite) if len(finite) > 1 and np.ptp(finite) > 0 else 1.0)  # presets side by side
    ax_agree, ax_events, ax_div, ax_model = fig.subplots(1, 4)
    for k, name in enumerate(presets):
        color = PRESET_COLORS[k % len(PRESET_COLORS)]
        group = table[table["preset"] == name].sort_values("value")
        x = group["value"].to_numpy(dtype=float) + (k - (len(presets) - 1) / 2) * dodge
        for pair, style in (("twin_physics", "-"), ("actuated_physics", "--")):
            _share_errorbar(ax_agree, x, group, f"{pair}_agree", color=color, ls=style,
                            label=f"{name}: {PAIR_LABELS[pair]}")
        _share_errorbar(ax_events, x, group, "unpredicted_by_twin", color=color, label=name)
        for pair, style in (("twin_physics", "-"), ("actuated_physics", "--")):
            column = f"frechet_median_{pair}"
            if column in group:
                ax_div.plot(x, group[column], color=color, ls=style, marker="o", label=f"{name}: {PAIR_LABELS[pair]}")
            column = f"max_error_before_split_median_{pair}"
            if column in group:
                ax_model.plot(x, group[column], color=color, ls=style, marker="o",
                              label=f"{name}: {PAIR_LABELS[pair]}")
    for ax in (ax_agree, ax_events, ax_div, ax_model):
        ax.set_xlabel(f"{parameter} {spec.symbol}")
        if spec.labels:
            ax.set_xticks(range(len(spec.labels)), spec.labels)
    ax_agree.set_ylabel("runs with the same outcome [%]")
    ax_agree.set_ylim(-5, 105)
    ax_agree.axhline(100 * TRUST_AGREEMENT, color="0.6", lw=0.8, ls=":")
    ax_agree.legend(fontsize=7)
    ax_events.set_ylabel("physics runs with a safety event\nthe ideal twin did not have [%]")
    ax_events.set_ylim(-5, 105)
    ax_events.legend(fontsize=7)
    ax_div.set_ylabel("median Fréchet distance per HAV [m]")
    ax_div.set_yscale("log")
    ax_div.legend(fontsize=7)
    ax_model.set_ylabel("median max error before the split per HAV [m]")
    ax_model.set_yscale("log")
    ax_model.axhline(MODEL_ERROR_BOUND, color="0.6", lw=0.8, ls=":")
    ax_model.legend(fontsize=7)
    fig.suptitle(f"Validity map over {parameter} ({spec.symbol}); 95 % Wilson intervals")
    return fig


def validity_overview(tables: dict[str, pd.DataFrame]):
    """The whole validity map on one page: a row per parameter (`validity_table` of its study), its twin–physics
    outcome agreement (95 % intervals) and the actuated twin's median error before the split against the value,
    one curve per controller preset."""
    fig = _figure(10, 2.3 * len(tables))
    axes = fig.subplots(len(tables), 2, squeeze=False)
    for (parameter, table), (ax_agree, ax_model) in zip(tables.items(), axes, strict=True):
        spec = VALIDITY_PARAMETERS[parameter]
        for k, name in enumerate(dict.fromkeys(table["preset"])):
            color = PRESET_COLORS[k % len(PRESET_COLORS)]
            group = table[table["preset"] == name].sort_values("value")
            x = group["value"].to_numpy(dtype=float)
            _share_errorbar(ax_agree, x, group, "twin_physics_agree", color=color, label=name)
            column = "max_error_before_split_median_actuated_physics"
            if column in group:
                ax_model.plot(x, group[column], color=color, marker="o", label=name)
        for ax in (ax_agree, ax_model):
            ax.set_xlabel(f"{parameter} {spec.symbol}")
            if spec.labels:
                ax.set_xticks(range(len(spec.labels)), spec.labels)
            ax.axvline(spec.nominal, color="0.85", lw=3, zorder=0)
        ax_agree.set_ylabel("same outcome,\ntwin vs physics [%]")
        ax_agree.set_ylim(-5, 105)
        ax_agree.axhline(100 * TRUST_AGREEMENT, color="0.6", lw=0.8, ls=":")
        ax_model.set_ylabel("actuated twin error\nbefore the split [m]")
        ax_model.set_yscale("log")
        ax_model.axhline(MODEL_ERROR_BOUND, color="0.6", lw=0.8, ls=":")
    axes[0, 0].legend(fontsize=7)
    fig.suptitle("Validity map: one physical parameter at a time (grey bar: nominal; dotted: 90 % agreement, "
                 f"{MODEL_ERROR_BOUND:.2f} m)", fontsize=10)
    return fig


def trust_sentences(table: pd.DataFrame, parameter: str) -> list[str]:
    """Per preset: the values where the twin–physics outcome agreement falls below TRUST_AGREEMENT (its interval's
    upper end below it: significantly), or that it does not within the values tried; then where the vehicle model
    fails (`model_sentence`)."""
    spec = VALIDITY_PARAMETERS[parameter]
    sentences = []
    for name, group in table.groupby("preset", sort=False):
        group = group.sort_values("value")
        below = group[group["twin_physics_agree_high"] < TRUST_AGREEMENT]
        nominal = group[group["value"] == spec.nominal]
        reference = (f"at the nominal {spec.label(spec.nominal)} the outcomes agree in "
                     f"{100 * nominal['twin_physics_agree_share'].iloc[0]:.0f} % of runs; ") if len(nominal) else ""
        if below.empty:
            tried = ", ".join(spec.label(v) for v in group["value"])
            sentences.append(f"{parameter}, {name}: {reference}at no value tried ({tried}) is the twin–physics "
                             f"agreement significantly below {100 * TRUST_AGREEMENT:.0f} %")
        else:
            values = ", ".join(f"{spec.label(v)} ({100 * s:.0f} % of {n} runs)" for v, s, n in
                               zip(below["value"], below["twin_physics_agree_share"], below["runs"], strict=True))
            sentences.append(f"{parameter}, {name}: {reference}the twin–physics agreement is significantly below "
                             f"{100 * TRUST_AGREEMENT:.0f} % at {values}")
        if "twin_ceiling_verdict" in group:
            limit = group[group["twin_ceiling_verdict"] == "below the ceiling"]
            chaos = below[below["physics_perturbed_agree_high"] < TRUST_AGREEMENT]
            sentences[-1] += ("; below physics' own agreement (a model limit) at "
                              + (", ".join(spec.label(v) for v in limit["value"]) or "no value"))
            if len(chaos):
                sentences[-1] += ("; physics agrees with itself less too (chaos, not the model) at "
                                  + ", ".join(spec.label(v) for v in chaos["value"]))
        sentences[-1] += "; " + model_sentence(group, spec)
    return sentences


MODEL_ERROR_P = 0.05
"""Significance of the paired test (`model_error_tests`) for the validity sentence's "larger than at the nominal"."""


def model_sentence(group: pd.DataFrame, spec) -> str:
    """For one preset's rows: the values where the actuated twin's median error before the split is above
    MODEL_ERROR_BOUND and significantly larger than at the nominal value (paired over the same scenarios), there
    the vehicle model stops describing the physical vehicle; or that it does not within the values tried."""
    column = "max_error_before_split_median_actuated_physics"
    if column not in group or group[column].isna().all():
        return "no actuated-twin error before a split measured"
    rows = group.set_index("value")
    errors = rows[column]
    p = rows["model_error_p"] if "model_error_p" in rows else pd.Series(np.nan, index=rows.index)
    nominal = (f"{errors[spec.nominal]:.2f} m at the nominal {spec.label(spec.nominal)}, "
               if spec.nominal in errors.index and np.isfinite(errors[spec.nominal]) else "")
    failing = errors[(errors > MODEL_ERROR_BOUND) & (p < MODEL_ERROR_P)]
    if failing.empty:
        largest = errors.idxmax()
        return (f"the actuated twin's error before the first split (median per HAV) is {nominal}nowhere both above "
                f"{MODEL_ERROR_BOUND:.2f} m and significantly larger than at the nominal (largest "
                f"{errors[largest]:.2f} m at {spec.label(largest)})")
    values = ", ".join(f"{spec.label(v)} ({errors[v]:.2f} m, p = {p[v]:.2g})" for v in failing.index)
    return (f"the actuated twin's error before the first split (median per HAV) is {nominal}above "
            f"{MODEL_ERROR_BOUND:.2f} m and larger than there (paired Wilcoxon p < {MODEL_ERROR_P:g}) at {values}: "
            "there the kinematic vehicle model no longer describes the physical vehicle")


# --- the report ----------------------------------------------------------------------------------------


def write_validation_report(data, out: Path, figures: bool = True, margin: float | None = None) -> ValidationReport:
    """Tables and figures of the validation study `data` (`pj_studies.loading.StudyData`) into `out`; margin: the
    equivalence margin of the transfer verdicts (a share; default `verdicts.MARGIN`, ±5 points)."""
    from pj_studies import verdicts

    margin = verdicts.MARGIN if margin is None else margin
    runs = data.runs
    files = [out / "runs.parquet"]
    runs.to_parquet(files[0], index=False)
    done = finished(runs)
    errors = runs[runs["outcome"] == "error"]
    sections = []
    design = data.design
    header = (f"controller presets: {', '.join(design.params)}; vehicles {', '.join(design.vehicle_presets)}; "
              f"cap {data.design.max_steps:,} steps; N_H {', '.join(map(str, data.design.sizes))}; "
              f"rho {', '.join(f'{d:g}' for d in data.design.densities)}")
    if len(errors):
        header += f"\n{len(errors)} runs raised, e.g. {errors.iloc[0]['run_id']}: {errors.iloc[0]['error']}"
    sections.append(header)
    if done.empty:
        return ValidationReport("\n\n".join(sections + ["no finished runs yet"]), files, pd.DataFrame(),
                                pd.DataFrame(), pd.DataFrame())
    wall = done["wall_time_s"].to_numpy(dtype=float)
    sections.append(f"time per run (three simulators and the measures): mean {wall.mean():.1f} s, median "
                    f"{np.median(wall):.1f} s, max {wall.max():.1f} s over {len(done)} runs; "
                    f"physics {done['physics_wall_time_s'].sum() / done['wall_time_s'].sum():.0%} of it")

    confusion = pd.concat([confusion_table(runs, pair) for pair in CONFUSION_PAIRS], ignore_index=True)
    events = event_table(runs, ["preset"])
    sizes = event_table(runs, ["preset", "n_havs"]).sort_values(["preset", "n_havs"], ignore_index=True)
    havs = hav_divergence(runs)
    divergence = divergence_table(havs, ["preset"])
    for name, table in (("confusion", confusion), ("events", events), ("sizes", sizes), ("divergence", divergence)):
        path = out / f"{name}.csv"
        table.to_csv(path, index=False)
        files.append(path)
    agreement = verdicts.agreement_table(runs, margin)
    transfer = verdicts.transfer_table(runs, margin)
    for name, table in (("agreement", agreement), ("transfer", transfer)):
        path = out / f"{name}.csv"
        table.to_csv(path, index=False)
        files.append(path)
    perturbation = getattr(design, "perturbation", 0.0)
    ceiling = (f"the chaos ceiling: each simulator against itself from HAV 0's start moved by {100 * perturbation:g} "
               "cm" if verdicts.has_ceiling(runs) else "no chaos ceiling (the study ran with --perturbation 0)")
    sections.append(f"What transfers to physics, and agreement beside the chaos ceiling ({ceiling}; paired by "
                    f"scenario, Newcombe intervals, margin ±{100 * margin:g} points):\n"
                    + "\n".join(verdicts.sentences(agreement, transfer, perturbation)))
    sections.append("Outcome confusion (count (share of the preset's runs [95 % Wilson interval])):\n"
                    + format_confusion(confusion, runs))
    sections.append("Safety events (runs with at least one; shares with 95 % Wilson intervals):\n"
                    + format_events(events, ["preset"]))
    sections.append("Per swarm size (success share per simulator; outcome agreement per pair):\n"
                    + format_sizes(sizes))
    sections.append("Divergence per HAV (median / 90th percentile [m]):\n" + format_divergence(divergence))
    lateral = lateral_table(runs)
    lateral.to_csv(out / "lateral.csv", index=False)
    files.append(out / "lateral.csv")
    sections.append("Against the largest lateral acceleration the controller commanded, relative to what the ground "
                    "carries (a_lat = v_ref² tan|φ_ref| / l0 of the physics run's decisions, μ g; for the physical "
                    "preset the references overstate it):\n" + format_lateral(lateral))
    validity = None
    if data.study == "validity":
        validity = validity_table(runs, havs)
        path = out / "validity.csv"
        validity.to_csv(path, index=False)
        files.append(path)
        parameter = data.design.parameter
        columns = ["preset", "value", "runs", "twin_physics_agree_share", "actuated_physics_agree_share",
                   "physics_perturbed_agree_share", "unpredicted_by_twin_share", "frechet_median_twin_physics",
                   "frechet_median_actuated_physics", "physics_max_lateral_acceleration_median"]
        shown = validity[[c for c in columns if c in validity]].copy()
        shown["value"] = shown["value"].map(VALIDITY_PARAMETERS[parameter].label)
        sections.append(f"Validity map over {parameter} ({VALIDITY_PARAMETERS[parameter].symbol}):\n"
                        + shown.to_string(index=False, float_format=lambda v: f"{v:.3g}")
                        + "\n" + "\n".join(trust_sentences(validity, parameter)))
    if figures:
        drawn = [("confusion.png", confusion_figure(confusion, runs)), ("divergence.png", divergence_figure(havs)),
                 ("transfer.png", verdicts.forest_figure(transfer))]
        if validity is not None:
            drawn.append(("validity.png", validity_figure(validity, data.design.parameter)))
        for name, fig in drawn:
            path = out / name
            fig.savefig(path)
            files.append(path)
    return ValidationReport("\n\n".join(sections), files, confusion, events, divergence, validity,
                            {"sizes": sizes, "havs": havs, "agreement": agreement, "transfer": transfer})
