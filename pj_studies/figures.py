"""The paper-like figures of a study report, drawn with matplotlib's object API (no pyplot state, Agg).

    swarm / avoid-jack   outcomes.png      per N_H × ρ cell, bars of success (gray), deadlock (red),
                                           livelock (blue): a) share of runs, b) share of HAVs, with 95 %
                                           intervals (paper Fig. "Swarm performance", left and right)
                         failures.png      three heatmaps: success, deadlock, livelock share of runs [%]
                         path_deviation.png  cell colour = mean path deviation; gray curve = KDE of the
                                           per-HAV values on a log10 axis (paper Fig. "speed and deviation" a)
                         avg_speed.png     the same for average speed [m/s] on a linear axis (b)
    avoid-jack           completion.png    task completion per N_H beside the paper's values
    params               params.png        deadlock and livelock share per candidate value, one panel per
                                           parameter titled with the paper's symbol and unit, values with their
                                           unit; the selected value outlined (paper Fig. "param study")

Every function returns a `matplotlib.figure.Figure`; `draw_study` saves them as PNG.
"""

from __future__ import annotations

import dataclasses
import re
import sys
from pathlib import Path

import numpy as np
import pandas as pd

from pj_studies.stats import wilson_interval
from pj_studies.tables import avoid_jack_comparison

COLORS = {"success": "#9a9a9a", "deadlock": "#d62728", "livelock": "#1f77b4"}
DPI = 130


def _figure(width: float, height: float):
    from matplotlib.figure import Figure

    return Figure(figsize=(width, height), dpi=DPI, layout="constrained")


def _grid(cells: pd.DataFrame):
    sizes = sorted(cells["n_havs"].unique())
    densities = sorted(cells["density"].unique())
    return sizes, densities


def _grid_axes(ax, sizes, densities, title: str) -> None:
    ax.set_xlim(0, len(densities))
    ax.set_ylim(0, len(sizes))
    ax.set_xticks(np.arange(len(densities)) + 0.5, [f"{100 * d:g}" for d in densities])
    ax.set_yticks(np.arange(len(sizes)) + 0.5, [str(n) for n in sizes])
    ax.set_xlabel("collision density ρ [%]")
    ax.set_ylabel("swarm size $N_H$")
    ax.set_title(title)
    for k in range(1, len(densities)):
        ax.axvline(k, color="0.8", lw=0.8)
    for k in range(1, len(sizes)):
        ax.axhline(k, color="0.8", lw=0.8)
    ax.tick_params(length=0)


def outcomes(cells: pd.DataFrame):
    """a) share of runs, b) share of HAVs affected (did not reach every goal), c) share of HAVs stranded (not at
    their current goal: the reading of the paper's Fig. b), as three bars in every N_H × ρ cell."""
    sizes, densities = _grid(cells)
    panels = (("a) runs", "", "{}_lo", "{}_hi"),
              ("b) HAVs affected in failed runs", "hav_", "hav_{}_lo", "hav_{}_hi"),
              ("c) HAVs stranded in failed runs", "hav_stranded_", "hav_stranded_{}_lo", "hav_stranded_{}_hi"))
    fig = _figure(max(8.0, 1.0 + 1.2 * len(panels) * len(densities)), max(3.2, 1.4 + 1.05 * len(sizes)))
    axes = fig.subplots(1, len(panels))
    for ax, (title, prefix, lo, hi) in zip(axes, panels, strict=True):
        _grid_axes(ax, sizes, densities, title)
        for row in cells.itertuples():
            x0, y0 = densities.index(row.density), sizes.index(row.n_havs)
            for k, outcome in enumerate(("success", "deadlock", "livelock")):
                value = getattr(row, f"{prefix}{outcome}")
                if not np.isfinite(value):
                    continue
                x = x0 + 0.2 + 0.3 * k
                ax.bar(x, 0.72 * value, width=0.26, bottom=y0 + 0.08, color=COLORS[outcome], align="center")
                low = getattr(row, lo.format(outcome) if "{}" in lo else lo, np.nan)
                high = getattr(row, hi.format(outcome) if "{}" in hi else hi, np.nan)
                if np.isfinite(low) and np.isfinite(high):
                    ax.plot([x, x], [y0 + 0.08 + 0.72 * low, y0 + 0.08 + 0.72 * high], color="black", lw=0.8)
                ax.text(x, y0 + 0.83, f"{abs(100 * value):.0f}", ha="center", va="bottom", fontsize=7)
    handles = [_patch(COLORS[o], o) for o in ("success", "deadlock", "livelock")]
    fig.legend(handles=handles, loc="outside lower center", ncols=3, frameon=False)
    fig.suptitle("Outcomes per cell [%] (lines: 95 % intervals)", fontsize=11)
    return fig


def _patch(color: str, label: str):
    from matplotlib.patches import Patch

    return Patch(facecolor=color, label=label)


def failures(cells: pd.DataFrame):
    """Heatmaps of the success, deadlock and livelock share of runs [%]."""
    sizes, densities = _grid(cells)
    fig = _figure(1.5 + 3.3 * 3 * max(1, len(densities)) / 5, 1.6 + 0.55 * len(sizes))
    axes = fig.subplots(1, 3)
    cmaps = {"success": "Greys", "deadlock": "Reds", "livelock": "Blues"}
    for ax, outcome in zip(axes, ("success", "deadlock", "livelock"), strict=True):
        grid = np.full((len(sizes), len(densities)), np.nan)
        for row in cells.itertuples():
            grid[sizes.index(row.n_havs), densities.index(row.density)] = 100 * getattr(row, outcome)
        image = ax.imshow(grid, origin="lower", cmap=cmaps[outcome], vmin=0, vmax=100, aspect="auto")
        for (i, j), value in np.ndenumerate(grid):
            if np.isfinite(value):
                ax.text(j, i, f"{value:.0f}", ha="center", va="center", fontsize=8,
                        color="white" if value > 60 else "black")
        ax.set_xticks(range(len(densities)), [f"{100 * d:g}" for d in densities])
        ax.set_yticks(range(len(sizes)), [str(n) for n in sizes])
        ax.set_xlabel("ρ [%]")
        ax.set_ylabel("$N_H$")
        ax.set_title(f"{outcome} [% of runs]")
        fig.colorbar(image, ax=ax, shrink=0.85)
    return fig


def kde(values: np.ndarray, grid: np.ndarray) -> np.ndarray:
    """Gaussian kernel density estimate on `grid` (Silverman's bandwidth); zeros if it cannot be formed."""
    values = values[np.isfinite(values)]
    if values.size < 2:
        return np.zeros_like(grid)
    spread = min(values.std(ddof=1), np.subtract(*np.percentile(values, [75, 25])) / 1.34) or values.std(ddof=1)
    if not spread > 0:
        spread = max(abs(values.mean()) * 0.01, 1e-3)
    bandwidth = 0.9 * spread * values.size ** -0.2
    z = (grid[:, None] - values[None, :]) / bandwidth
    return np.exp(-0.5 * z**2).sum(axis=1) / (values.size * bandwidth * np.sqrt(2 * np.pi))


def metric_heatmap(cells: pd.DataFrame, havs: pd.DataFrame, metric: str, label: str, *, log: bool, cmap: str):
    """Cell colour = the cell's mean `metric` (from `cells`); gray curve = KDE of the per-HAV values."""
    sizes, densities = _grid(cells)
    fig = _figure(2.2 + 1.6 * len(densities), 1.4 + 0.95 * len(sizes))
    ax = fig.subplots()
    grid = np.full((len(sizes), len(densities)), np.nan)
    for row in cells.itertuples():
        grid[sizes.index(row.n_havs), densities.index(row.density)] = getattr(row, metric)
    image = ax.imshow(grid, origin="lower", cmap=cmap, aspect="auto", alpha=0.75,
                      extent=(0, len(densities), 0, len(sizes)))
    fig.colorbar(image, ax=ax, label=f"mean {label}")
    values = havs[metric].to_numpy(dtype=float)
    values = values[np.isfinite(values) & ((values > 0) if log else True)]
    note = ""
    if values.size:
        transformed = np.log10(values) if log else values
        lo, hi = np.percentile(transformed, [0.5, 99.5])
        if log:
            lo, hi = min(lo, 0.0), max(hi, 0.3)
            lo, hi = lo - 0.04 * (hi - lo), hi + 0.04 * (hi - lo)
        else:
            lo, hi = 0.0, 1.05 * max(hi, 1e-3)
        support = np.linspace(lo, hi, 200)
        for (n, d), group in havs.groupby(["n_havs", "density"]):
            data = group[metric].to_numpy(dtype=float)
            data = data[np.isfinite(data) & ((data > 0) if log else True)]
            curve = kde(np.log10(data) if log else data, support)
            if not curve.any():
                continue
            x0, y0 = densities.index(d), sizes.index(n)
            xs = x0 + 0.05 + 0.9 * (support - lo) / (hi - lo)
            ax.plot(xs, y0 + 0.06 + 0.72 * curve / curve.max(), color="0.15", lw=1.1)
        if log:
            note = (f"curves: KDE of the per-HAV values over log10 {label} from {lo:.2f} to {hi:.2f} "
                    f"(×{10 ** lo:.2g} to ×{10 ** hi:.3g}) in every cell")
        else:
            note = f"curves: KDE of the per-HAV values over {label} from {lo:.2g} to {hi:.2g} in every cell"
    for row in cells.itertuples():
        value = getattr(row, metric)
        if np.isfinite(value):
            ax.text(densities.index(row.density) + 0.94, sizes.index(row.n_havs) + 0.9, f"{value:.2f}",
                    ha="right", va="top", fontsize=7, bbox={"facecolor": "white", "alpha": 0.6, "lw": 0, "pad": 1})
    _grid_axes(ax, sizes, densities, f"{label}: cell colour = mean over runs")
    if note:
        fig.supxlabel(note, fontsize=8, color="0.3")
    return fig


def path_deviation(cells: pd.DataFrame, havs: pd.DataFrame):
    """Mean path deviation per cell with per-HAV KDEs on a log scale (paper Fig. "speed and deviation" a)."""
    return metric_heatmap(cells, havs, "path_deviation", "path deviation [-]", log=True, cmap="YlOrRd")


def avg_speed(cells: pd.DataFrame, havs: pd.DataFrame):
    """Mean average speed per cell with per-HAV KDEs (paper Fig. "speed and deviation" b)."""
    return metric_heatmap(cells, havs, "avg_speed", "average speed [m/s]", log=False, cmap="YlGnBu")


def completion(comparison: pd.DataFrame):
    """Task completion per N_H: this testbed (95 % Wilson interval) beside the paper's two methods."""
    fig = _figure(max(5.5, 2.5 + 2.2 * len(comparison)), 3.8)
    ax = fig.subplots()
    x = np.arange(len(comparison))
    width = 0.26
    ours = 100 * comparison["completion"].to_numpy()
    # Clipped at 0: at a share of exactly 1 the Wilson bound can land an ulp below it (1 − 1e-16).
    err = np.clip(np.vstack([ours - 100 * comparison["completion_lo"].to_numpy(),
                             100 * comparison["completion_hi"].to_numpy() - ours]), 0.0, None)
    ax.bar(x - width, ours, width, yerr=err, capsize=3, color="#2ca02c", label="this testbed (Prevent-Jack)")
    ax.bar(x, 100 * comparison["paper_prevent_jack"], width, color="#98df8a", label="paper: Prevent-Jack")
    ax.bar(x + width, 100 * comparison["paper_avoid_jack"], width, color="#c5b0d5", label="paper: Avoid-Jack")
    for offset, values in ((-width, ours), (0, 100 * comparison["paper_prevent_jack"]),
                           (width, 100 * comparison["paper_avoid_jack"])):
        for xi, value in zip(x + offset, values, strict=True):
            if np.isfinite(value):
                ax.text(xi + 0.02, value + 1.5, f"{value:.1f}", ha="left", fontsize=8)
    ax.set_xticks(x, [f"$N_H$ = {n}\nρ = {100 * d:g} %" for n, d in zip(comparison["n_havs"], comparison["density"],
                                                                         strict=True)])
    ax.set_ylim(0, 115)
    ax.set_ylabel("task completion [% of runs]")
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8, frameon=False)
    ax.set_title("Comparison to Avoid-Jack")
    return fig


_DOC_ROW = re.compile(r"^\s{4}(\w+)\s+(\S+)\s+\[([^\]]*)\]")


def parameter_label(path: str) -> tuple[str, str]:
    """(symbol, unit) of a controller parameter named by its `path` ("evade.weight" -> ("$w_{evade}$", "")),
    read from the symbol table in its dataclass's docstring (pj_core/params.py), the one place that names them.

    symbol: matplotlib mathtext of the paper's symbol, or the path where the docstring gives none ("-");
    unit: as the docstring writes it, "" for dimensionless ([-]).
    """
    from pj_core.params import ControllerParams

    owner: type = ControllerParams
    *groups, name = path.split(".")
    for group in groups:
        owner = {f.name: f for f in dataclasses.fields(owner)}[group].type
        owner = getattr(sys.modules[ControllerParams.__module__], owner) if isinstance(owner, str) else owner
    for line in (owner.__doc__ or "").splitlines():
        match = _DOC_ROW.match(line)
        if match and match.group(1) == name:
            symbol, unit = match.group(2), match.group(3).strip()
            if symbol == "-":
                return path, "" if unit == "-" else unit
            # d_evade^LA -> d_{evade}^{LA}; Δ_{I_prog} -> Δ_{I_{prog}}
            math = re.sub(r"([_^])(?!\{)([^\s_^{}]+)", r"\1{\2}", symbol)
            return f"${math}$", "" if unit == "-" else unit
    return path, ""


def params_study(optima: pd.DataFrame, cells: pd.DataFrame):
    """Deadlock (red) and livelock (blue) share per candidate value, one panel per parameter.

    optima: `pj_studies.studies.pick_optima` (one row per parameter and value, the baseline's included);
    cells: the per-cell table, for the tuned set's panel (baseline beside tuned).
    """
    parameters = list(dict.fromkeys(optima["parameter"]))
    tuned = cells[cells["parameter"].isin(["baseline", "tuned"])]
    panels = parameters + (["tuned"] if (cells["parameter"] == "tuned").any() else [])
    columns = min(5, max(1, len(panels)))
    rows = -(-len(panels) // columns)
    fig = _figure(2.5 * columns, 2.4 * rows + 0.8)
    axes = fig.subplots(rows, columns, sharey=True, squeeze=False).ravel()
    shares = (optima["failures"] / optima["runs"].where(optima["runs"] > 0)).fillna(0)
    _, highs = wilson_interval(optima["failures"], optima["runs"])
    top = 100 * max(float(np.nanmax(highs, initial=0.0)), float(shares.max()),
                    float((tuned["deadlock"] + tuned["livelock"]).max() if len(tuned) else 0), 0.01)
    base = optima[optima["value"] == optima["baseline_value"]].iloc[0]
    baseline_share = base["failures"] / base["runs"] if base["runs"] else np.nan
    for ax, parameter in zip(axes, panels, strict=False):
        if parameter == "tuned":
            group = tuned.set_index("parameter").loc[["baseline", "tuned"]]
            labels, selected = ["baseline", "tuned"], np.array([False, True])
            dead, live = 100 * group["deadlock"].to_numpy(), 100 * group["livelock"].to_numpy()
        else:
            group = optima[optima["parameter"] == parameter].sort_values("value")
            runs = group["runs"].where(group["runs"] > 0).to_numpy(dtype=float)
            dead, live = 100 * group["deadlocks"] / runs, 100 * group["livelocks"] / runs
            dead, live = np.nan_to_num(dead.to_numpy()), np.nan_to_num(live.to_numpy())
            symbol, unit = parameter_label(parameter)
            labels = [f"{v:g}" + (f" {unit}" if unit else "") + (" (b)" if v == b else "")
                      for v, b in zip(group["value"], group["baseline_value"], strict=True)]
            selected = group["selected"].to_numpy(dtype=bool)
        x = np.arange(len(labels))
        edge = ["black" if s else "none" for s in selected]
        ax.bar(x, dead, 0.7, color=COLORS["deadlock"], edgecolor=edge, linewidth=1.8)
        ax.bar(x, live, 0.7, bottom=dead, color=COLORS["livelock"], edgecolor=edge, linewidth=1.8)
        if parameter != "tuned":  # the failure share's 95 % Wilson interval, and the baseline's share
            low, high = wilson_interval(group["failures"], group["runs"])
            ran = group["runs"].to_numpy() > 0
            total = (dead + live)[ran]
            ax.errorbar(x[ran], total, yerr=np.clip([total - 100 * low[ran], 100 * high[ran] - total], 0, None),
                        fmt="none", ecolor="0.3", elinewidth=0.8, capsize=2)
            ax.axhline(100 * baseline_share, color="0.4", linestyle="--", linewidth=0.8, zorder=0)
        ax.set_xticks(x, labels, fontsize=7, rotation=30 if len(x) > 4 else 0)
        title = "final set" if parameter == "tuned" else f"{symbol}" + (f" [{unit}]" if unit else "")
        ax.set_title(title, fontsize=10)
        ax.set_ylim(0, min(100.0, top * 1.08))
    for ax in axes[len(panels):]:
        ax.set_visible(False)
    for ax in axes[::columns]:
        ax.set_ylabel("failed runs [%]")
    fig.legend(handles=[_patch(COLORS["deadlock"], "deadlock"), _patch(COLORS["livelock"], "livelock"),
                        _patch("white", "outlined: selected, (b): baseline value; whiskers: 95 % Wilson "
                                        "interval; dashed: the baseline")],
               loc="outside lower center", ncols=3, frameon=False)
    fig.suptitle("Parameter study: failed runs per value (one parameter at a time)", fontsize=10)
    return fig


def draw_study(study: str, cells: pd.DataFrame, havs: pd.DataFrame, out: Path, optima=None) -> list[Path]:
    """Draw and save the figures of one study; return the PNG paths."""
    out = Path(out)
    figures = {}
    if study in ("swarm", "avoid-jack"):
        figures["outcomes.png"] = outcomes(cells)
        figures["failures.png"] = failures(cells)
        figures["path_deviation.png"] = path_deviation(cells, havs)
        figures["avg_speed.png"] = avg_speed(cells, havs)
    if study == "avoid-jack":
        figures["completion.png"] = completion(avoid_jack_comparison(cells))
    if study == "params" and optima is not None:
        figures["params.png"] = params_study(optima, cells)
    paths = []
    for name, fig in figures.items():
        path = out / name
        fig.savefig(path)
        paths.append(path)
    return paths
