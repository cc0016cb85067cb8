"""Nothing lost, nothing silently wrong: bad inputs, damaged study folders, two instances, orphans.

Bad inputs are generated from the schemas (hypothesis over scenario and preset JSON) and listed per option;
each must give exit status 2, one line on stderr that names the field or option, no traceback and no
output file. Most run `pj_app.cli.main` in this process (an exception other than the handled ones would
fail the test, so "no traceback" holds there too); a few spawn the real command.
"""

from __future__ import annotations

import contextlib
import copy
import json
import math
import os
import signal
import socket
import subprocess
import sys
import time
import tracemalloc
from pathlib import Path

import pyarrow.parquet as pq
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from pj_app.cli import main
from pj_core.params import ControllerParams
from pj_studies import studies
from pj_studies.loading import load_study
from pj_studies.report import write_report
from pj_studies.runner import run_study
from pj_studies.runs import RunTask, summary_row
from pj_studies.store import HOST, LOCK_INFO, StudyLocked, StudyStore

SETTINGS = settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])


def run_cli(argv: list[str], capsys) -> tuple[int, str, str]:
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


def assert_one_line_error(code: int, err: str, *names: str) -> None:
    assert code == 2, err
    assert err.count("\n") == 1 and err.startswith("pj "), err
    assert "Traceback" not in err
    assert any(name in err for name in names), f"none of {names} in {err!r}"


# --- scenario files ---------------------------------------------------------------------------------------

def good_scenario() -> dict:
    pose = {"x": 0.0, "y": 0.0, "heading_deg": 0.0}
    return {"name": "two", "world": {"kind": "plane", "size": None}, "havs": [
        {"name": "a", "lengths": [3.0, 4.0], "start": dict(pose), "goals": [{**pose, "x": 30.0}]},
        {"name": "b", "lengths": [3.0, 4.0], "start": {**pose, "y": 40.0}, "goals": [{**pose, "x": 30.0, "y": 40.0}]},
    ]}


NOT_A_NUMBER = st.sampled_from(["3", None, [], {}, True, "NaN"])
NON_FINITE = st.sampled_from(["NaN", "Infinity", "-Infinity"])  # written as JSON literals
BAD_COORDINATE = st.one_of(st.floats(min_value=1.0000001e6, max_value=1e300), st.floats(max_value=-1.0000001e6,
                                                                                         min_value=-1e300))
BAD_LENGTH = st.one_of(st.floats(max_value=0.0099, min_value=-1e6), st.floats(min_value=50.001, max_value=1e300))


@st.composite
def bad_scenario(draw) -> tuple[str, tuple[str, ...], str]:
    """(file text, names of which one must appear in the error, the kind of break) for one broken field."""
    data = good_scenario()
    i = draw(st.integers(0, 1))
    hav = data["havs"][i]
    kind = draw(st.sampled_from(["pose type", "pose literal", "pose range", "length", "length type", "lengths",
                                 "unknown key", "missing key", "world kind", "world size", "goals", "havs"]))
    literal = None
    if kind in ("pose type", "pose literal", "pose range"):
        where = draw(st.sampled_from(["start", "goals"]))
        key = draw(st.sampled_from(["x", "y"] if kind == "pose range" else ["x", "y", "heading_deg"]))
        pose = hav["start"] if where == "start" else hav["goals"][0]
        if kind == "pose type":
            pose[key] = draw(NOT_A_NUMBER)
        elif kind == "pose literal":
            literal = draw(NON_FINITE)
            pose[key] = "@LITERAL@"
        else:
            pose[key] = draw(BAD_COORDINATE)
        names = (f"havs[{i}].{where}",)
    elif kind == "length":
        j = draw(st.integers(0, 1))
        hav["lengths"][j] = draw(BAD_LENGTH)
        names = (f"havs[{i}].lengths",)
    elif kind == "length type":
        hav["lengths"][draw(st.integers(0, 1))] = draw(NOT_A_NUMBER)
        names = (f"havs[{i}].lengths",)
    elif kind == "lengths":
        hav["lengths"] = draw(st.sampled_from([[], [3.0], [3.0] * 12, "3,4", None]))
        names = (f"havs[{i}].lengths",)
    elif kind == "unknown key":
        hav[draw(st.sampled_from(["speed", "Lengths", "goal"]))] = 1
        names = (f"havs[{i}]",)
    elif kind == "missing key":
        del hav[draw(st.sampled_from(["start", "goals"]))]
        names = (f"havs[{i}]",)
    elif kind == "world kind":
        data["world"]["kind"] = draw(st.sampled_from(["sphere", "", 3, None]))
        names = ("world.kind",)
    elif kind == "world size":
        data["world"] = {"kind": "torus", "size": draw(st.one_of(st.floats(max_value=0.0, min_value=-1e9),
                                                                 st.floats(min_value=1.01e6, max_value=1e300)))}
        names = ("world",)
    elif kind == "goals":
        hav["goals"] = draw(st.sampled_from([[], None, {"x": 1}]))
        names = (f"havs[{i}].goals",)
    else:
        data["havs"] = draw(st.sampled_from([[], None, {}]))
        names = ("havs",)
    text = json.dumps(data)
    if literal is not None:
        text = text.replace('"@LITERAL@"', literal)
    return text, names, kind


@SETTINGS
@given(case=bad_scenario())
def test_a_broken_scenario_file_gives_one_line_naming_the_field_and_status_2(case, tmp_path, capsys):
    text, names, _ = case
    path = tmp_path / "bad.json"
    path.write_text(text)
    trace = tmp_path / "trace.parquet"
    code, out, err = run_cli(["twin", "--scenario", path, "--max-steps", 1, "--trace", trace], capsys)
    assert_one_line_error(code, err, *names)
    assert str(path) in err and not trace.exists() and out == ""


def test_a_scenario_file_that_is_not_utf8_names_the_file(tmp_path, capsys):
    path = tmp_path / "latin1.json"
    path.write_bytes(json.dumps(good_scenario()).replace('"two"', '"zw\u00f6"').encode("latin-1"))
    code, _, err = run_cli(["twin", "--scenario", path, "--max-steps", 1], capsys)
    assert_one_line_error(code, err, str(path))
    assert "not UTF-8" in err


# --- preset files -----------------------------------------------------------------------------------------

def preset_fields() -> list[tuple[str, object]]:
    """(dotted path, default) of every field of ControllerParams."""
    fields = []
    for key, value in ControllerParams().to_dict().items():
        if isinstance(value, dict):
            fields += [(f"{key}.{name}", default) for name, default in value.items()]
        else:
            fields.append((key, value))
    return fields


TOO_LARGE = {"grid.n_v": 102, "grid.n_phi": 103, "grid.n_v_int": 1001, "grid.n_phi_int": 1001, "grid.v_max": 30.5,
             "grid.phi_max": 1.6, "dt": 1.5, "danger_threshold": 1.0, "jackknife.limit": 3.2}
"""A value just past the upper bound of every field that has one."""


@st.composite
def bad_preset(draw) -> tuple[dict, str, str, str]:
    """(preset data, dotted field path, a literal to splice in or '', the kind of break), one field broken."""
    path, default = draw(st.sampled_from([f for f in preset_fields() if not isinstance(f[1], bool | str)]))
    options = ["type", "negative", "literal"] + (["too large"] if path in TOO_LARGE else []) \
        + (["fraction"] if isinstance(default, int) else [])
    kind = draw(st.sampled_from(options))
    literal = ""
    if kind == "type":
        value = draw(st.sampled_from(["1", None, [1], {"a": 1}, True]))
    elif kind == "negative":
        value = -draw(st.floats(min_value=1e-3, max_value=1e12))
    elif kind == "literal":
        literal, value = draw(NON_FINITE), "@LITERAL@"
    elif kind == "too large":
        value = TOO_LARGE[path]
    else:
        value = default + 0.5
    head, _, name = path.rpartition(".")
    data = {head: {name: value}} if head else {name: value}
    return data, path, literal, kind


@SETTINGS
@given(case=bad_preset())
def test_a_broken_preset_file_gives_one_line_naming_the_field_and_status_2(case, tmp_path, capsys):
    data, path, literal, _ = case
    file = tmp_path / "bad-preset.json"
    file.write_text(json.dumps(data).replace('"@LITERAL@"', literal) if literal else json.dumps(data))
    head, _, name = path.rpartition(".")
    owner = {"": "ControllerParams"}.get(head, "")
    names = (f"ControllerParams.{path}", f"{owner}.{name}" if owner else f"Params.{name}")
    code, out, err = run_cli(["twin", "--havs", 1, "--max-steps", 1, "--params", file], capsys)
    assert_one_line_error(code, err, *names)
    assert out == ""


def test_a_speed_whose_step_outruns_the_collision_rollout_is_refused_naming_the_fields():
    with pytest.raises(ValueError, match=r"ControllerParams\.grid\.v_max, dt and collision .* 2\.25 m > 2 m"):
        ControllerParams.from_dict({"grid": {"v_max": 20.0}})
    assert ControllerParams.from_dict({"grid": {"v_max": 17.5}}).grid.v_max == 17.5


REFUSED_BEFORE_ALLOCATING = 256 * 2**20
"""Peak Python/numpy allocation [bytes] of a run refused before it allocates: the refused runs would need GiBs."""


@contextlib.contextmanager
def peak_memory():
    """Trace allocations (numpy's included) inside the block; yields a callable giving its peak [bytes]."""
    seen = [0]
    tracemalloc.start()
    try:
        yield lambda: seen[0]
    finally:
        seen[0] = tracemalloc.get_traced_memory()[1]
        tracemalloc.stop()


def test_a_grid_whose_upsampler_would_not_fit_in_memory_is_refused_before_allocating(tmp_path, capsys):
    file = tmp_path / "big.json"
    file.write_text(json.dumps({"grid": {"n_v": 101, "n_phi": 101, "n_v_int": 1000, "n_phi_int": 1000}}))
    with peak_memory() as peak:
        code, _, err = run_cli(["twin", "--havs", 1, "--max-steps", 1, "--params", file], capsys)
    assert_one_line_error(code, err, "n_v·n_phi = 101·101")
    assert "GiB" in err and peak() < REFUSED_BEFORE_ALLOCATING


def test_goals_so_far_away_that_their_paths_would_not_fit_in_memory_are_refused_before_planning(tmp_path, capsys):
    data = good_scenario()
    data["havs"] = data["havs"][:1]
    data["havs"][0].update(lengths=[50.0] * 11, start={"x": -1e6, "y": -1e6, "heading_deg": 0.0},
                           goals=[{"x": 1e6, "y": 1e6, "heading_deg": 180.0}])
    file = tmp_path / "far.json"
    file.write_text(json.dumps(data))
    with peak_memory() as peak:
        code, _, err = run_cli(["twin", "--scenario", file, "--max-steps", 1], capsys)
    assert_one_line_error(code, err, "Dubins paths of 5.3 GiB")
    assert peak() < REFUSED_BEFORE_ALLOCATING


# --- command-line options ---------------------------------------------------------------------------------

CLI_CASES = [
    (["twin", "--havs", "20", "--density", "0.99"], "density 0.99"),
    (["twin", "--havs", "2", "--density", "1e-9"], "density 1e-09"),
    (["twin", "--havs", "0"], "n_havs"),
    (["twin", "--density", "1.5"], "density"),
    (["twin", "--density", "nan"], "density"),
    (["twin", "--seed", "-1"], "seed"),
    (["twin", "--seed", "99999999999999999999"], "seed"),
    (["twin", "--max-steps", "0"], "max_steps"),
    (["twin", "--max-steps", "1000000000"], "max_steps"),
    (["twin", "--arrival-distance", "inf"], "arrival_distance"),
    (["twin", "--arrival-heading", "-5"], "arrival_heading"),
    (["twin", "--params", "no-such-preset"], "unknown preset"),
    (["twin", "--scenario", "no-such-scenario"], "unknown scenario"),
    (["twin", "--trace", "{tmp}"], "--trace"),
    (["twin", "--trace", "{file}/x.parquet"], "--trace"),
    (["twin", "--rrd", "{tmp}"], "--rrd"),
    (["twin", "--rrd", "{readonly}/x.rrd"], "--rrd"),
    (["mjcf", "--carts", "-1"], "carts"),
    (["mjcf", "--carts", "9"], "carts"),
    (["mjcf", "--hitch-offset", "1e9"], "hitch_offset"),
    (["mjcf", "--hitch-offset", "-0.1"], "hitch_offset"),
    (["mjcf", "--hitch-offset", "nan"], "hitch_offset"),
    (["mjcf", "--fleet", "0"], "--fleet"),
    (["mjcf", "--fleet", "1000000"], "--fleet"),
    (["mjcf", "--timestep", "5"], "timestep"),
    (["mjcf", "--timestep", "0"], "timestep"),
    (["mjcf", "--vehicle", "baggage-99cart"], "unknown vehicle preset"),
    (["mjcf", "--preset", "baggage-2cart"], "--preset is --vehicle now"),
    (["mjcf", "--out", "{tmp}"], "--out"),
    (["mjcf", "--out", "{file}"], "--force"),
    (["mjcf", "--out", "{file}/m.xml"], "--out"),
    (["view", "{model}", "--settle", "inf", "--png", "{tmp}/v.png"], "--settle"),
    (["view", "{model}", "--settle", "-1", "--png", "{tmp}/v.png"], "--settle"),
    (["view", "{model}", "--settle", "1e9", "--png", "{tmp}/v.png"], "--settle"),
    (["view", "{model}", "--width", "0", "--png", "{tmp}/v.png"], "--width"),
    (["view", "{model}", "--height", "100000", "--png", "{tmp}/v.png"], "--height"),
    (["view", "{model}", "--png", "{tmp}"], "--png"),
    (["view", "{tmp}/missing.xml"], "no model file"),
    (["view", "{file}", "--png", "{tmp}/v.png"], "not a model MuJoCo can load"),
    (["study", "swarm", "--sizes", "1,,2", "--out", "{tmp}/s"], "--sizes"),
    (["study", "swarm", "--sizes", "2,2", "--out", "{tmp}/s"], "--sizes"),
    (["study", "swarm", "--sizes", "0", "--out", "{tmp}/s"], "--sizes"),
    (["study", "swarm", "--densities", "0.1,,0.2", "--out", "{tmp}/s"], "--densities"),
    (["study", "swarm", "--densities", "1.2", "--out", "{tmp}/s"], "--densities"),
    (["study", "swarm", "--runs", "0", "--out", "{tmp}/s"], "--runs"),
    (["study", "swarm", "--runs", "100000000", "--out", "{tmp}/s"], "--runs"),
    (["study", "swarm", "--max-steps", "0", "--out", "{tmp}/s"], "max_steps"),
    (["study", "swarm", "--seed-base", "-1", "--out", "{tmp}/s"], "--seed-base"),
    (["study", "swarm", "--seed-base", "99999999999999999999", "--out", "{tmp}/s"], "--seed-base"),
    (["study", "swarm", "--sizes", "100000", "--densities", "0.1", "--runs", "1", "--out", "{tmp}/s"], "HAVs"),
    (["study", "swarm", "--workers", "0", "--sizes", "1", "--runs", "1", "--out", "{tmp}/s"], "workers"),
    (["study", "avoid-jack", "--density", "0", "--out", "{tmp}/s"], "--density"),
    (["study", "params", "--parameters", "grid.n_phi,,evade.weight", "--out", "{tmp}/s"], "--parameters"),
    (["study", "params", "--parameters", "no.such", "--out", "{tmp}/s"], "no.such"),
    (["study", "params", "--seed-base", "-5", "--out", "{tmp}/s"], "--seed-base"),
    (["study", "params", "--params-out", "{tmp}", "--out", "{tmp}/s"], "--params-out"),
    (["study", "swarm", "--out", "{file}"], "output folder"),
    (["study", "validate", "--world", "torus", "--out", "{tmp}/s"], "plane world"),
    (["study", "validate", "--runs", "0", "--out", "{tmp}/s"], "--runs"),
    (["study", "validate", "--max-steps", "0", "--out", "{tmp}/s"], "max_steps"),
    (["study", "validate", "--params", "no-such-preset", "--out", "{tmp}/s"], "unknown preset"),
    (["study", "validate", "--vehicles", "baggage-99cart", "--out", "{tmp}/s"], "unknown vehicle preset"),
    (["study", "validate", "--densities", "0", "--out", "{tmp}/s"], "--densities"),
    (["study", "validity", "--parameter", "no-such", "--out", "{tmp}/s"], "no-such"),
    (["study", "validity", "--parameter", "hitch_offset", "--values", "2", "--out", "{tmp}/s"], "hitch_offset"),
    (["study", "validity", "--parameter", "acceleration", "--values", "0", "--out", "{tmp}/s"], "acceleration"),
    (["study", "validity", "--parameter", "friction", "--values", "nan", "--out", "{tmp}/s"], "friction"),
    (["twin", "--set", "run.max_step=5"], "RunParams has the fields max_steps, arrival_distance, arrival_heading"),
    (["twin", "--set", "controller.evade.wieght=3"], "evade has the fields lookahead, band, exponent, weight"),
    (["twin", "--set", "controller.evade=3"], "controller.evade is a section"),
    (["twin", "--set", "controller.physical.clearance=1"], "the preset has no 'physical' section"),
    (["twin", "--set", "physics.timestep=0.005"], "runs no physics"),
    (["twin", "--set", "evade.weight=3"], "unknown section 'evade'; sections: run, controller"),
    (["twin", "--set", "run.max_steps"], "SECTION.FIELD=VALUE"),
    (["twin", "--set", "run.max_steps=abc"], "RunParams.max_steps must be an integer; got 'abc'"),
    (["twin", "--set", "run.max_steps=0"], "RunParams.max_steps must be an integer in [1, 1000000]"),
    (["twin", "--set", "controller.evade.weight=true"], "ControllerParams.evade.weight must be a finite number"),
    (["twin", "--config", "{tmp}/missing.json"], "--config"),
    (["twin", "--config", "{file}"], "not valid JSON"),
    (["compare", "--set", "physics.timestep=1", "--out", "{tmp}/c"], "PhysicsParams.timestep"),
    (["compare", "--set", "physics.acceleration=fast", "--out", "{tmp}/c"], "acceleration must be a number"),
    (["compare", "--acceleration", "1,1", "--out", "{tmp}/c"], "--acceleration lists a value twice"),
    (["compare", "--acceleration", "1,2", "--set", "physics.acceleration=3", "--out", "{tmp}/c"], "the same field"),
    (["compare", "--acceleration", "1,2", "--video", "{tmp}/v.mp4", "--out", "{tmp}/c"], "a sweep"),
    (["study", "swarm", "--set", "run.arrival_distance=2", "--out", "{tmp}/s"], "run.max_steps only"),
    (["swept-path", "--vehicles", "baggage-99cart"], "unknown vehicle preset"),
    (["swept-path", "--angle", "90"], "TurnParams.angle"),
    (["swept-path", "--radius", "-1"], "radius"),
    (["swept-path", "--out", "{tmp}"], "--out"),
    (["report", "{tmp}/no-study"], "no study folder"),
    (["report", "{tmp}"], "not a study folder"),
]


@pytest.fixture
def places(tmp_path):
    """{tmp}: an empty folder; {file}: an existing file; {readonly}: a folder nobody may write; {model}."""
    (tmp_path / "file.txt").write_text("not a model\n")
    readonly = tmp_path / "readonly"
    readonly.mkdir()
    readonly.chmod(0o500)
    model = Path(__file__).parents[1] / "models" / "baggage_2cart" / "scene.xml"
    yield {"tmp": str(tmp_path), "file": str(tmp_path / "file.txt"), "readonly": str(readonly), "model": str(model)}
    readonly.chmod(0o700)


@pytest.mark.parametrize(("argv", "name"), CLI_CASES, ids=[" ".join(a) for a, _ in CLI_CASES])
def test_a_bad_option_gives_one_line_naming_it_status_2_and_writes_nothing(argv, name, places, tmp_path, capsys):
    if "{readonly}" in " ".join(argv) and os.geteuid() == 0:
        pytest.skip("root writes into read-only folders")
    before = sorted(p.relative_to(tmp_path) for p in tmp_path.rglob("*"))
    code, _, err = run_cli([arg.format(**places) for arg in argv], capsys)
    assert_one_line_error(code, err, name)
    after = sorted(p.relative_to(tmp_path) for p in tmp_path.rglob("*"))
    assert after == before  # nothing half-written, not even a study folder


def test_the_real_command_refuses_an_unplaceable_fleet_without_a_traceback():
    process = subprocess.run([sys.executable, "-m", "pj_app.cli", "twin", "--havs", "20", "--density", "0.99"],
                             capture_output=True, text=True, timeout=120)
    assert process.returncode == 2 and "Traceback" not in process.stderr
    assert process.stderr.startswith("pj twin: error: cannot place 20 HAVs at density 0.99")


def test_a_closed_output_pipe_ends_pj_twin_quietly():
    process = subprocess.Popen([sys.executable, "-m", "pj_app.cli", "twin", "--havs", "2", "--max-steps", "20"],
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    process.stdout.close()  # the reader is gone before anything is written, like `| head` after its lines
    _, err = process.communicate(timeout=120)
    assert process.returncode == 0 and err == b""


def test_pj_twin_json_is_strict_json(capsys):
    code, out, _ = run_cli(["twin", "--havs", "2", "--max-steps", "3", "--json"], capsys)
    assert code == 0
    json.loads(out, parse_constant=lambda name: pytest.fail(f"non-standard JSON literal {name}"))


def test_pj_mjcf_out_overwrites_only_with_force(tmp_path, capsys):
    out = tmp_path / "m.xml"
    out.write_text("mine\n")
    code, _, err = run_cli(["mjcf", "--out", out], capsys)
    assert code == 2 and out.read_text() == "mine\n" and "--force" in err
    code, _, _ = run_cli(["mjcf", "--out", out, "--force"], capsys)
    assert code == 0 and out.read_text().startswith("<mujoco")


# --- a study folder: damaged parts ------------------------------------------------------------------------

def fake_execute(task: RunTask) -> dict:
    summary = {"outcome": "success", "steps": 10 + task.seed, "dt": 0.05, "sim_time_s": 1.0, "wall_time_s": 0.001,
               "jackknife_events": 0, "collision_events": 0, "chain_collision_events": 0, "replans": 1,
               "recheck_fallbacks": 0, "affected_fraction": 0.0,
               "havs": [{"lengths": [4.0, 3.0], "radius": 4.0, "reached": 2, "distance": 50.0, "avg_speed": 3.0,
                         "path_deviation": 1.0} for _ in range(task.n_havs)]}
    return summary_row(task, summary)


def design(**kw):
    options = {"sizes": (1,), "densities": (0.1,), "runs": 4, "max_steps": 50, "params": ControllerParams().to_dict()}
    return studies.swarm_design(**{**options, **kw})


def run_fake(root: Path, messages: list[str] | None = None):
    log = (messages.append if messages is not None else lambda line: None)
    return run_study(design(), root, workers=1, progress=False, execute=fake_execute, log=log)


def damage(root: Path) -> dict[str, Path]:
    """Truncate seed 1, drop a column of seed 0, put seed 3's row under seed 2's name."""
    cell = root / "runs" / "n1-rho0.10"
    parts = {seed: cell / f"seed{seed:05d}.parquet" for seed in range(4)}
    data = parts[1].read_bytes()
    parts[1].write_bytes(data[: len(data) // 2])
    pq.write_table(pq.read_table(parts[0]).drop(["hav_radius"]), parts[0])
    parts[2].write_bytes(parts[3].read_bytes())
    return {"wrong schema": parts[0], "truncated": parts[1], "other run": parts[2]}


def test_resume_quarantines_each_damaged_part_with_its_reason_and_redoes_its_run(tmp_path):
    run_fake(tmp_path)
    reference = load_study(tmp_path).runs.drop(columns=["wall_time_s"])
    damage(tmp_path)
    messages: list[str] = []
    outcome = run_fake(tmp_path, messages)
    assert outcome.results[0].ran == 3 and outcome.missing == 0
    quarantined = [m for m in messages if m.startswith("quarantined ")]
    assert len(quarantined) == 3
    assert any("wrong schema" in m and "hav_radius" in m and "seed00000" in m for m in quarantined)
    assert any("unreadable" in m and "seed00001" in m for m in quarantined)
    assert any("holds run 'swarm/n1-rho0.10/seed00003'" in m and "seed00002" in m for m in quarantined)
    assert sorted(p.name for p in (tmp_path / "quarantine" / "n1-rho0.10").iterdir()) == \
        ["seed00000.parquet", "seed00001.parquet", "seed00002.parquet"]
    assert len((tmp_path / "quarantine" / "log.txt").read_text().splitlines()) == 3
    again = load_study(tmp_path)
    assert not again.bad_parts and again.missing == 0
    assert again.runs.drop(columns=["wall_time_s"]).equals(reference)


def test_report_names_and_skips_damaged_parts_instead_of_failing(tmp_path):
    run_fake(tmp_path)
    damage(tmp_path)
    report = write_report(tmp_path, figures=False)
    assert "1 of 4 runs finished (3 missing" in report.text
    assert "3 bad part(s) skipped" in report.text and "seed00001.parquet: unreadable" in report.text
    assert not (tmp_path / "quarantine").exists()  # a report only reads


def test_a_part_that_does_not_read_back_is_never_put_in_place(tmp_path, monkeypatch):
    import pj_studies.store as store_module

    store = StudyStore(tmp_path)
    store.prepare()
    task = design().tasks()[0]
    monkeypatch.setattr(store_module, "_read_part", lambda path, run_id, *schema: (None, "unreadable (simulated)"))
    with pytest.raises(OSError, match="does not read back: unreadable"):
        store.write_row(fake_execute(task))
    assert list((tmp_path / "runs").rglob("*")) == [tmp_path / "runs" / task.cell]


def test_a_wrong_schema_part_is_not_done_so_rerunning_fixes_it(tmp_path):
    run_fake(tmp_path)
    damage(tmp_path)
    store = StudyStore(tmp_path)
    assert store.done_ids("swarm") == {"swarm/n1-rho0.10/seed00003"}
    assert {bad.reason.split(" ")[0] for bad in store.bad_parts} == {"wrong", "unreadable", "holds"}


# --- a study folder: two instances ------------------------------------------------------------------------

STUDY = [sys.executable, "-m", "pj_app.cli", "study", "swarm", "--sizes", "1", "--densities", "0.1", "--runs", "1",
         "--max-steps", "5", "--workers", "1", "--no-progress", "--out"]


def test_a_second_instance_says_who_holds_the_folder_and_exits_with_status_2(tmp_path):
    store = StudyStore(tmp_path)
    store.prepare()
    with store.locked():
        info = json.loads((tmp_path / LOCK_INFO).read_text())
        assert info["pid"] == os.getpid() and info["host"] == socket.gethostname()
        process = subprocess.run(STUDY + [str(tmp_path)], capture_output=True, text=True, timeout=120)
    assert process.returncode == 2 and "Traceback" not in process.stderr
    assert f"is in use by pid {os.getpid()} on {socket.gethostname()} since {info['started']}" in process.stderr
    assert "--wait" in process.stderr and not (tmp_path / "runs" / "n1-rho0.10").exists()
    assert not (tmp_path / LOCK_INFO).exists()


def test_with_wait_a_second_instance_runs_once_the_first_is_done(tmp_path):
    store = StudyStore(tmp_path)
    store.prepare()
    with store.locked():
        process = subprocess.Popen(STUDY + [str(tmp_path), "--wait"], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                   text=True, env={**os.environ, "PYTHONUNBUFFERED": "1"})
        first = process.stdout.readline()  # blocks until it has met the lock (slow to start on a loaded machine)
        assert f"waiting for pid {os.getpid()}" in first
        assert process.poll() is None  # still waiting
    out, err = process.communicate(timeout=120)
    assert process.returncode == 0, err
    assert "complete" in out


def test_the_lock_is_refused_in_process_too_while_held(tmp_path):
    first, second = StudyStore(tmp_path), StudyStore(tmp_path)
    first.prepare()
    with first.locked(), pytest.raises(StudyLocked, match=f"pid {os.getpid()}"):
        with second.locked():
            pass


def test_start_up_cleanup_spares_the_temp_file_of_a_live_writer(tmp_path):
    cell = tmp_path / "runs" / "n1-rho0.10"
    cell.mkdir(parents=True)
    dead = subprocess.Popen([sys.executable, "-c", "pass"])
    dead.wait()
    live = cell / f".seed00001.{HOST}.{os.getpid()}.abc123.tmp"
    killed = cell / f".seed00002.{HOST}.{dead.pid}.abc123.tmp"
    foreign_new = cell / ".seed00003.otherhost.1.abc123.tmp"
    foreign_old = cell / ".seed00004.otherhost.1.abc123.tmp"
    for path in (live, killed, foreign_new, foreign_old):
        path.write_bytes(b"partial")
    os.utime(foreign_old, (time.time() - 2 * 3600, time.time() - 2 * 3600))
    assert StudyStore(tmp_path).remove_stale_temp_files() == 2
    assert live.exists() and foreign_new.exists() and not killed.exists() and not foreign_old.exists()


# --- a study folder: the main process killed --------------------------------------------------------------

def children(pid: int) -> set[int]:
    found = set()
    for task in Path(f"/proc/{pid}/task").iterdir():
        found |= {int(c) for c in (task / "children").read_text().split()}
    return found


def alive(pid: int) -> bool:
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except (FileNotFoundError, ProcessLookupError):
        return False
    return state != "Z"  # a zombie has exited; only its parent's reaping is left


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc")
def test_killing_the_main_process_leaves_no_pool_worker_or_resource_tracker(tmp_path):
    argv = [sys.executable, "-m", "pj_app.cli", "study", "swarm", "--sizes", "5", "--densities", "0.1", "--runs",
            "40", "--max-steps", "5000", "--workers", "2", "--no-progress", "--out", str(tmp_path)]
    process = subprocess.Popen(argv, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    kids: set[int] = set()
    try:
        deadline = time.monotonic() + 60
        while len(kids := children(process.pid)) < 3 and time.monotonic() < deadline:  # 2 workers + tracker
            time.sleep(0.1)
        assert len(kids) >= 3, f"expected two workers and a resource tracker, found {kids}"
        time.sleep(1.0)  # the workers are running
        process.send_signal(signal.SIGKILL)
        process.wait(timeout=10)
        deadline = time.monotonic() + 5.0
        while any(alive(pid) for pid in kids) and time.monotonic() < deadline:
            time.sleep(0.05)
        assert not [pid for pid in kids if alive(pid)]
    finally:  # a failing run leaves no orphans behind either
        process.kill()
        for pid in kids:
            if alive(pid):
                os.kill(pid, signal.SIGKILL)


def test_strict_json_replaces_every_non_finite_number_with_null():
    from pj_core.checks import strict_json

    value = {"a": math.nan, "b": [1.0, math.inf, {"c": -math.inf}], "d": (2, "x")}
    assert json.dumps(strict_json(copy.deepcopy(value)), allow_nan=False) == \
        '{"a": null, "b": [1.0, null, {"c": null}], "d": [2, "x"]}'
