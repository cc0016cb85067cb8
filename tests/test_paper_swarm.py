"""The paper's section 5.5 statements against a swarm study (pj_studies.paper_swarm)."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from pj_studies.paper_swarm import page_p, swarm_claims, trend_p

SIZES, DENSITIES = (2, 3, 5, 7, 10, 20), (0.05, 0.10, 0.15, 0.20, 0.25)


def test_page_p_sees_the_claimed_order_and_not_its_reverse():
    rng = np.random.default_rng(3)
    rising = np.arange(5)[None, :] + rng.normal(0, 0.3, (4, 5))
    assert page_p(rising) < 0.01
    assert page_p(rising, increasing=False) > 0.99
    assert page_p(np.tile(np.arange(5.0), (3, 1))[:, ::-1]) == pytest.approx(1.0)  # a strict decrease
    assert math.isnan(page_p(rising[:1]))  # one block
    assert math.isnan(page_p(rising[:, :2]))  # two treatments
    assert math.isnan(page_p(rising[0]))  # not a table


def test_trend_p_is_the_cochran_armitage_test():
    """Unstratified, z² = (N − 1) r² (r: Pearson's correlation of score and event over the N trials)."""
    scores, events, trials = np.array([0.0, 1.0, 2.0]), np.array([2, 5, 8]), np.array([10, 12, 11])
    x = np.repeat(scores, trials)
    y = np.concatenate([np.r_[np.ones(k), np.zeros(n - k)] for k, n in zip(events, trials, strict=True)])
    r = np.corrcoef(x, y)[0, 1]
    from scipy.stats import norm

    assert trend_p([(scores, events, trials)]) == pytest.approx(norm.sf(math.sqrt(len(x) - 1) * r), rel=1e-12)
    assert trend_p([(-scores, events, trials)]) == pytest.approx(1 - norm.sf(math.sqrt(len(x) - 1) * r), rel=1e-12)
    assert math.isnan(trend_p([(scores[:1], events[:1], trials[:1])]))


def test_trend_p_stratifies_a_confounder_away():
    """Two strata, each flat, one with high scores and many events: pooled they fake a trend, stratified not."""
    low = (np.array([0.0, 1.0]), np.array([1, 1]), np.array([10, 10]))
    high = (np.array([2.0, 3.0]), np.array([9, 9]), np.array([10, 10]))
    pooled = tuple(np.concatenate(parts) for parts in zip(low, high, strict=True))
    assert trend_p([pooled]) < 1e-4
    assert trend_p([low, high]) == pytest.approx(0.5)


def _cells(deadlock, livelock, path_deviation, avg_speed, stranded=0.3, runs=100):
    rows = []
    for i, n in enumerate(SIZES):
        for j, rho in enumerate(DENSITIES):
            d, ll = deadlock(i, j), livelock(i, j)
            rows.append({
                "n_havs": n, "density": rho, "runs": runs, "success": 1 - d - ll, "deadlock": d, "livelock": ll,
                "stranded_in_deadlocked": stranded, "stranded_in_livelocked": stranded,
                "stranded_in_deadlocked_lo": stranded - 0.05, "stranded_in_deadlocked_hi": stranded + 0.05,
                "stranded_in_livelocked_lo": stranded - 0.05, "stranded_in_livelocked_hi": stranded + 0.05,
                "affected_in_deadlocked": 1.0, "affected_in_livelocked": 1.0,
                "hav_stranded_deadlock": d * stranded, "hav_stranded_livelock": ll * stranded,
                "path_deviation": path_deviation(i, j), "avg_speed": avg_speed(i, j),
                "jackknife_run_count": 0, "collision_run_count": 0, "chain_collision_run_count": 0,
            })
    return pd.DataFrame(rows)


def _runs(cells: pd.DataFrame, late: int = 0) -> pd.DataFrame:
    """Runs matching the cells' shares; `late` of the successes per cell end after step 10,000."""
    rows = []
    for cell in cells.itertuples():
        counts = {o: int(round(getattr(cell, o) * cell.runs)) for o in ("success", "deadlock", "livelock")}
        for outcome, count in counts.items():
            for k in range(count):
                steps = 20_000 if outcome == "livelock" else 12_000 if (outcome == "success" and k < late) else 900
                rows.append({"n_havs": cell.n_havs, "density": cell.density, "outcome": outcome, "steps": steps})
    return pd.DataFrame(rows)


def _havs(deviations, hardest_speeds) -> pd.DataFrame:
    """HAV rows: `deviations` at N_H = 2, ρ = 5 % driving at 4 m/s, and the hardest cell's speeds."""
    easy = pd.DataFrame({"run_id": "easy", "n_havs": 2, "density": 0.05, "path_deviation": deviations,
                         "avg_speed": 4.0})
    hard = pd.DataFrame({"run_id": [f"hard{k % 20}" for k in range(len(hardest_speeds))], "n_havs": 20,
                         "density": 0.25, "path_deviation": 1.0, "avg_speed": hardest_speeds})
    return pd.concat([easy, hard], ignore_index=True)


def _verdicts(claims: pd.DataFrame) -> dict[str, str]:
    return dict(zip(claims["key"], claims["verdict"], strict=True))


def test_a_study_like_the_paper_holds_every_statement():
    cells = _cells(deadlock=lambda i, j: 0.03 + 0.04 * i + 0.03 * j, livelock=lambda i, j: 0.02 + 0.035 * i + 0.03 * j,
                   path_deviation=lambda i, j: 3.0 - 0.3 * i + 0.5 * j, avg_speed=lambda i, j: 3.8 - 0.1 * i - 0.2 * j,
                   stranded=0.29)
    # beyond the zero-success threshold: make the N_H = 10 and 20 cells of every density fail, more by livelock
    for n, live in ((10, 0.45), (20, 0.7)):
        rows = cells["n_havs"] == n
        cells.loc[rows, "livelock"], cells.loc[rows, "deadlock"], cells.loc[rows, "success"] = live, 1 - live, 0.0
    for outcome in ("deadlock", "livelock"):
        cells[f"hav_stranded_{outcome}"] = cells[outcome] * cells[f"stranded_in_{outcome}ed"]
    runs = _runs(cells, late=1)
    havs = _havs([1.0, 1.2, 300.0], hardest_speeds=[0.5, 0.8, 1.2, 3.9] * 10)
    verdicts = _verdicts(swarm_claims(cells, runs, havs, max_steps=20_000))
    assert {k: v for k, v in verdicts.items() if v != "holds"} == {}


def test_the_opposite_study_does_not_hold_them():
    cells = _cells(deadlock=lambda i, j: 0.4 - 0.08 * i - 0.06 * j, livelock=lambda i, j: 0.4 - 0.07 * i - 0.05 * j,
                   path_deviation=lambda i, j: 0.9 + 0.3 * i - 0.01 * j, avg_speed=lambda i, j: 3.0 + 0.1 * i + 0.2 * j,
                   stranded=0.45)
    cells.loc[0, "collision_run_count"] = 1
    runs = _runs(cells, late=20)
    havs = _havs([1.0, 2.0], hardest_speeds=[3.5, 3.8, 3.9, 1.0] * 10)
    verdicts = _verdicts(swarm_claims(cells, runs, havs, max_steps=20_000))
    for key in ("deadlock_over_n_havs", "deadlock_over_density", "livelock_over_n_havs", "livelock_over_density",
                "cap_livelocks", "hav_level_over_n_havs", "hardest_cell_deadlock", "hardest_cell_livelock",
                "path_deviation_over_n_havs", "path_deviation_over_density", "deviation_floor", "deviation_tail",
                "avg_speed_over_n_havs", "avg_speed_over_density", "slow_hardest_cell", "safety"):
        assert verdicts[key] == "does not hold", key
    assert verdicts["shift_to_livelock"] == "undecided"  # every cell has successes


def test_a_study_that_cannot_say_is_undecided():
    cells = _cells(deadlock=lambda i, j: 0.1, livelock=lambda i, j: 0.1, path_deviation=lambda i, j: 2.0,
                   avg_speed=lambda i, j: 3.0)
    cells = cells[cells["n_havs"] < 20]  # no N_H = 20 row: the paper's hardest cell is missing
    claims = swarm_claims(cells, _runs(cells), _havs([1.5], hardest_speeds=[]), max_steps=10_000)
    verdicts = _verdicts(claims)
    assert verdicts["hardest_cell_deadlock"] == verdicts["hardest_cell_livelock"] == "undecided"
    assert verdicts["slow_hardest_cell"] == "undecided"
    assert verdicts["cap_livelocks"] == "undecided"  # a 10,000-step cap cannot show what 20,000 changes
    assert verdicts["deadlock_over_n_havs"] == "not shown"  # flat cells: no trend either way
    assert "N_H = 10" in claims.set_index("key").loc["hardest_cell_deadlock", "measured"]
