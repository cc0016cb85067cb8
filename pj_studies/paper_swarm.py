"""The paper's section 5.5 (swarm performance), statement by statement, against a swarm study.

The statements of the paper's results text that a study can check become the rows of `swarm_claims`: what
the paper says, what this study measured, and a verdict:

    holds           the study shows it (a trend at one-sided p < 0.05; a number inside this study's 95 % interval)
    does not hold   the study shows otherwise (the opposite trend at p < 0.05; a number outside the interval)
    not shown       no significant trend either way
    undecided       the study cannot say (too few cells, runs or steps; the paper's cell is not in the grid)

Trends ("increases with N_H and ρ") are judged with Page's L test (`scipy.stats.page_trend_test`) on the
cell values: for a trend over N_H the blocks are the densities and the treatments the sizes in increasing
order, and the other way round for ρ. The test ranks the cells within each block, so it weighs the order
of the cells, not their sampling error; tied cells (several at 0 %) get average ranks, which makes its p
conservative. The one trend over runs rather than cells (failures shifting from dead- to livelock beyond
the zero-success threshold) uses the Cochran–Armitage trend test stratified by density (`trend_p`).

HAV-level shares use the *stranded* reading (`tables.cell_table`: not standing at the current goal when the
run ends): under the strict one (did not reach every goal) every HAV of a failed run is affected whenever the
run stops before the second hand-out, so it equals the run-level share and could not rise "more gradually".
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pandas as pd
from scipy.stats import norm, page_trend_test

from pj_studies.stats import clustered_share_interval, wilson_interval
from pj_studies.tables import SAFETY_STEMS

SIGNIFICANCE = 0.05
"""One-sided level of the trend tests."""

PAPER_HARDEST_CELL = {"n_havs": 20, "density": 0.25, "stranded_in_deadlocked": 0.27, "stranded_in_livelocked": 0.31}
"""Paper 5.5: "in the most challenging configuration, on average 73 % / 69 % of the HAVs still reach their goals"."""

PAPER_CAP_LIVELOCK = {"short_cap": 10_000, "max_decrease": 0.037, "from": 0.547, "to": 0.509}
"""Paper 5.5: raising the cap from 10,000 to 20,000 steps lowered livelocks by at most 3.7 % (54.7 → 50.9 %)."""

PAPER_MAX_DEVIATION = 500.0
"""Paper 5.5: the KDEs' second peak of path deviation goes "up to 500×"."""


@dataclass(frozen=True)
class Claim:
    """One statement of the paper and this study's answer to it."""

    key: str
    paper: str
    measured: str
    verdict: str


def page_p(table: np.ndarray, increasing: bool = True) -> float:
    """One-sided p of Page's L test that the columns of `table` (blocks × ordered treatments) increase
    (decrease with `increasing=False`); nan with fewer than 2 complete blocks or 3 treatments."""
    table = np.asarray(table, dtype=float)
    if table.ndim != 2:
        return math.nan
    table = table[np.isfinite(table).all(axis=1)]
    if table.shape[0] < 2 or table.shape[1] < 3:
        return math.nan
    return float(page_trend_test(table if increasing else table[:, ::-1]).pvalue)


def trend_p(strata: list[tuple[np.ndarray, np.ndarray, np.ndarray]]) -> float:
    """One-sided p that a share rises with a score: the Cochran–Armitage test stratified over `strata`.

    Each stratum is (scores x_i, events k_i, trials n_i) of its groups; per stratum T = Σ x_i (k_i − n_i p̄) and
    its hypergeometric variance Var T = N / (N − 1) · p̄ (1 − p̄) (Σ n_i x_i² − (Σ n_i x_i)² / N), summed over
    strata, z = ΣT / √ΣVar (Mantel's extension).
    nan where no stratum has variance (one group, or every group all-events or none).
    """
    statistic = variance = 0.0
    for scores, events, trials in strata:
        x, k, n = (np.asarray(a, dtype=float) for a in (scores, events, trials))
        total = n.sum()
        if total < 2:
            continue
        p = k.sum() / total
        statistic += float((x * (k - n * p)).sum())
        variance += float(total / (total - 1) * p * (1 - p) * ((n * x**2).sum() - (n * x).sum() ** 2 / total))
    if not variance > 0:
        return math.nan
    return float(norm.sf(statistic / math.sqrt(variance)))


def swarm_claims(cells: pd.DataFrame, runs: pd.DataFrame, havs: pd.DataFrame, max_steps: int) -> pd.DataFrame:
    """The paper's section 5.5 statements against a swarm study's cells, runs and HAVs (`pj_studies.tables`)."""
    failures = "Both failure types increase with N_H and rho"
    claims = [
        *(_trend(cells, outcome, along, True, f"{failures}: {outcome}s over {_SYMBOL[along]}")
          for outcome in ("deadlock", "livelock") for along in ("n_havs", "density")),
        _shift_to_livelock(cells, runs),
        _cap_livelocks(runs, max_steps),
        *(_hav_level(cells, along) for along in ("n_havs", "density")),
        *_hardest_cell(cells),
        _trend(cells, "path_deviation", "n_havs", False, "Mean path deviation decreases with increasing swarm size"),
        _trend(cells, "path_deviation", "density", True,
               "Mean path deviation decreases with decreasing collision density"),
        _deviation_floor(cells),
        _deviation_tail(havs),
        _trend(cells, "avg_speed", "n_havs", False, "Mean average speed decreases with increasing swarm size"),
        _trend(cells, "avg_speed", "density", False, "Mean average speed decreases with increasing collision density"),
        _slow_hardest_cell(havs),
        _safety(cells),
    ]
    return pd.DataFrame([claim.__dict__ for claim in claims])


def format_claims(claims: pd.DataFrame) -> str:
    """The claims as text, one block per statement."""
    return "\n".join(f"  [{row.verdict}] {row.paper}\n      here: {row.measured}" for row in claims.itertuples())


# --- the statements --------------------------------------------------------------------------------

_SYMBOL = {"n_havs": "N_H", "density": "rho"}


def _trend_verdict(p_claimed: float, p_opposite: float) -> str:
    """holds (the claimed direction at p < 0.05), does not hold (the opposite at p < 0.05), else not shown."""
    if p_claimed < SIGNIFICANCE:
        return "holds"
    return "does not hold" if p_opposite < SIGNIFICANCE else "not shown"


def _grid(cells: pd.DataFrame, column: str, along: str) -> pd.DataFrame:
    """Cell values of `column` as blocks × treatments, the treatments being the values of `along`, sorted."""
    blocks = "density" if along == "n_havs" else "n_havs"
    return cells.pivot_table(index=blocks, columns=along, values=column, aggfunc="first").sort_index(axis=1)


def _label(along: str, value) -> str:
    return f"{int(value)}" if along == "n_havs" else f"{100 * value:g} %"


def _means(grid: pd.DataFrame, along: str, percent: bool) -> str:
    means = grid.mean(axis=0)
    return ", ".join(f"{_label(along, k)}: " + (f"{100 * v:.1f} %" if percent else f"{v:.2f}")
                     for k, v in means.items())


def _trend(cells, column, along, increasing, paper) -> Claim:
    grid = _grid(cells, column, along).dropna()  # Page's test needs complete blocks
    symbol = _SYMBOL[along]
    p_claimed, p_opposite = page_p(grid.to_numpy(), increasing), page_p(grid.to_numpy(), not increasing)
    percent = column in ("deadlock", "livelock")
    measured = (f"mean over the blocks per {symbol}: {_means(grid, along, percent)}; Page's L test, "
                f"{'rising' if increasing else 'falling'}: p = {p_claimed:.2g} ({grid.shape[0]} blocks x "
                f"{grid.shape[1]} {symbol} values)")
    if not np.isfinite(p_claimed):
        return Claim(f"{column}_over_{along}", paper, f"fewer than 2 blocks or 3 {symbol} values", "undecided")
    verdict = _trend_verdict(p_claimed, p_opposite)
    if verdict == "does not hold":
        measured += f"; the opposite: p = {p_opposite:.2g}"
    return Claim(f"{column}_over_{along}", paper, measured, verdict)


def _shift_to_livelock(cells: pd.DataFrame, runs: pd.DataFrame) -> Claim:
    paper = ("Beyond the threshold where no runs succeed, further increases in N_H partially shift failures from "
             "dead- to livelock")
    strata, shown = [], []
    for density, row in cells[cells["success"] == 0].groupby("density"):
        row = row.sort_values("n_havs")
        if len(row) < 2:
            continue
        failed = runs[(runs["density"] == density) & runs["n_havs"].isin(row["n_havs"])
                      & runs["outcome"].isin(["deadlock", "livelock"])]
        by_size = failed.groupby("n_havs")["outcome"]
        events, trials = by_size.apply(lambda o: int((o == "livelock").sum())), by_size.size()
        strata.append((np.log(trials.index.to_numpy(dtype=float)), events.to_numpy(), trials.to_numpy()))
        shown.append(f"rho {100 * density:g} %: " + ", ".join(
            f"{n}: {100 * k / t:.0f} %" for n, k, t in zip(trials.index, events, trials, strict=True)))
    if not strata:
        return Claim("shift_to_livelock", paper, "no density has two or more sizes without a success", "undecided")
    p_up, p_down = trend_p(strata), trend_p([(-x, k, n) for x, k, n in strata])
    measured = ("livelocks among the failed runs of the zero-success cells, per N_H: " + "; ".join(shown)
                + f"; Cochran-Armitage over log N_H, stratified by rho: p = {p_up:.2g}")
    if not np.isfinite(p_up):
        return Claim("shift_to_livelock", paper, measured, "undecided")
    return Claim("shift_to_livelock", paper, measured, _trend_verdict(p_up, p_down))


def _cap_livelocks(runs: pd.DataFrame, max_steps: int) -> Claim:
    short = PAPER_CAP_LIVELOCK["short_cap"]
    paper = (f"Raising the step cap from {short:,} to 20,000 lowered the livelocks by at most "
             f"{100 * PAPER_CAP_LIVELOCK['max_decrease']:.1f} points ({100 * PAPER_CAP_LIVELOCK['from']:.1f} to "
             f"{100 * PAPER_CAP_LIVELOCK['to']:.1f} %), mostly by 1-2 points (verdict: does not hold where the "
             "largest decrease's interval lies above 3.7 points)")
    if max_steps <= short:
        return Claim("cap_livelocks", paper, f"the study's cap is {max_steps:,} steps", "undecided")
    finished = runs[runs["outcome"] != "error"]
    if finished.empty:
        return Claim("cap_livelocks", paper, "no finished run", "undecided")
    # A run still going at the short cap would have been a livelock there: it ended (success or deadlock) later.
    rescued = (finished["outcome"] != "livelock") & (finished["steps"] > short)
    per_cell = finished.assign(rescued=rescued, livelock=finished["outcome"] == "livelock").groupby(
        ["n_havs", "density"]).agg(runs=("rescued", "size"), rescued=("rescued", "sum"), livelock=("livelock", "mean"))
    per_cell["decrease"] = per_cell["rescued"] / per_cell["runs"]
    worst = per_cell["decrease"].idxmax()
    top = per_cell.loc[worst]
    low, high = wilson_interval(top["rescued"], top["runs"])
    measured = (f"largest decrease {100 * top['decrease']:.1f} points [{100 * low:.1f}, {100 * high:.1f}] at N_H = "
                f"{worst[0]}, rho = {100 * worst[1]:g} % ({100 * (top['livelock'] + top['decrease']):.1f} to "
                f"{100 * top['livelock']:.1f} %); median over the {len(per_cell)} cells "
                f"{100 * per_cell['decrease'].median():.1f} points (a maximum over cells of "
                f"{int(per_cell['runs'].median())} runs is biased upward against the paper's 500)")
    above = low > PAPER_CAP_LIVELOCK["max_decrease"]  # "at most 3.7 points": one-sided
    return Claim("cap_livelocks", paper, measured, "does not hold" if above else "holds")


def _hav_level(cells: pd.DataFrame, along: str) -> Claim:
    symbol = _SYMBOL[along]
    paper = (f"The HAV-level affect rates also rise with N_H and rho, but more gradually than the run-level "
             f"rates (over {symbol})")
    cells = cells.assign(hav_failed=cells["hav_stranded_deadlock"] + cells["hav_stranded_livelock"],
                         failed=cells["deadlock"] + cells["livelock"])
    hav, run = _grid(cells, "hav_failed", along).dropna(), _grid(cells, "failed", along).dropna()
    if hav.empty or run.empty:
        return Claim(f"hav_level_over_{along}", paper, "no complete block", "undecided")
    p, p_opposite = page_p(hav.to_numpy()), page_p(hav.to_numpy(), increasing=False)
    rise_hav = float(hav.mean(axis=0).iloc[-1] - hav.mean(axis=0).iloc[0])
    rise_run = float(run.mean(axis=0).iloc[-1] - run.mean(axis=0).iloc[0])
    measured = (f"HAVs stranded in failed runs, mean per {symbol}: {_means(hav, along, True)} (Page p = {p:.2g}), "
                f"rising {100 * rise_hav:.1f} points from the first to the last {symbol}; failed runs rise "
                f"{100 * rise_run:.1f} points ({_means(run, along, True)})")
    if not np.isfinite(p):
        return Claim(f"hav_level_over_{along}", paper, measured, "undecided")
    # "more gradually" is judged on the point estimates of the rises
    verdict = "does not hold" if rise_hav >= rise_run else _trend_verdict(p, p_opposite)
    return Claim(f"hav_level_over_{along}", paper, measured, verdict)


def _hardest_cell(cells: pd.DataFrame) -> list[Claim]:
    n, density = PAPER_HARDEST_CELL["n_havs"], PAPER_HARDEST_CELL["density"]
    claims = []
    cell = cells[(cells["n_havs"] == n) & np.isclose(cells["density"], density)]
    for outcome in ("deadlock", "livelock"):
        paper_value = PAPER_HARDEST_CELL[f"stranded_in_{outcome}ed"]
        paper = (f"Hardest cell (N_H = {n}, rho = {100 * density:g} %): '73 % / 69 % of the HAVs still reach their "
                 f"goals', read as {100 - 100 * paper_value:.0f} % of the HAVs of {outcome}ed runs "
                 f"({100 * paper_value:.0f} % affected; the paper does not say which runs)")
        key = f"hardest_cell_{outcome}"
        if cell.empty and cells.empty:
            claims.append(Claim(key, paper, "no cells", "undecided"))
            continue
        if cell.empty:
            hardest = cells.sort_values(["n_havs", "density"]).iloc[-1]
            claims.append(Claim(key, paper, f"not in this grid (its hardest: N_H = {int(hardest['n_havs'])}, "
                                f"rho = {100 * hardest['density']:g} %)", "undecided"))
            continue
        row = cell.iloc[0]
        value, low, high = (row[f"stranded_in_{outcome}ed{s}"] for s in ("", "_lo", "_hi"))
        runs = int(round(row[outcome] * row["runs"]))
        if not np.isfinite(value):
            claims.append(Claim(key, paper, f"no {outcome}ed run in the cell", "undecided"))
            continue
        measured = (f"{100 * value:.1f} % [{100 * low:.1f}, {100 * high:.1f}] stranded over {runs} {outcome}ed runs "
                    f"(strict reading, did not reach every goal: {100 * row[f'affected_in_{outcome}ed']:.1f} %)")
        claims.append(Claim(key, paper, measured, "holds" if low <= paper_value <= high else "does not hold"))
    return claims


def _deviation_floor(cells: pd.DataFrame) -> Claim:
    paper = "No cell has a mean path deviation below 1"
    if not cells["path_deviation"].notna().any():
        return Claim("deviation_floor", paper, "no path deviation", "undecided")
    lowest = cells.loc[cells["path_deviation"].idxmin()]
    measured = (f"lowest cell mean {lowest['path_deviation']:.3f} (N_H = {int(lowest['n_havs'])}, "
                f"rho = {100 * lowest['density']:g} %)")
    return Claim("deviation_floor", paper, measured, "holds" if lowest["path_deviation"] >= 1 else "does not hold")


def _deviation_tail(havs: pd.DataFrame) -> Claim:
    paper = (f"The path deviation's second KDE peak goes up to {PAPER_MAX_DEVIATION:g}x "
             "(verdict: the same order of magnitude, within a factor sqrt(10); a maximum grows with the number "
             "of HAVs, and the paper's grid has five times as many runs per cell)")
    values = havs["path_deviation"].to_numpy(dtype=float)
    values = values[np.isfinite(values) & (values > 0)]
    if values.size == 0:
        return Claim("deviation_tail", paper, "no per-HAV path deviation", "undecided")
    top = float(values.max())
    measured = (f"largest per-HAV path deviation {top:.0f}x, 99.9th percentile {np.quantile(values, 0.999):.0f}x, "
                f"{int((values > 10).sum())} of {values.size:,} HAVs above 10x")
    same_order = abs(math.log10(top / PAPER_MAX_DEVIATION)) <= 0.5
    return Claim("deviation_tail", paper, measured, "holds" if same_order else "does not hold")


def _slow_hardest_cell(havs: pd.DataFrame) -> Claim:
    n, density = PAPER_HARDEST_CELL["n_havs"], PAPER_HARDEST_CELL["density"]
    paper = (f"At the largest N_H and highest rho the average-speed distribution concentrates at low speeds "
             f"(verdict: more than half of the HAVs of N_H = {n}, rho = {100 * density:g} % below half the "
             "study's top speed, its 95th percentile of per-HAV average speeds)")
    speeds = havs["avg_speed"].to_numpy(dtype=float) if "avg_speed" in havs else np.array([])
    if not np.isfinite(speeds).any():
        return Claim("slow_hardest_cell", paper, "no per-HAV average speed", "undecided")
    cell = havs[(havs["n_havs"] == n) & np.isclose(havs["density"], density)]
    if cell.empty:
        return Claim("slow_hardest_cell", paper, "the cell is not in this grid", "undecided")
    half = 0.5 * float(np.nanquantile(speeds, 0.95))
    per_run = cell.assign(slow=cell["avg_speed"] < half).groupby("run_id")["slow"].agg(["mean", "size"])
    share, low, high = clustered_share_interval(per_run["mean"], per_run["size"])
    measured = (f"{100 * share:.1f} % [{100 * low:.1f}, {100 * high:.1f}] of its {int(per_run['size'].sum()):,} "
                f"HAVs below {half:.2f} m/s (runs as clusters)")
    verdict = "holds" if low > 0.5 else "does not hold" if high < 0.5 else "undecided"
    return Claim("slow_hardest_cell", paper, measured, verdict)


def _safety(cells: pd.DataFrame) -> Claim:
    paper = "No jackknifing events or collisions were observed in the simulations"
    counts = {event: int(cells[f"{event}_run_count"].sum()) for event in SAFETY_STEMS}
    runs = int(cells["runs"].sum())
    measured = (f"runs with a jackknife {counts['jackknife']}, footprint overlap {counts['collision']}, chain "
                f"collision {counts['chain_collision']} of {runs:,}")
    return Claim("safety", paper, measured, "holds" if not any(counts.values()) else "does not hold")
