"""The validation study (issue 14): random baggage fleets in the ideal twin, the actuated twin and MuJoCo."""

from __future__ import annotations

import numpy as np
import pyarrow.parquet as pq
import pytest

from pj_app.cli import main
from pj_mujoco.fleets import BAGGAGE_PRESETS, random_fleet_scenario
from pj_mujoco.vehicle_spec import kinematic_lengths, preset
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
    (["validity", "--parameter", "timestep", "--values", "0.003"], "must divide the 20 ms sampling period"),
    (["validity", "--parameter", "wheel_shape", "--values", "cube"], "one of sphere, cylinder, ellipsoid"),
    (["validity", "--parameter", "speed_limit", "--values", "6"], "speed_limit must be in [0.5, 4]"),
    (["validate", "--presets", "physical,physical"], "--presets lists a value twice"),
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
    argv = ["study", "validate", "--sizes", "1", "--runs", "2", "--max-steps", "60", "--presets",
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
    """The row holds what `pj_mujoco.compare` measures on the same scenario: same outcomes, same steps."""
    from pj_core.params import load_preset
    from pj_core.run import RunParams
    from pj_mujoco import compare

    design = validation.validation_design(sizes=(1,), runs=1, max_steps=80, controller_presets=("baggage-tractor",),
                                          vehicle_presets=("baggage-2cart",))
    task = design.tasks()[0]
    row = validation.execute_validation(task)
    scenario = random_fleet_scenario(1, 0.12, task.seed, ("baggage-2cart",))
    result = compare.compare(scenario, load_preset("baggage-tractor"), RunParams(max_steps=80), context_hav=None)
    for sim in validation.SIMULATORS:
        assert row[f"outcome_{sim}"] == result.runs[sim].outcome
        assert row[f"steps_{sim}"] == result.runs[sim].summary["steps"]
    assert row["twin_physics_hausdorff_max"] == result.per_pair.query("pair == 'twin-physics'")["hausdorff_m"].max()
