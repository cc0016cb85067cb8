"""The `pj` command as a whole: version, option checks that refuse before any work."""

from __future__ import annotations

import pytest

from pj_app.cli import main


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


@pytest.mark.parametrize("accel", ["1,,2", "1,1", "0,1", "fast"])
def test_a_bad_acceleration_list_is_refused_by_the_sweep(accel, tmp_path, capsys):
    assert main(["sweep", "--accel", accel, "--out", str(tmp_path / "out")]) == 2
    assert "--accel" in capsys.readouterr().err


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


@pytest.mark.parametrize("command", ["twin", "compare", "sweep", "study swarm", "identify"])
def test_every_long_command_takes_no_progress(command):
    from pj_app.cli import build_parser

    parser = build_parser()
    words = command.split()
    required = {"compare": ["--out", "x"], "sweep": ["--out", "x"], "study": ["--out", "x"],
                "identify": ["--preset", "baggage-2cart"]}.get(words[0], [])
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
