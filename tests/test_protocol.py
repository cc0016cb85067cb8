"""The controller protocol (pj_core.protocol): any controller through every simulator, checked every step."""

from __future__ import annotations

import json

import numpy as np
import pytest

from pj_app.cli import main
from pj_app.scenarios import find as find_scenario
from pj_core.controller import Observation, PreventJack
from pj_core.params import ControllerParams, load_preset
from pj_core.protocol import (
    Command,
    ControlContext,
    Controller,
    ControllerError,
    ControllerSpec,
    checked_decision,
    load_controller,
)
from pj_core.reference import PathFollowing
from pj_core.run import RunParams
from pj_core.twin import Twin
from pj_core.vehicle import HAVGeometry
from pj_core.world import World
from pj_mujoco.harness.actuated import actuated_twin
from pj_mujoco.sim.scene import PhysicsScene

REFERENCE = ControllerSpec("pj_core.reference:PathFollowing")
PARAMS = load_preset("baggage-tractor")


def simulator(name: str, scenario, controller, max_steps: int):
    run = RunParams(max_steps=max_steps)
    if name == "twin":
        return Twin(scenario, PARAMS, run, controller=controller)
    if name == "actuated":
        return actuated_twin(scenario, PARAMS, run, controller=controller)
    return PhysicsScene(scenario, PARAMS, run, controller=controller)


def test_prevent_jack_and_the_reference_controller_both_satisfy_the_protocol():
    context = ControlContext((HAVGeometry((3.0, 4.0)),), World())
    assert isinstance(PreventJack(context.geometries), Controller)
    assert isinstance(PathFollowing(context), Controller)
    assert isinstance(Twin(find_scenario("one-tug"), PARAMS).controller, PreventJack)  # the default


@pytest.mark.parametrize("name", ["twin", "actuated", "physics"])
def test_the_reference_controller_brings_one_tug_to_both_goals_in_every_simulator(name):
    result = simulator(name, find_scenario("one-tug"), REFERENCE, 3000).run()
    assert result.outcome == "success"
    assert result.summary["havs"][0]["reached"] == 2
    assert result.summary["havs"][0]["path_deviation"] is not None  # the judge read its planned paths
    assert result.paths  # and the recording's planned paths
    assert np.isnan(result.trace["phi_goal"]).sum() == 1  # only the final row: it reports its goal steering


def test_the_reference_controller_does_not_avoid_the_crossing_three_havs_prevent_jack_gets_through():
    result = Twin(find_scenario("three-havs"), PARAMS, RunParams(max_steps=3000), controller=REFERENCE).run()
    assert result.outcome == "success"
    assert result.summary["collision_events"] > 0


@pytest.mark.parametrize("path, message", [
    ("no_such_module:Thing", "module 'no_such_module' does not import (ModuleNotFoundError"),
    ("pj_core.reference:Nothing", "module 'pj_core.reference' has no 'Nothing'"),
    ("pj_core.reference", "must be an import path 'package.module:Class'"),
    ("controllers:NotAController", "is not a class with decide(observation) and reset()"),
    ("pj_core.controller:PreventJack", "PreventJack is the default; leave out --controller"),
])
def test_a_controller_path_that_does_not_name_a_controller_is_one_line_before_any_work(path, message):
    with pytest.raises(ControllerError) as error:
        ControllerSpec(path).check()
    assert message in str(error.value) and path in str(error.value) and "\n" not in str(error.value)


def test_controller_parameters_are_bound_to_the_signature_before_any_work(tmp_path):
    file = tmp_path / "params.json"
    file.write_text(json.dumps({"speed_fraction": 0.5, "unknown": 1}))
    with pytest.raises(ControllerError, match="does not take these parameters: .*'unknown'"):
        load_controller("pj_core.reference:PathFollowing", str(file))
    file.write_text("[1, 2]")
    with pytest.raises(ControllerError, match="must hold a JSON object; got list"):
        load_controller("pj_core.reference:PathFollowing", str(file))
    file.write_text(json.dumps({"speed_fraction": 2.0}))
    spec = load_controller("pj_core.reference:PathFollowing", str(file))
    with pytest.raises(ControllerError, match="failed to build: ControllerError: PathFollowing.speed_fraction"):
        Twin(find_scenario("one-tug"), PARAMS, controller=spec)


FAULTS = {
    "shape": r"speed has shape \(2,\), expected \(3,\)",
    "nan": r"steering\[2\] is nan; a command must be finite",
    "speed": r"speed\[0\] = 8.0 m/s is outside \[0, 4\] m/s",
    "reverse": r"speed\[0\] = -1.0 m/s is outside",
}


@pytest.mark.parametrize("name, fault", [("twin", fault) for fault in FAULTS] + [("actuated", "nan"),
                                                                                 ("physics", "shape")])
def test_a_wrong_command_is_one_line_naming_the_controller_and_the_step_in_every_simulator(name, fault):
    message = FAULTS[fault]
    spec = ControllerSpec("controllers:Faulty", {"fault": fault, "at_step": 3})
    with pytest.raises(ControllerError, match=f"^controller controllers:Faulty at step 3: {message}") as error:
        simulator(name, find_scenario("three-havs"), spec, 10).run()
    assert "\n" not in str(error.value)


def test_the_judge_reads_the_deadlock_rule_from_the_commands_diagnostics():
    scenario = find_scenario("crossing-two")
    blocked = Twin(scenario, PARAMS, RunParams(max_steps=50), controller=ControllerSpec("controllers:Standing")).run()
    assert (blocked.outcome, blocked.summary["steps"]) == ("deadlock", 1)
    unblocked = Twin(scenario, PARAMS, RunParams(max_steps=50),
                     controller=ControllerSpec("controllers:Standing", {"blocked": False})).run()
    assert (unblocked.outcome, unblocked.summary["steps"]) == ("livelock", 50)


def test_a_hav_that_is_not_active_stands_whatever_the_command_says():
    observation = Observation(np.zeros((2, 2)), np.zeros((2, 2)), np.zeros((2, 3)), np.zeros(2, dtype=int),
                              np.array([True, False]))

    class Everyone:
        def decide(self, obs):
            return Command(speed=np.array([1.0, 2.0]), steering=np.array([0.1, 0.2]))

    decision = checked_decision(Everyone(), observation, 0, ControllerParams().grid)
    assert decision.speed.tolist() == [1.0, 0.0] and decision.steering.tolist() == [0.1, 0.0]
    assert decision.moving_blocked.tolist() == [False, False] and np.isnan(decision.goal_steering).all()


def test_a_class_can_be_given_directly_and_is_built_for_the_scenario():
    result = Twin(find_scenario("crossing-two"), PARAMS, RunParams(max_steps=20), controller=PathFollowing).run()
    assert result.summary["steps"] == 20 and result.summary["havs"][0]["distance"] > 0


@pytest.mark.parametrize("command", [["compare"], ["compare", "--acceleration", "1,2"], ["twin"]],
                         ids=["compare", "sweep", "twin"])
def test_the_command_line_refuses_a_controller_that_does_not_import_before_any_work(command, tmp_path, capsys):
    out = tmp_path / "out"
    argv = [*command, "--controller", "no_such_module:Thing"] + ([] if command == ["twin"] else ["--out", str(out)])
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "no_such_module:Thing" in err and "does not import" in err
    assert not out.exists()


def test_pj_twin_names_the_controller_and_the_step_of_a_nan_command(tmp_path, capsys):
    params = tmp_path / "faulty.json"
    params.write_text(json.dumps({"fault": "nan", "at_step": 7}))
    assert main(["twin", "--scenario", "crossing-two", "--controller", "controllers:Faulty",
                 "--controller-params", str(params), "--max-steps", "20"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.splitlines() == [err] and "controller controllers:Faulty at step 7: steering[1] is nan" in err


def test_a_study_run_takes_the_controller_by_path_and_its_design_records_it():
    from pj_studies.runs import execute_task
    from pj_studies.studies import swarm_design

    design = swarm_design(sizes=(2,), densities=(0.12,), runs=1, max_steps=200, params=ControllerParams().to_dict(),
                          controller=REFERENCE.to_dict())
    task = design.tasks()[0]
    row = execute_task(task)
    assert row["outcome"] != "error", row["error"]
    assert design.identity()["controller"] == {"path": "pj_core.reference:PathFollowing", "params": {}}
    assert "controller" not in swarm_design(sizes=(2,), densities=(0.12,), runs=1, max_steps=200,
                                            params=ControllerParams().to_dict()).identity()
    assert row["hav_avg_speed"] == pytest.approx([ControllerParams().grid.v_max] * 2, rel=1e-12)  # its constant v


def test_pj_study_refuses_a_controller_that_does_not_import_and_one_for_the_params_study(tmp_path, capsys):
    assert main(["study", "swarm", "--controller", "no_such_module:Thing", "--out", str(tmp_path / "a")]) == 2
    assert "does not import" in capsys.readouterr().err
    assert main(["study", "params", "--controller", "pj_core.reference:PathFollowing",
                 "--out", str(tmp_path / "b")]) == 2
    assert "the params study tunes PreventJack's parameters" in capsys.readouterr().err
    assert not (tmp_path / "a").exists() and not (tmp_path / "b").exists()
