"""Verdicts that hold beyond the shipped scenes: the chaos ceiling's perturbation, paired differences with
Newcombe's interval, the equivalence verdict, the transfer and agreement tables of a validation report."""

import math

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq
import pytest

from pj_app import find_scenario
from pj_core.params import load_preset
from pj_core.run import RunParams
from pj_core.scenario import perturb_start
from pj_mujoco.harness import simulators
from pj_mujoco.params import PhysicsParams
from pj_studies import verdicts
from pj_studies.stats import equivalence, paired_difference


def _pairs(both, only_x, only_y, neither):
    x = np.array([1] * both + [1] * only_x + [0] * only_y + [0] * neither, bool)
    y = np.array([1] * both + [0] * only_x + [1] * only_y + [0] * neither, bool)
    return x, y


def test_a_start_moved_by_zero_gives_the_same_run_bit_for_bit_in_every_simulator():
    scenario = find_scenario("crossing-two")
    moved = perturb_start(scenario, 0.0, np.random.default_rng([7, 1]))
    assert moved.havs[0].start == scenario.havs[0].start
    for name in simulators.NAMES:
        runs = [simulators.build(name, s, load_preset("baggage-tractor"), RunParams(max_steps=120),
                                 PhysicsParams()).run() for s in (scenario, moved)]
        for column, values in runs[0].trace.items():
            np.testing.assert_array_equal(values, runs[1].trace[column], err_msg=f"{name} {column}")


def test_a_start_moves_by_the_distance_in_a_seeded_direction_and_nothing_else_changes():
    scenario = find_scenario("crossing-two")
    a = perturb_start(scenario, 0.01, np.random.default_rng([7, 1]))
    b = perturb_start(scenario, 0.01, np.random.default_rng([7, 1]))
    (x0, y0, h0), (x1, y1, h1) = scenario.havs[0].start, a.havs[0].start
    assert math.hypot(x1 - x0, y1 - y0) == pytest.approx(0.01, abs=1e-12) and h1 == h0
    assert a == b and a.havs[1:] == scenario.havs[1:] and a.havs[0].goals == scenario.havs[0].goals
    with pytest.raises(ValueError, match="distance must be a finite number >= 0 m"):
        perturb_start(scenario, -1.0, np.random.default_rng(0))


def test_newcombes_paired_interval_matches_the_published_example():
    """Fagerland, Lydersen & Laake (2014), the airway hyper-responsiveness data (1, 1, 7, 12): the Newcombe
    hybrid score interval of the paired difference is [-0.502, -0.036]."""
    d, low, high = paired_difference(*_pairs(1, 1, 7, 12))
    assert d == pytest.approx(-6 / 21) and low == pytest.approx(-0.502, abs=5e-4)
    assert high == pytest.approx(-0.036, abs=5e-4)


def test_equal_indicators_have_a_zero_difference_inside_their_interval():
    x, _ = _pairs(40, 0, 0, 60)
    d, low, high = paired_difference(x, x)
    assert d == 0 and low < 0 < high


@pytest.mark.parametrize("table, verdict", [
    ((300, 4, 5, 691), "equivalent"),      # 1,000 runs, 1 discordant in 1,000 more on one side: inside ±5
    ((100, 40, 2, 58), "different"),       # 200 runs, +19 points
    ((10, 2, 1, 7), "undecided"),          # 20 runs: too few to tell
])
def test_the_equivalence_verdict_on_hand_made_tables(table, verdict):
    result = equivalence(*_pairs(*table), margin=0.05)
    assert result.verdict == verdict
    assert result.low <= result.low90 <= result.difference <= result.high90 <= result.high
    if verdict == "undecided":
        assert result.runs_to_decide is not None and result.runs_to_decide > sum(table)
    else:
        assert result.runs_to_decide is None


def test_a_margin_outside_zero_and_one_is_refused():
    with pytest.raises(ValueError, match="margin must be a share in"):
        equivalence(*_pairs(1, 1, 1, 1), margin=5)


def _runs(rows):
    """A hand-made validation table: (preset, n_havs, outcome_twin, outcome_actuated, outcome_physics, ceiling)."""
    records = []
    for preset, n, twin, actuated, physics, ceiling in rows:
        record = {"preset": preset, "n_havs": n, "outcome": physics, "outcome_twin": twin,
                  "outcome_actuated": actuated, "outcome_physics": physics,
                  "twin_physics_outcome_agree": twin == physics, "actuated_physics_outcome_agree": actuated == physics,
                  "physics_perturbed_outcome_agree": ceiling, "twin_perturbed_outcome_agree": True,
                  "actuated_perturbed_outcome_agree": True}
        for sim in ("twin", "actuated", "physics"):
            for event in ("jackknife", "footprint", "chain"):
                record[f"{sim}_{event}_events"] = 0
        records.append(record)
    return pd.DataFrame(records)


def test_the_transfer_table_pairs_the_twins_with_physics_run_by_run():
    rows = [("p", 1, "success", "success", "success", True)] * 380
    rows += [("p", 1, "deadlock", "success", "deadlock", True)] * 20
    rows += [("p", 1, "success", "deadlock", "deadlock", False)] * 100
    table = verdicts.transfer_table(_runs(rows))
    success = table[table["share"] == "success"].iloc[0]
    assert success["runs"] == 500 and success["physics_share"] == pytest.approx(380 / 500)
    assert success["twin_minus_physics"] == pytest.approx(100 / 500) and success["twin_verdict"] == "differs"
    assert success["actuated_minus_physics"] == pytest.approx(20 / 500)


def test_the_agreement_table_reads_each_twin_against_the_ceiling():
    rows = [("p", 2, "success", "success", "success", True)] * 400
    rows += [("p", 2, "success", "deadlock", "deadlock", False)] * 100
    table = verdicts.agreement_table(_runs(rows))
    row = table.iloc[0]
    assert row["physics_perturbed_agree_share"] == pytest.approx(0.8)
    assert row["actuated_physics_agree_share"] == pytest.approx(1.0)
    assert row["twin_physics_agree_share"] == pytest.approx(0.8)
    assert row["twin_ceiling_verdict"] == "as predictive as physics itself"  # the same 400 runs agree
    assert row["actuated_ceiling_verdict"] == "above the ceiling"


def test_a_validation_part_written_before_the_ceiling_still_loads_with_its_columns_null(tmp_path):
    from pj_studies.store import StudyStore
    from pj_studies.validation import ADDED_COLUMNS, SCHEMA

    old = pa.schema([field for field in SCHEMA if field.name not in ADDED_COLUMNS])
    row = {name: None for name in old.names} | {"run_id": "validate/n1/seed00000", "outcome": "success"}
    path = tmp_path / "runs" / "n1" / "seed00000.parquet"
    path.parent.mkdir(parents=True)
    pq.write_table(pa.Table.from_pylist([row], schema=old), path)
    store = StudyStore(tmp_path, SCHEMA, ("success",), ADDED_COLUMNS)
    assert store.check_part(path, "validate/n1/seed00000") is None
    assert StudyStore(tmp_path, SCHEMA, ("success",)).check_part(path, "validate/n1/seed00000") is not None
