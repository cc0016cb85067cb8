"""The validation study: random baggage fleets in the ideal twin, the actuated twin and MuJoCo."""

from __future__ import annotations

import numpy as np
import pyarrow.parquet as pq
import pytest

from pj_app.cli import main
from pj_mujoco.harness.fleets import BAGGAGE_PRESETS, random_fleet_scenario
from pj_mujoco.model.vehicle_spec import kinematic_lengths, preset
from pj_studies import validation
from pj_studies.loading import load_study


def test_a_random_fleet_is_drawn_from_the_vehicle_presets_on_a_plane_and_repeats_bit_for_bit():
    first, again = random_fleet_scenario(3, 0.12, seed=7), random_fleet_scenario(3, 0.12, seed=7)
    assert first == again
    assert first.world.kind == "plane" and first.n_goals == 2
    for hav in first.havs:
        assert hav.preset in BAGGAGE_PRESETS
        assert hav.geometry.lengths == kinematic_lengths(preset(hav.preset))
    # placed like the paper's scenarios: starts and goals inside the square of edge d_torus for ρ
    edge = first.world.size
    assert edge == pytest.approx(np.sqrt(np.pi * (first.radii**2).sum() / 0.12))
    assert (first.starts[:, :2] >= 0).all() and (first.starts[:, :2] < edge).all()
    assert (first.goals[:, :, :2] >= 0).all() and (first.goals[:, :, :2] < edge).all()
    assert random_fleet_scenario(3, 0.12, seed=8) != first


def test_a_fleet_of_one_preset_has_only_that_vehicle():
    scenario = random_fleet_scenario(4, 0.1, seed=3, vehicle_presets=("baggage-3cart",))
    assert {hav.preset for hav in scenario.havs} == {"baggage-3cart"}
    assert all(hav.geometry.n_trailers == 6 for hav in scenario.havs)


@pytest.mark.parametrize(("argv", "says"), [
    (["validate", "--world", "torus"], "plane world"),
    (["validity", "--parameter", "mu"], "unknown validity parameter 'mu'"),
    (["validity", "--parameter", "friction", "--values", "0.4,3"], "friction must be in [0.05, 1.5]"),
    (["validity", "--parameter", "payload", "--values", "-10"], "payload must be in [0, 3000]"),
    (["validity", "--parameter", "timestep", "--values", "0.003"],
     "timestep 0.003 s: PhysicsParams.timestep must be a whole fraction of the control step"),
    (["validity", "--parameter", "wheel_shape", "--values", "cube"], "one of sphere, cylinder, ellipsoid"),
    (["validity", "--parameter", "speed_limit", "--values", "6"], "speed_limit must be in [0.5, 4]"),
    (["validate", "--params", "physical,physical"], "--params lists a value twice"),
    (["validate", "--vehicles", "baggage-9cart"], "unknown vehicle preset 'baggage-9cart'"),
    (["validate", "--sizes", "1,20"], "N_H <= 10"),
])
def test_bad_validation_input_is_one_line_before_any_work(argv, says, tmp_path, capsys):
    out = tmp_path / "study"
    assert main(["study", *argv, "--out", str(out), "--no-progress"]) == 2
    error = capsys.readouterr().err
    assert says in error and error.count("\n") == 1
    assert not out.exists()


def test_the_study_runs_each_scenario_in_three_simulators_and_resumes(tmp_path, capsys):
    out = tmp_path / "study"
    argv = ["study", "validate", "--sizes", "1", "--runs", "2", "--max-steps", "60", "--params",
            "baggage-tractor", "--vehicles", "baggage-1cart", "--workers", "1", "--no-progress", "--out", str(out)]
    assert main(argv) == 0
    data = load_study(out)
    assert data.study == "validate" and len(data.runs) == data.expected == 2
    runs = data.runs
    assert list(runs["seed"]) == [0, 1] and (runs["preset"] == "baggage-tractor").all()
    for sim in validation.SIMULATORS:
        assert set(runs[f"outcome_{sim}"]) <= set(validation.VALIDATION_OUTCOMES) - {"error"}
        assert (runs[f"steps_{sim}"] <= 60).all()
    assert (runs["outcome"] == runs["outcome_physics"]).all()
    # the divergence of a pair is measured on the very runs: twin against itself would be 0, physics is not
    assert (runs["twin_physics_frechet_max"] > 0).all()
    assert (runs["twin_physics_frechet_max"] >= runs["twin_physics_frechet_median"]).all()
    assert all(len(v) == 1 for v in runs["twin_physics_frechet_hav"])
    part = next((out / "runs").rglob("*.parquet"))
    assert pq.read_schema(part).equals(validation.SCHEMA, check_metadata=False)
    capsys.readouterr()
    assert main(argv) == 0
    assert "ran 0 runs" in capsys.readouterr().out


def test_a_run_of_the_study_is_the_comparison_of_its_scenario():
    """The row holds what `pj_mujoco.harness.compare` measures on the same scenario: same outcomes, same steps."""
    from pj_core.params import load_preset
    from pj_core.run import RunParams
    from pj_mujoco.harness import compare

    design = validation.validation_design(sizes=(1,), runs=1, max_steps=80, controller_presets=("baggage-tractor",),
                                          vehicle_presets=("baggage-2cart",))
    task = design.tasks()[0]
    row = validation.execute_validation(task)
    scenario = random_fleet_scenario(1, 0.12, task.seed, ("baggage-2cart",))
    result = compare.compare(scenario, load_preset("baggage-tractor"), RunParams(max_steps=80), context_hav=None)
    for sim in validation.SIMULATORS:
        assert row[f"outcome_{sim}"] == result.runs[sim].outcome
        assert row[f"steps_{sim}"] == result.runs[sim].summary["steps"]
    assert row["twin_physics_hausdorff_max"] == result.per_pair.query("pair == 'twin_physics'")["hausdorff_m"].max()


# --- the report ------------------------------------------------------------------------------------------


def _hand_made_runs():
    """Four runs of one preset: outcomes and event counts chosen so every count below is known."""
    import pandas as pd

    rows = []
    for k, (twin, physics, twin_overlaps, physics_overlaps, physics_jackknifes) in enumerate([
            ("success", "success", 0, 0, 0), ("success", "deadlock", 0, 2, 0),
            ("deadlock", "deadlock", 1, 1, 0), ("livelock", "success", 0, 0, 1)]):
        row = {"run_id": f"validate/c/seed{k:05d}", "preset": "p", "n_havs": 1, "value": None, "outcome": physics,
               "outcome_twin": twin, "outcome_actuated": physics, "outcome_physics": physics}
        for sim in validation.SIMULATORS:
            for event in validation.EVENTS:
                row[f"{sim}_{event}_events"] = 0
        row["twin_footprint_events"] = twin_overlaps
        row["physics_footprint_events"] = row["actuated_footprint_events"] = physics_overlaps
        row["physics_jackknife_events"] = physics_jackknifes
        rows.append(row)
    return pd.DataFrame(rows)


def test_the_confusion_matrix_counts_each_run_once_in_its_pair_of_outcomes():
    from pj_studies.validation_report import agreement, confusion_table

    runs = _hand_made_runs()
    table = confusion_table(runs, "twin_physics").set_index(["a", "b"])
    assert table["count"].sum() == 4
    assert table.loc[("success", "deadlock"), "count"] == 1 and table.loc[("livelock", "success"), "count"] == 1
    assert table.loc[("success", "success"), "share"] == 0.25
    low, high = table.loc[("success", "success"), ["low", "high"]]
    assert 0 < low < 0.25 < high < 1
    assert agreement(runs, "twin_physics") == (2, 4) and agreement(runs, "actuated_physics") == (4, 4)


def test_an_unpredicted_event_is_a_physics_event_of_a_kind_the_twin_run_did_not_have():
    from pj_studies.validation_report import event_table, unpredicted

    runs = _hand_made_runs()
    # run 1: physics overlaps, twin none; run 2: both overlap (predicted); run 3: a physics jackknife only
    assert list(unpredicted(runs, "twin")) == [False, True, False, True]
    assert list(unpredicted(runs, "actuated")) == [False, False, False, True]
    table = event_table(runs, ["preset"]).iloc[0]
    assert table["unpredicted_by_twin"] == 2 and table["unpredicted_by_twin_share"] == 0.5
    assert table["physics_event_runs"] == 3 and table["twin_event_runs"] == 1


def test_the_report_of_a_validation_study_has_its_confusion_matrices_events_and_figures(tmp_path, capsys):
    out = tmp_path / "study"
    assert main(["study", "validate", "--sizes", "1", "--runs", "1", "--max-steps", "40", "--vehicles",
                 "baggage-1cart", "--workers", "1", "--no-progress", "--out", str(out)]) == 0
    capsys.readouterr()
    assert main(["report", str(out)]) == 0
    text = capsys.readouterr().out
    assert "validate study" in text and "2 of 2 runs finished" in text
    for name in ("baggage-tractor", "physical"):
        assert f"{name}: twin (rows) vs physics (columns), 1 runs" in text
        assert f"{name}: actuated (rows) vs physics (columns), 1 runs" in text
    assert "physics runs with an event the twin did not have" in text
    for name in ("confusion.csv", "events.csv", "divergence.csv", "confusion.png", "divergence.png"):
        assert (out / "report" / name).stat().st_size > 0


# --- the swept path ------------------------------------------------------------------------------------------


def test_the_kinematic_train_settles_on_the_closed_form_off_tracking_of_a_long_arc():
    import math

    from pj_mujoco.identify.swept_path import TurnParams, kinematic_turn, steady_state_offtracking, turn_measures

    spec = preset("baggage-2cart")
    params = TurnParams(angle=math.radians(240.0))  # long enough for the carts to settle
    measures = turn_measures(spec, kinematic_turn(spec, params), params)
    # within 5 mm: the path is sampled every 2 cm and the distance taken to every fifth point (10 cm chords)
    assert measures["off_tracking"] == pytest.approx(steady_state_offtracking(spec, params.radius), abs=5e-3)


def test_physics_and_kinematics_sweep_the_same_path_on_the_low_speed_turn(capsys, tmp_path):
    from pj_mujoco.identify.swept_path import swept_path_table

    table = swept_path_table(("baggage-1cart", "baggage-4cart")).set_index("preset")
    # more carts cut further inside and sweep wider (on-axle chain: R_N falls with every trailer)
    assert table.loc["baggage-4cart", "physics_off_tracking"] > table.loc["baggage-1cart", "physics_off_tracking"] + 0.5
    assert table.loc["baggage-4cart", "physics_swept_width"] > table.loc["baggage-1cart", "physics_swept_width"]
    # sphere wheels on dry ground creep by ~0.25° of slip (docs/physics_model.md): at 1 m/s that is millimetres,
    # not centimetres
    for measure in ("off_tracking", "swept_width", "front_swing", "rear_swing"):
        assert table[f"difference_{measure}"].abs().max() < 0.02
    out = tmp_path / "swept.csv"
    assert main(["swept-path", "--vehicles", "baggage-1cart", "--out", str(out)]) == 0
    assert "baggage-1cart" in capsys.readouterr().out and out.stat().st_size > 0


# --- the validity map --------------------------------------------------------------------------------------


def _validity_runs(agree_by_value: dict[float, int], runs_per_value: int = 20):
    """Runs of one preset over friction values: at each value `agree` runs where twin and physics agree."""
    import pandas as pd

    rows = []
    for value, agree in agree_by_value.items():
        for k in range(runs_per_value):
            physics = "success" if k < agree else "deadlock"
            row = {"run_id": f"validity/v{value}/seed{k:05d}", "preset": "p", "n_havs": 1, "value": value,
                   "seed": k, "parameter": "friction",
                   "actuated_physics_max_error_before_split_median": 0.1 / value + 0.001 * k,
                   "outcome": physics, "outcome_twin": "success", "outcome_actuated": physics,
                   "outcome_physics": physics, "physics_max_lateral_acceleration": 3.0}
            for sim in validation.SIMULATORS:
                for event in validation.EVENTS:
                    row[f"{sim}_{event}_events"] = 0
            for pair in validation.PAIRS:
                for measure in validation.HAV_MEASURES:
                    row[f"{pair}_{measure}_hav"] = [0.1 / value]
            rows.append(row)
    return pd.DataFrame(rows)


def _validity_table_scaled(table, factor):
    scaled = table.reset_index().copy()
    scaled["max_error_before_split_median_actuated_physics"] *= factor
    return scaled


def test_the_validity_map_says_where_the_outcome_agreement_falls_significantly_below_the_trust_level():
    from pj_studies.validation_report import (
        hav_divergence,
        trust_sentences,
        validity_figure,
        validity_overview,
        validity_table,
    )

    runs = _validity_runs({0.2: 8, 0.4: 17, 0.8: 20})
    table = validity_table(runs, hav_divergence(runs)).set_index("value")
    assert list(table["twin_physics_agree_share"]) == [0.4, 0.85, 1.0]
    assert table.loc[0.2, "frechet_median_twin_physics"] == pytest.approx(0.5)
    (sentence,) = trust_sentences(table.reset_index(), "friction")
    # 8/20 is significantly below 90 %; 17/20 (interval up to 95 %) is not
    assert "significantly below 90 % at 0.2 (40 % of 20 runs)" in sentence
    assert "0.4" not in sentence.split(" at ", 2)[-1]
    assert "at the nominal 0.8 the outcomes agree in 100 %" in sentence
    # the vehicle model: the actuated twin's error before the split is 0.1 / μ m, above 0.3 m at μ = 0.2 only, and
    # larger than at the nominal in all 20 paired scenarios (one-sided Wilcoxon, 20 equal differences: p = 3.9e-6)
    assert ("error before the first split (median per HAV) is 0.12 m at the nominal 0.8, above 0.30 m and larger "
            "than there (paired Wilcoxon p < 0.05) at 0.2 (0.50 m, p = 3.9e-06)") in sentence
    within = trust_sentences(_validity_table_scaled(table, 0.5), "friction")[0]
    assert "nowhere both above 0.30 m and significantly larger than at the nominal (largest 0.25 m at 0.2)" in within
    noisy = table.reset_index().copy()  # above the bound but not larger than at the nominal: not flagged
    noisy["model_error_p"] = 0.4
    assert "nowhere both above" in trust_sentences(noisy, "friction")[0]
    figure = validity_figure(table.reset_index(), "friction")
    assert any("μ" in ax.get_xlabel() for ax in figure.axes)
    overview = validity_overview({"friction": table.reset_index(), "payload": table.reset_index()})
    assert len(overview.axes) == 4 and "payload" in overview.axes[2].get_xlabel()


def test_runs_are_binned_by_the_commanded_lateral_acceleration_over_what_friction_carries():
    from pj_studies.validation_report import GRAVITY, lateral_table

    runs = _hand_made_runs()
    runs["physics_max_lateral_acceleration"] = [0.1, 0.2, 1.1, 1.2]
    runs["physics_max_lateral_acceleration"] *= 0.8 * GRAVITY  # multiples of μ g at the presets' μ = 0.8
    for pair in ("twin_physics", "actuated_physics"):
        runs[f"{pair}_frechet_max"] = [0.1, 0.1, 5.0, 7.0]
    table = lateral_table(runs).set_index("a_lat_over_mu_g")
    assert list(table["runs"]) == [2, 2]
    assert table.loc["[1.0, 1.25)", "twin_physics_agree_share"] == 0.5  # run 2 agrees (deadlock), run 3 does not
    assert table.loc["[0.0, 0.25)", "twin_physics_frechet_max_median"] == 0.1
    assert table.loc["[1.0, 1.25)", "twin_physics_frechet_max_median"] == 6.0


def test_a_validity_study_over_the_wheel_shape_runs_the_cylinder_wheels_and_maps_them(tmp_path, capsys):
    out = tmp_path / "shapes"
    assert main(["study", "validity", "--parameter", "wheel_shape", "--values", "sphere,cylinder", "--sizes", "1",
                 "--runs", "1", "--max-steps", "30", "--params", "baggage-tractor", "--vehicles", "baggage-1cart",
                 "--workers", "1", "--no-progress", "--out", str(out)]) == 0
    runs = load_study(out).runs.set_index("value_label")
    assert list(runs.index) == ["sphere", "cylinder"] and (runs["parameter"] == "wheel_shape").all()
    # the same scenario and controller: the twins agree with themselves, the physics vehicles differ
    assert runs.loc["sphere", "twin_actuated_frechet_max"] == runs.loc["cylinder", "twin_actuated_frechet_max"]
    assert runs.loc["sphere", "twin_physics_frechet_max"] != runs.loc["cylinder", "twin_physics_frechet_max"]
    capsys.readouterr()
    assert main(["report", str(out)]) == 0
    text = capsys.readouterr().out
    assert "Validity map over wheel_shape (wheel collision shape)" in text and "wheel_shape, baggage-tractor:" in text
    assert (out / "report" / "validity.png").stat().st_size > 0


def test_an_off_axle_hitch_makes_the_physical_train_cut_less_inside_as_its_closed_form_says():
    import math

    from pj_mujoco.identify.swept_path import TurnParams, physics_turn, steady_state_offtracking, turn_measures

    nominal = preset("baggage-2cart")
    offset = nominal.with_hitch_offset(0.5)
    params = TurnParams(angle=math.radians(240.0))
    measured = turn_measures(nominal, physics_turn(offset, params), params)["off_tracking"]
    on_axle, off_axle = steady_state_offtracking(nominal, 12.5), steady_state_offtracking(offset, 12.5)
    assert off_axle < on_axle - 0.02  # each hitch 0.5 m behind its axle swings outward: R_h² = R² + a²
    # physics on the off-axle closed form to 1 cm (creep and the 10 cm chords of the measure: a few mm each)
    assert measured == pytest.approx(off_axle, abs=0.01)
