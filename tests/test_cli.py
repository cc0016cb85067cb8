"""The `pj` command as a whole: version, option checks that refuse before any work, flags named after the fields
they set, the default controller preset, the config form (--config, --set) and the sweep in `pj compare`."""

from __future__ import annotations

import argparse
import dataclasses
import json
import math

import pandas as pd
import pytest

from pj_app.cli import build_parser, main
from pj_app.commands.config import settings_from
from pj_core.params import ControllerParams, default_preset, load_preset
from pj_core.run import RunParams
from pj_mujoco.identify.swept_path import TurnParams
from pj_mujoco.params import COMPARISON_RUN, PhysicsParams


def test_pj_version_prints_the_installed_version(capsys):
    with pytest.raises(SystemExit) as exit_info:
        main(["--version"])
    assert exit_info.value.code == 0 and capsys.readouterr().out.startswith("pj 0.")


@pytest.mark.parametrize("simulators", ["twin", "twin,twin", "twin,gazebo", "physics,"])
def test_a_bad_simulator_list_is_refused_by_name_before_any_run(simulators, tmp_path, capsys):
    assert main(["compare", "--simulators", simulators, "--out", str(tmp_path / "out")]) == 2
    error = capsys.readouterr().err
    assert "--simulators" in error and len(error.strip().splitlines()) == 1
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("values", ["1,,2", "1,1", "0,1", "fast"])
def test_a_bad_acceleration_list_is_refused_naming_the_field(values, tmp_path, capsys):
    assert main(["compare", "--acceleration", values, "--out", str(tmp_path / "out")]) == 2
    error = capsys.readouterr().err
    assert "acceleration" in error and len(error.strip().splitlines()) == 1
    assert not (tmp_path / "out").exists()


def test_pj_twin_shows_its_progress_on_a_terminal_unless_told_not_to(capsys, monkeypatch):
    import sys

    argv = ["twin", "--havs", "2", "--density", "0.1", "--seed", "1", "--max-steps", "40"]
    assert main(argv) == 0
    assert capsys.readouterr().err == ""  # stderr is no terminal here: no bar
    monkeypatch.setattr(sys.stderr, "isatty", lambda: True)
    assert main(argv) == 0
    shown = capsys.readouterr()
    assert "twin" in shown.err and "step" in shown.err  # the tqdm bar: "twin: ...| 40/40 [..., step/s]"
    assert main([*argv, "--no-progress"]) == 0
    quiet = capsys.readouterr()
    assert quiet.err == "" and quiet.out.startswith("outcome")


@pytest.mark.parametrize("command", ["twin", "compare", "study swarm", "identify"])
def test_every_long_command_takes_no_progress(command):
    parser = build_parser()
    words = command.split()
    required = {"compare": ["--out", "x"], "study": ["--out", "x"],
                "identify": ["--vehicles", "baggage-2cart"]}.get(words[0], [])
    assert parser.parse_args([*words, *required, "--no-progress"]).no_progress is True


def test_live_viewing_options_exclude_each_other(tmp_path, capsys):
    with pytest.raises(SystemExit) as exit_info:
        main(["compare", "--spawn", "--serve", "--out", str(tmp_path / "out")])
    assert exit_info.value.code == 2 and "not allowed with argument" in capsys.readouterr().err


def test_live_viewing_is_refused_without_a_recording_before_any_run(tmp_path, capsys):
    assert main(["twin", "--havs", "2", "--spawn"]) == 2
    assert "--rrd" in capsys.readouterr().err
    assert main(["compare", "--connect", "--no-recording", "--out", str(tmp_path / "out")]) == 2
    assert "--no-recording" in capsys.readouterr().err
    assert main(["compare", "--connect", "localhost:9876", "--out", str(tmp_path / "out")]) == 2
    assert "--connect" in capsys.readouterr().err
    assert not (tmp_path / "out").exists()


# --- flags named after the fields they set ------------------------------------------------------------------


def leaf_parsers() -> dict[str, argparse.ArgumentParser]:
    """Every subcommand's parser ("study swarm" for a study), as tools/cli_flags.py counts them."""
    def subparsers(parser):
        for action in parser._actions:
            if isinstance(action, argparse._SubParsersAction):
                return action.choices
        return {}

    return {f"{name} {inner}" if inner else name: leaf for name, sub in subparsers(build_parser()).items()
            for inner, leaf in (subparsers(sub).items() or [(None, sub)])}


FIELD_OWNERS = {"run": RunParams, "physics": PhysicsParams, "turn": TurnParams}
UNITS = {"max_steps": "[steps]", "arrival_distance": "[m]", "arrival_heading": "[rad]", "timestep": "[s]",
         "acceleration": "[m/s²]", "steering_rate": "[rad/s]", "radius": "[m]", "angle": "[rad]", "speed": "[m/s]"}
"""The unit each field flag's help states: the field's own (SI, radians)."""


def field_actions():
    for command, parser in leaf_parsers().items():
        owners = {dest: path for dest, path, _ in parser.get_default("field_flags") or ()}
        for action in parser._actions:
            if any(action.dest in {f.name for f in dataclasses.fields(cls)} for cls in FIELD_OWNERS.values()):
                yield command, parser, action, owners.get(action.dest)


def test_every_option_that_sets_a_run_physics_or_turn_field_is_named_after_it_in_its_unit_with_its_default():
    seen = 0
    for command, parser, action, path in field_actions():
        assert path is not None, f"pj {command} {action.option_strings}: not a field flag (config.add_field_flag)"
        section, name = path.split(".")
        assert action.option_strings == ["--" + name.replace("_", "-")], (command, path)
        assert action.default is None, f"pj {command} --{name}: None (not given), so that --config and --set hold"
        bases = parser.get_default("config_bases")
        base = getattr(bases, section) if bases is not None and section != "turn" \
            else {"physics": PhysicsParams(), "turn": TurnParams(), "run": RunParams()}[section]
        value = getattr(base, name)
        shown = "= None" if value is None else "on" if value is True else "off" if value is False else f"{value:g}"
        assert shown in action.help, (command, name, action.help)
        if name in UNITS:
            assert UNITS[name] in action.help, (command, name, action.help)
        seen += 1
    assert seen >= 20


def test_a_field_flag_left_out_gives_the_field_its_dataclass_default():
    twin = settings_from(build_parser().parse_args(["twin"]))
    assert twin.run == RunParams() and twin.physics is None and twin.controller == ControllerParams()
    compare = settings_from(build_parser().parse_args(["compare", "--out", "x"]), ["baggage-2cart"])
    assert compare.run == COMPARISON_RUN and compare.physics == PhysicsParams()
    assert compare.controller == load_preset("baggage-tractor")
    given = settings_from(build_parser().parse_args(["compare", "--out", "x", "--acceleration", "2", "--steering-rate",
                                                     "1.05", "--timestep", "0.005", "--max-steps", "300"]))
    assert given.physics == PhysicsParams(timestep=0.005, acceleration=2.0, steering_rate=1.05)  # rad/s, no degrees
    assert given.run == dataclasses.replace(COMPARISON_RUN, max_steps=300)
    heading = settings_from(build_parser().parse_args(["twin", "--arrival-heading", "0.1"]))
    assert heading.run.arrival_heading == 0.1  # radians, the field's unit


def test_no_option_keeps_a_retired_name_and_each_retired_one_says_what_replaced_it(tmp_path, capsys):
    retired = {"--accel", "--steer-rate", "--presets", "--preset", "--preset-out"}
    for command, parser in leaf_parsers().items():
        names = {name for action in parser._actions for name in action.option_strings}
        assert not names & retired, command
    assert "sweep" not in leaf_parsers()
    for argv, says in [(["sweep", "--accel", "1,2"], "pj compare"), (["compare", "--accel", "1"], "--acceleration"),
                       (["compare", "--steer-rate", "35"], "rad/s"),
                       (["study", "validate", "--presets", "x"], "--params"),
                       (["swept-path", "--presets", "baggage-1cart"], "--vehicles"),
                       (["study", "params", "--preset-out", "x.json"], "--params-out")]:
        assert main([*argv, "--out", str(tmp_path / "out")]) == 2
        error = capsys.readouterr().err
        assert says in error and len(error.strip().splitlines()) == 1, error
    assert not (tmp_path / "out").exists()


def test_the_flag_counter_prints_one_line_per_subcommand_and_the_total(capsys):
    import importlib.util
    from pathlib import Path

    spec = importlib.util.spec_from_file_location("cli_flags", Path(__file__).parents[1] / "tools" / "cli_flags.py")
    tool = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(tool)
    assert tool.main([]) == 0
    lines = capsys.readouterr().out.splitlines()
    counts = {line.rsplit(maxsplit=1)[0].strip(): int(line.split()[-1]) for line in lines[:-1]}
    assert set(counts) == set(leaf_parsers())
    assert lines[-1].split()[1] == str(sum(counts.values()))


# --- the default controller preset ---------------------------------------------------------------------------


def test_the_default_controller_preset_is_the_one_for_the_vehicles_simulated():
    from pj_app.scenarios import find
    from pj_core.scenario_random import random_scenario

    assert default_preset() == default_preset([None, None]) == "baseline"
    assert default_preset([None, "baggage-2cart"]) == "baggage-tractor"
    for command, scenario, preset in [("twin", random_scenario(3, 0.1, seed=1), "baseline"),
                                      ("twin", find("three-havs"), "baggage-tractor"),
                                      ("compare", find("three-havs"), "baggage-tractor")]:
        args = build_parser().parse_args([command] + (["--out", "x"] if command == "compare" else []))
        settings = settings_from(args, [hav.preset for hav in scenario.havs])
        assert settings.preset == preset and settings.controller == load_preset(preset)
    for command, parser in leaf_parsers().items():
        params = next((a for a in parser._actions if "--params" in a.option_strings), None)
        if params is not None and command not in ("study validate", "study validity"):
            assert params.default is None and "default_preset" in params.help, command


def test_the_twin_studies_run_the_paper_baseline_and_their_design_is_what_it_was():
    from pj_app.commands.study import build_design
    from pj_studies import studies

    design = build_design(build_parser().parse_args(["study", "swarm", "--out", "x"]))
    assert design == studies.swarm_design(params=ControllerParams().to_dict(), params_name="baseline")
    design = build_design(build_parser().parse_args(["study", "avoid-jack", "--out", "x"]))
    assert design == studies.avoid_jack_design(params=ControllerParams().to_dict(), params_name="baseline")


def test_the_validation_studies_default_to_the_tractor_preset_and_the_physical_controller():
    from pj_app.commands.study import build_design
    from pj_studies.validation import VALIDATION

    assert VALIDATION.controller_presets == (default_preset(VALIDATION.vehicle_presets), "physical")
    design = build_design(build_parser().parse_args(["study", "validate", "--out", "x"]))
    assert list(design.params) == ["baggage-tractor", "physical"]


# --- the config form ------------------------------------------------------------------------------------------

CONFIG_TOML = """
[run]
max_steps = 100
arrival_distance = 2.0

[physics]
timestep = 0.005
acceleration = inf

[controller]
evade = { weight = 3.0 }
"""


@pytest.mark.parametrize("form", ["toml", "json"])
def test_config_then_the_flags_then_set_win_field_by_field_over_the_params_preset(form, tmp_path):
    config = tmp_path / f"settings.{form}"
    if form == "toml":
        config.write_text(CONFIG_TOML)
    else:  # the same in JSON ("inf" as text: JSON has no infinity)
        config.write_text(json.dumps({"run": {"max_steps": 100, "arrival_distance": 2.0},
                                      "physics": {"timestep": 0.005, "acceleration": "inf"},
                                      "controller": {"evade": {"weight": 3.0}}}))
    argv = ["compare", "--out", "x", "--params", "tuned", "--config", str(config)]
    tuned = load_preset("tuned")
    only_config = settings_from(build_parser().parse_args(argv))
    assert only_config.run == dataclasses.replace(COMPARISON_RUN, max_steps=100, arrival_distance=2.0)
    assert only_config.physics == PhysicsParams(timestep=0.005, acceleration=math.inf)
    assert only_config.controller == tuned.replace("evade.weight", 3.0)  # laid over the preset: the rest is tuned's
    assert only_config.label == "tuned with evade.weight=3"

    flags = settings_from(build_parser().parse_args([*argv, "--max-steps", "200", "--timestep", "0.002"]))
    assert flags.run.max_steps == 200 and flags.physics.timestep == 0.002 and flags.run.arrival_distance == 2.0
    sets = settings_from(build_parser().parse_args([*argv, "--max-steps", "200", "--set", "run.max_steps=300",
                                                    "--set", "controller.evade.weight=4",
                                                    "--set", "controller.grid.n_phi=7",
                                                    "--set", "physics.acceleration=null"]))
    assert sets.run.max_steps == 300 and sets.physics.acceleration is None
    assert sets.controller == tuned.replace("evade.weight", 4.0).replace("grid.n_phi", 7)


def test_a_config_may_name_the_controller_preset_but_not_beside_params(tmp_path, capsys):
    config = tmp_path / "c.json"
    config.write_text('{"controller": "physical"}')
    settings = settings_from(build_parser().parse_args(["twin", "--config", str(config)]))
    assert settings.preset == "physical" and settings.controller == load_preset("physical")
    assert main(["twin", "--config", str(config), "--params", "tuned"]) == 2
    assert "give it once" in capsys.readouterr().err


@pytest.mark.parametrize("argv, names", [
    (["twin", "--set", "run.max_step=2000"], "RunParams has the fields max_steps, arrival_distance, arrival_heading"),
    (["compare", "--set", "physics.time_step=0.005"],
     "PhysicsParams has the fields timestep, sample_rate, acceleration, deceleration, steering_rate, split_vehicles, "
     "threads"),
    (["twin", "--set", "controller.evade.wieght=3"], "evade has the fields lookahead, band, exponent, weight"),
    (["twin", "--set", "controllers.dt=0.1"], "unknown section 'controllers'; sections: run, controller"),
])
def test_an_unknown_set_field_is_one_line_naming_the_known_fields(argv, names, tmp_path, capsys):
    out = tmp_path / "out"
    assert main(argv + (["--out", str(out)] if argv[0] == "compare" else [])) == 2
    error = capsys.readouterr().err
    assert names in error and len(error.strip().splitlines()) == 1, error
    assert not out.exists()


# --- the sweep in pj compare ------------------------------------------------------------------------------

QUICK = ["compare", "--scenario", "crossing-two", "--simulators", "twin,actuated", "--max-steps", "30", "--workers",
         "1", "--no-progress", "--no-recording"]


def test_a_list_valued_limit_sweeps_and_each_row_is_that_settings_comparison(tmp_path, capsys):
    assert main([*QUICK, "--acceleration", "1,2", "--out", str(tmp_path / "sweep")]) == 0
    table = pd.read_parquet(tmp_path / "sweep" / "sweep.parquet")
    assert table["acceleration"].tolist() == [1.0, 2.0] and "steering_rate_deg_s" in table
    assert not (tmp_path / "sweep" / "summary.parquet").exists()  # a sweep writes its table only
    assert main([*QUICK, "--acceleration", "2", "--out", str(tmp_path / "one")]) == 0
    one = json.loads((tmp_path / "one" / "run.json").read_text())["run"]
    row = table.iloc[1].to_dict()
    for key, value in one.items():
        if "real_time" in key or value is None:
            continue
        assert row[key] == pytest.approx(value, rel=1e-12) if isinstance(value, float) else row[key] == value, key
    capsys.readouterr()


def test_a_comparisons_config_json_is_a_config_file_that_gives_its_settings_back(tmp_path):
    argv = [*QUICK, "--acceleration", "inf", "--set", "controller.evade.weight=3", "--out", str(tmp_path / "one")]
    first = settings_from(build_parser().parse_args(argv), ["baggage-2cart"])
    assert main(argv) == 0
    again = settings_from(build_parser().parse_args([*QUICK, "--config", str(tmp_path / "one" / "config.json"),
                                                     "--out", "x"]), ["baggage-2cart"])
    assert (again.run, again.physics, again.controller) == (first.run, first.physics, first.controller)
    assert first.physics.acceleration == math.inf


def test_the_readmes_config_example_is_a_config_file_pj_reads(tmp_path):
    import re
    from pathlib import Path

    readme = (Path(__file__).parents[1] / "README.md").read_text(encoding="utf-8")
    (example,) = re.findall(r"```toml\n(.*?)```", readme, flags=re.S)
    config = tmp_path / "mine.toml"
    config.write_text(example)
    settings = settings_from(build_parser().parse_args(["compare", "--config", str(config), "--out", "x"]),
                             ["baggage-2cart"])
    assert settings.run == dataclasses.replace(COMPARISON_RUN, max_steps=4000)
    assert settings.physics == PhysicsParams(timestep=0.005, acceleration=math.inf)
    assert settings.controller == load_preset("baggage-tractor").replace("evade.weight", 3.0)
