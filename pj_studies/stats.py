"""The statistics of a study's tables: binomial intervals, cluster-adjusted HAV shares, paired tests.

    wilson_interval           95 % Wilson score interval of a share k / n
    clustered_share_interval  a HAV-level share with runs as clusters (Kish effective sample size)
    paired_outcomes           two parameter sets on the same scenarios: fixed, broke, exact McNemar p
    paired_difference         the difference of two shares measured on the same runs, with Newcombe's interval
    equivalence               a paired difference against a margin: equivalent, different or undecided (TOST)
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    import pandas as pd

Z95 = 1.959963984540054
"""z for a two-sided 95 % interval."""

Z90 = 1.6448536269514722
"""z for a two-sided 90 % interval: the two one-sided 5 % tests of an equivalence (TOST)."""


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


def mcnemar_p(fixed: int, broke: int) -> float:
    """Two-sided exact McNemar p-value for `fixed` against `broke` discordant pairs (1.0 with none)."""
    from scipy.stats import binomtest

    return float(binomtest(fixed, fixed + broke).pvalue) if fixed + broke else 1.0


def paired_outcomes(reference: pd.Series, other: pd.Series) -> dict[str, float]:
    """Compare two Series seed -> outcome on their common seeds: runs, both successes, fixed, broke, p."""
    common = reference.index.intersection(other.index)
    ref_ok, other_ok = reference[common] == "success", other[common] == "success"
    fixed, broke = int((~ref_ok & other_ok).sum()), int((ref_ok & ~other_ok).sum())
    return {"paired_runs": len(common), "reference_success": int(ref_ok.sum()), "success": int(other_ok.sum()),
            "fixed": fixed, "broke": broke, "p_paired": mcnemar_p(fixed, broke)}


def paired_difference(x, y, z: float = Z95) -> tuple[float, float, float]:
    """(d, low, high): the difference d = p_x − p_y of two shares measured on the same n runs (x, y: (n,) bools, one
    pair per run), with Newcombe's hybrid score interval for paired data (method 10 of Newcombe, Stat. Med. 17,
    1998): Wilson intervals of the two marginals combined with the correlation φ of the pairs. (nan, nan, nan)
    for n = 0."""
    x, y = np.asarray(x, dtype=bool), np.asarray(y, dtype=bool)
    n = len(x)
    if n == 0:
        return math.nan, math.nan, math.nan
    both, only_x, only_y = int(np.sum(x & y)), int(np.sum(x & ~y)), int(np.sum(~x & y))
    neither = n - both - only_x - only_y
    p_x, p_y = (both + only_x) / n, (both + only_y) / n
    (l_x, u_x), (l_y, u_y) = (tuple(float(v) for v in wilson_interval(k, n, z)) for k in (both + only_x,
                                                                                           both + only_y))
    margins = (both + only_x) * (only_y + neither) * (both + only_y) * (only_x + neither)
    phi = (both * neither - only_x * only_y) / math.sqrt(margins) if margins > 0 else 0.0
    d = p_x - p_y
    below = math.sqrt(max(0.0, (p_x - l_x) ** 2 - 2 * phi * (p_x - l_x) * (u_y - p_y) + (u_y - p_y) ** 2))
    above = math.sqrt(max(0.0, (u_x - p_x) ** 2 - 2 * phi * (u_x - p_x) * (p_y - l_y) + (p_y - l_y) ** 2))
    return d, max(-1.0, d - below), min(1.0, d + above)


@dataclass(frozen=True)
class Equivalence:
    """A paired difference d of two shares judged against a margin Δ (two one-sided tests at 5 % each).

    difference, low, high    d and its 95 % interval;  low90, high90  its 90 % interval
    verdict                  "equivalent" (the 90 % interval lies inside ±Δ: |d| < Δ at 5 %), "different" (the 95 %
                             interval leaves out 0 and not equivalent), or "undecided"
    runs_to_decide           for an undecided verdict, about how many runs would decide it if d stayed where it
                             is (the interval shrinks as 1/√n): None where no number of runs would (d = ±Δ)
    """

    difference: float
    low: float
    high: float
    low90: float
    high90: float
    margin: float
    verdict: str
    runs_to_decide: int | None


def equivalence(x, y, margin: float) -> Equivalence:
    """The paired difference p_x − p_y of two shares on the same runs (x, y: (n,) bools) against the margin Δ
    [share, e.g. 0.05]: `Equivalence`."""
    if not 0 < margin < 1:
        raise ValueError(f"equivalence margin must be a share in (0, 1), e.g. 0.05; got {margin!r}")
    d, low, high = paired_difference(x, y, Z95)
    _, low90, high90 = paired_difference(x, y, Z90)
    n = len(np.asarray(x))
    if not math.isfinite(d):
        return Equivalence(d, low, high, low90, high90, margin, "undecided", None)
    if -margin < low90 and high90 < margin:
        return Equivalence(d, low, high, low90, high90, margin, "equivalent", None)
    if low > 0 or high < 0:
        return Equivalence(d, low, high, low90, high90, margin, "different", None)
    # Undecided: the runs at which, with d unchanged, either test would pass (the half-widths scale as 1/√n).
    candidates = []
    half90 = max(high90 - d, d - low90)
    if abs(d) < margin and half90 > 0:
        candidates.append(n * (half90 / (margin - abs(d))) ** 2)
    half95 = high - d if d < 0 else d - low
    if d != 0 and half95 > 0:
        candidates.append(n * (half95 / abs(d)) ** 2)
    return Equivalence(d, low, high, low90, high90, margin, "undecided",
                       int(math.ceil(min(candidates))) if candidates else None)
