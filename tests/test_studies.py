"""The study runner, the studies, the report and `pj study` / `pj report` (pj_studies; docs/studies.md).

Runs here are tiny (one or two HAVs, a few hundred steps) or fakes that fabricate a twin summary, so the
whole file takes seconds. Fake `execute` functions are top-level: a spawned pool worker imports them.
"""

from __future__ import annotations

import dataclasses
import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest

from pj_app.cli import main
from pj_studies import studies
from pj_studies.loading import load_study
from pj_studies.report import write_report
from pj_studies.runner import WORKER_DIED, run_study
from pj_studies.runs import RunTask, execute_task, grid_cell, make_run_id, summary_row
from pj_studies.stats import clustered_share_interval, wilson_interval
from pj_studies.store import StudyStore

TIMING_COLUMNS = ["wall_time_s"]
"""Columns that measure this machine, not the run: left out when results are compared."""


def tiny_design(**kw) -> studies.GridDesign:
    from pj_core.params import ControllerParams

    options = {"sizes": (1, 2), "densities": (0.1,), "runs": 3, "max_steps": 200,
               "params": ControllerParams().to_dict()}
    options.update(kw)
    return studies.swarm_design(**options)


def fake_summary(task: RunTask, outcome: str, reached: int | None = None) -> dict:
    """A twin summary as `Twin.run` would give it, without simulating."""
    reached = 2 if outcome == "success" else (0 if reached is None else reached)
    havs = [{"lengths": [4.0, 3.0 + i], "radius": 4.0 + i, "reached": reached if i == 0 else 2,
             "distance": 50.0 + task.seed, "avg_speed": 3.0 + 0.1 * i, "path_deviation": 1.0 + 0.01 * task.seed}
            for i in range(task.n_havs)]
    affected = sum(h["reached"] < 2 for h in havs) / task.n_havs if outcome != "success" else 0.0
    return {"outcome": outcome, "steps": 100 + task.seed, "dt": 0.05, "sim_time_s": 5.0, "wall_time_s": 0.001,
            "real_time_factor": 5000.0, "jackknife_events": 0, "collision_events": 0, "chain_collision_events": 0,
            "replans": 1, "recheck_fallbacks": 0, "affected_fraction": affected, "world": {}, "scenario": "fake",
            "seed": task.seed, "havs": havs}


def fake_execute_by_seed(task: RunTask) -> dict:
    """Seeds cycle through success, deadlock, livelock."""
    return summary_row(task, fake_summary(task, ("success", "deadlock", "livelock")[task.seed % 3]))


def fake_execute_raising_for_seed_1(task: RunTask) -> dict:
    if task.seed == 1:
        raise RuntimeError(f"boom in {task.run_id}")
    return fake_execute_by_seed(task)


def fake_execute_killing_its_worker(task: RunTask) -> dict:
    """SIGKILLs its own process for seed 1: once if PJ_TEST_KILL_ONCE names a marker file, else always."""
    if task.seed == 1:
        marker = os.environ.get("PJ_TEST_KILL_ONCE")
        if marker is None or not Path(marker).exists():
            if marker is not None:
                Path(marker).touch()
            os.kill(os.getpid(), signal.SIGKILL)
    return fake_execute_by_seed(task)


def fake_execute_evade_weight_3_succeeds(task: RunTask) -> dict:
    """Every run fails except with evade.weight = 3 (and n_phi = 3 deadlocks less: livelocks instead)."""
    if task.params["evade"]["weight"] == 3.0:
        outcome = "success"
    elif task.params["grid"]["n_phi"] == 3:
        outcome = "livelock"
    else:
        outcome = "deadlock" if task.seed % 2 else "livelock"
    return summary_row(task, fake_summary(task, outcome))


def fake_execute_optimum_moves_with_more_seeds(task: RunTask) -> dict:
    """evade.weight = 3 succeeds on seeds 0-1 only, 4 on every seed but 0, the rest deadlock: with 2
    scenarios the optimum is 3, with 4 it is 4."""
    weight = task.params["evade"]["weight"]
    ok = (weight == 3.0 and task.seed < 2) or (weight == 4.0 and task.seed > 0)
    return summary_row(task, fake_summary(task, "success" if ok else "deadlock"))


def fake_execute_all_but_seed_0_succeed(task: RunTask) -> dict:
    return summary_row(task, fake_summary(task, "deadlock" if task.seed == 0 else "success"))


def fake_execute_seed_1_overlaps(task: RunTask) -> dict:
    summary = fake_summary(task, "success")
    summary["collision_events"] = int(task.seed == 1)
    return summary_row(task, summary)


def results(folder: Path) -> pd.DataFrame:
    runs = load_study(folder).runs
    return runs.drop(columns=TIMING_COLUMNS).sort_values("run_id").reset_index(drop=True)


def part_files(folder: Path) -> list[Path]:
    return sorted((folder / "runs").glob("*/*.parquet"))


# --- run ids and designs ------------------------------------------------------------------------------


def test_run_ids_are_stable_and_name_the_study_the_cell_and_the_seed():
    assert make_run_id("swarm", grid_cell(5, 0.10), 42) == "swarm/n5-rho0.10/seed00042"
    assert grid_cell(3, 0.125) == "n3-rho0.125"
    first, second = tiny_design().tasks(), tiny_design().tasks()
    assert [t.run_id for t in first] == [t.run_id for t in second]
    assert first[0].run_id == "swarm/n1-rho0.10/seed00000"


def test_the_default_designs_have_the_papers_run_counts():
    swarm = studies.swarm_design(params={})
    assert len({t.run_id for t in swarm.tasks()}) == 15_000
    assert len(studies.avoid_jack_design(params={}).tasks()) == 5_000
    params = studies.params_design()
    assert len(params.tasks()) + params.runs == 3_700  # 36 parameter sets, then the tuned one
    assert dict(params.candidates)["grid.n_v"] == (2, 3, 5, 7, 9)
    assert dict(params.candidates)["progress.period"] == (8, 11, 15, 22, 30)
    assert dict(params.candidates)["evade.weight"] == (1.0, 1.5, 2.0, 3.0, 4.0)


def test_a_run_executes_in_the_twin_and_gives_one_row_per_run():
    task = tiny_design(sizes=(1,), runs=1, max_steps=50).tasks()[0]
    row = execute_task(task)
    assert row["run_id"] == task.run_id and row["outcome"] == "livelock" and row["steps"] == 50
    assert len(row["hav_reached"]) == 1 and row["error"] is None


# --- the runner ---------------------------------------------------------------------------------------


def test_a_tiny_study_writes_one_part_per_run(tmp_path):
    design = tiny_design()
    outcome = run_study(design, tmp_path, workers=1, progress=False, log=lambda _: None)
    assert outcome.missing == 0 and outcome.results[0].ran == 6
    parts = part_files(tmp_path)
    assert len(parts) == len(design.tasks())
    store = StudyStore(tmp_path)
    assert store.done_ids("swarm") == {t.run_id for t in design.tasks()}
    for part in parts:
        row = pd.read_parquet(part)
        assert len(row) == 1 and row["run_id"][0] == f"swarm/{part.parent.name}/{part.stem}"


def test_rerunning_a_finished_study_skips_every_run(tmp_path):
    design = tiny_design()
    run_study(design, tmp_path, workers=1, progress=False, execute=fake_execute_by_seed, log=lambda _: None)
    stamps = {p: p.stat().st_mtime_ns for p in part_files(tmp_path)}
    again = run_study(design, tmp_path, workers=1, progress=False, execute=fake_execute_by_seed, log=lambda _: None)
    assert again.results[0].ran == 0 and again.results[0].done_before == 6
    assert {p: p.stat().st_mtime_ns for p in part_files(tmp_path)} == stamps


def test_more_runs_later_extend_the_same_study(tmp_path):
    run_study(tiny_design(runs=2), tmp_path, workers=1, progress=False, execute=fake_execute_by_seed,
              log=lambda _: None)
    more = run_study(tiny_design(runs=3), tmp_path, workers=1, progress=False, execute=fake_execute_by_seed,
                     log=lambda _: None)
    assert more.results[0].ran == 2 and len(part_files(tmp_path)) == 6


def test_a_run_that_raises_is_recorded_and_the_others_finish(tmp_path):
    design = tiny_design()
    outcome = run_study(design, tmp_path, workers=1, progress=False, execute=fake_execute_raising_for_seed_1,
                        log=lambda _: None)
    assert outcome.missing == 0
    runs = load_study(tmp_path).runs.set_index("run_id")
    errors = runs[runs["outcome"] == "error"]
    assert sorted(errors.index) == ["swarm/n1-rho0.10/seed00001", "swarm/n2-rho0.10/seed00001"]
    assert errors["error"].str.startswith("RuntimeError: boom in swarm/").all()
    assert (runs.drop(errors.index)["outcome"] != "error").all()
    retried = run_study(design, tmp_path, workers=1, progress=False, retry_errors=True,
                        execute=fake_execute_by_seed, log=lambda _: None)
    assert retried.results[0].ran == 2
    assert (load_study(tmp_path).runs["outcome"] != "error").all()


def test_a_killed_pool_worker_costs_only_its_runs_in_flight(tmp_path, monkeypatch):
    monkeypatch.setenv("PJ_TEST_KILL_ONCE", str(tmp_path / "killed-once"))
    design = tiny_design()
    outcome = run_study(design, tmp_path / "study", workers=2, progress=False,
                        execute=fake_execute_killing_its_worker, log=lambda _: None)
    assert (tmp_path / "killed-once").exists() and outcome.results[0].pool_restarts >= 1
    assert outcome.missing == 0
    runs = results(tmp_path / "study")
    assert len(runs) == 6 and runs["run_id"].is_unique and (runs["outcome"] != "error").all()


def test_a_run_that_always_kills_its_worker_is_recorded_as_an_error(tmp_path, monkeypatch):
    monkeypatch.delenv("PJ_TEST_KILL_ONCE", raising=False)
    outcome = run_study(tiny_design(sizes=(1,)), tmp_path, workers=2, progress=False,
                        execute=fake_execute_killing_its_worker, log=lambda _: None)
    assert outcome.missing == 0
    runs = load_study(tmp_path).runs.set_index("run_id")
    assert runs.loc["swarm/n1-rho0.10/seed00001", "error"] == WORKER_DIED
    assert list(runs["outcome"]) == ["success", "error", "livelock"]


def test_a_study_killed_partway_resumes_to_the_results_of_an_uninterrupted_one(tmp_path):
    args = ["study", "swarm", "--sizes", "1,2", "--densities", "0.1", "--runs", "6", "--max-steps", "300",
            "--workers", "1", "--no-progress"]
    killed = tmp_path / "killed"
    command = [sys.executable, "-c", "import sys; from pj_app.cli import main; sys.exit(main(sys.argv[1:]))",
               *args, "--out", str(killed)]
    process = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    try:
        deadline = time.monotonic() + 60
        while len(part_files(killed)) < 3 and process.poll() is None and time.monotonic() < deadline:
            time.sleep(0.02)
    finally:
        os.killpg(process.pid, signal.SIGKILL)
        process.wait()
    done_at_kill = len(part_files(killed))
    assert 3 <= done_at_kill < 12, "the study should have been killed partway"
    assert main([*args, "--out", str(killed)]) == 0
    assert main([*args, "--out", str(tmp_path / "whole")]) == 0
    resumed, whole = results(killed), results(tmp_path / "whole")
    assert len(resumed) == 12 and resumed["run_id"].is_unique
    pd.testing.assert_frame_equal(resumed, whole)


# --- the params study -----------------------------------------------------------------------------------


def params_rows(design, outcomes: dict) -> pd.DataFrame:
    """Rows of a first phase where `outcomes[(parameter, value)]` lists the outcomes of its runs."""
    rows = []
    for (parameter, value), values in outcomes.items():
        rows += [{"parameter": parameter, "value": value, "seed": k, "outcome": o} for k, o in enumerate(values)]
    return pd.DataFrame(rows)


def test_the_params_study_picks_the_value_with_fewest_failures_then_fewest_deadlocks_then_the_baseline():
    design = studies.params_design(["evade.weight", "evade.band", "grid.n_phi"], runs=3)
    s, d, l = "success", "deadlock", "livelock"  # noqa: E741
    rows = params_rows(design, {
        ("baseline", None): [s, d, l],
        ("evade.weight", 1.0): [d, d, l], ("evade.weight", 1.5): [s, d, d], ("evade.weight", 3.0): [s, s, l],
        ("evade.weight", 4.0): [s, s, d],
        ("evade.band", 5.0): [s, l, l], ("evade.band", 7.5): [s, d, l], ("evade.band", 15.0): [d, d, s],
        ("evade.band", 20.0): [s, s, d, ][:3],
        ("grid.n_phi", 3): [s, d, l], ("grid.n_phi", 7): [s, d, l], ("grid.n_phi", 9): [d, d, s],
    })
    optima = studies.pick_optima(rows, design)
    chosen = dict(optima.loc[optima["selected"], ["parameter", "value"]].itertuples(index=False))
    assert chosen == {"evade.weight": 3.0, "evade.band": 20.0, "grid.n_phi": 5.0}
    paired = optima.set_index(["parameter", "value"])
    assert paired.loc[("evade.weight", 3.0), ["fixed", "broke"]].tolist() == [1, 0]  # seed 1: d -> s
    assert paired.loc[("evade.weight", 1.0), ["fixed", "broke"]].tolist() == [0, 1]  # seed 0: s -> d
    assert paired.loc[("evade.band", 10.0), ["fixed", "broke", "p_paired"]].tolist() == [0, 0, 1.0]  # baseline
    assert optima.groupby("parameter")["selected"].sum().eq(1).all()
    tuned = studies.tuned_params(optima, design)
    assert tuned.evade.weight == 3.0 and tuned.evade.band == 20.0 and tuned.grid.n_phi == 5


def test_a_params_study_reported_partway_picks_no_value_for_a_parameter_whose_runs_are_missing(tmp_path):
    design = studies.params_design(["evade.weight", "grid.n_phi"], runs=2, max_steps=100)
    tasks = [t for t in design.tasks() if t.parameter != "grid.n_phi" or t.value == 3.0]  # n_phi 7, 9 not run
    store = StudyStore(tmp_path)
    store.prepare()
    store.check_or_write_manifest("params", design.identity(), design.runs)
    for task in tasks:
        store.write_row(fake_execute_evade_weight_3_succeeds(task))
    report = write_report(tmp_path, figures=False)
    optima = pd.read_csv(tmp_path / "report" / "optima.csv")
    decided = optima.groupby("parameter")["selected"].sum()
    assert decided["evade.weight"] == 1 and decided["grid.n_phi"] == 0  # no value wins for having no runs
    assert not optima.loc[optima["parameter"] == "grid.n_phi", "complete"].any()
    assert "evade.weight=3 (not final: 1 parameter still lacks runs" in report.text
    assert "undecided: 4 of 8 runs so far" in report.text


def test_more_scenarios_that_move_the_optimum_rerun_the_tuned_set_under_new_run_ids(tmp_path):
    design = studies.params_design(["evade.weight"], runs=2, max_steps=100)
    first = run_study(design, tmp_path, workers=1, progress=False, log=lambda _: None,
                      execute=fake_execute_optimum_moves_with_more_seeds)
    assert first.tuned.evade.weight == 3.0
    extended = run_study(dataclasses.replace(design, runs=4), tmp_path, workers=1, progress=False,
                         log=lambda _: None, execute=fake_execute_optimum_moves_with_more_seeds)
    assert extended.tuned.evade.weight == 4.0 and extended.missing == 0
    assert extended.results[0].done_before == 5 * 2 and extended.results[1].ran == 4  # nothing reused
    tuned = load_study(tmp_path).runs.query("parameter == 'tuned'")
    assert len(tuned) == 4 and tuned["cell"].nunique() == 1 and tuned["cell"].iloc[0] == studies.tuned_cell(
        extended.tuned)
    assert studies.tuned_cell(first.tuned) != studies.tuned_cell(extended.tuned)
    assert (tuned["outcome"] == "deadlock").sum() == 1  # seed 0 with weight 4: the new set really ran


def test_the_params_study_saves_the_tuned_set_as_a_loadable_preset(tmp_path, capsys):
    from pj_core.params import load_preset

    preset = tmp_path / "my-tuned.json"
    design = studies.params_design(["evade.weight", "grid.n_phi"], runs=2, max_steps=100)
    outcome = run_study(design, tmp_path / "study", workers=1, progress=False, preset_paths=[preset],
                        execute=fake_execute_evade_weight_3_succeeds, log=lambda _: None)
    assert outcome.missing == 0 and outcome.tuned.evade.weight == 3.0 and outcome.tuned.grid.n_phi == 3
    loaded = load_preset(preset)
    assert loaded == outcome.tuned and "evade.weight=3" in preset.read_text()
    runs = load_study(tmp_path / "study").runs
    assert len(runs) == (1 + 4 + 3 + 1) * 2 and (runs.loc[runs["parameter"] == "tuned", "outcome"] == "success").all()
    report = write_report(tmp_path / "study")
    assert (tmp_path / "study" / "report" / "params.png").stat().st_size > 10_000
    assert "evade.weight=3" in report.text
    assert "evade.weight=3: fixed 2, broke 0, p = 0.5" in report.text  # the baseline failed both scenarios
    assert "final (tuned) set: 2 vs 0 of 2 completed; fixed 2, broke 0" in report.text


def test_a_quick_params_study_writes_its_preset_into_its_folder_and_not_into_the_package(tmp_path):
    from pj_core.params import PRESET_DIR

    shipped = {p.name: p.read_bytes() for p in PRESET_DIR.glob("*.json")}
    assert main(["study", "params", "--parameters", "grid.n_phi", "--runs", "1", "--havs", "1", "--max-steps", "30",
                 "--workers", "1", "--no-progress", "--out", str(tmp_path / "p")]) == 0
    assert (tmp_path / "p" / "tuned.json").is_file()
    assert {p.name: p.read_bytes() for p in PRESET_DIR.glob("*.json")} == shipped


def test_a_params_out_that_is_a_folder_is_refused_before_any_run(tmp_path, capsys):
    code = main(["study", "params", "--parameters", "grid.n_phi", "--runs", "1", "--havs", "1", "--max-steps", "30",
                 "--workers", "1", "--no-progress", "--out", str(tmp_path / "p"), "--params-out", str(tmp_path)])
    assert code == 2 and "--params-out" in capsys.readouterr().err
    assert not (tmp_path / "p").exists()


# --- the report ------------------------------------------------------------------------------------------


def test_wilson_intervals_have_their_textbook_values():
    low, high = wilson_interval(5, 10)
    assert low == pytest.approx(0.2366, abs=1e-4) and high == pytest.approx(0.7634, abs=1e-4)
    low, high = wilson_interval(0, 10)
    assert low == pytest.approx(0.0, abs=1e-12) and high == pytest.approx(0.2775, abs=1e-4)
    share, low, high = clustered_share_interval([0.0, 0.5, 0.0, 1.0], [2, 2, 2, 2])
    assert share == pytest.approx(0.375) and low < share < high


def test_the_report_writes_tables_and_png_figures(tmp_path, capsys):
    design = tiny_design(sizes=(2, 3), densities=(0.1, 0.2), runs=6)
    run_study(design, tmp_path, workers=1, progress=False, execute=fake_execute_by_seed, log=lambda _: None)
    assert main(["report", str(tmp_path)]) == 0
    printed = capsys.readouterr().out
    assert "24 of 24 runs finished" in printed and "success %" in printed
    cells = pd.read_csv(tmp_path / "report" / "cells.csv")
    assert len(cells) == 4 and (cells["runs"] == 6).all()
    assert cells["success"].tolist() == pytest.approx([1 / 3] * 4)
    # per run one of N_H HAVs is stranded in a failed run: HAV-level deadlock share = 1/3 · 1/N_H
    assert cells["hav_deadlock"].tolist() == pytest.approx([1 / 6, 1 / 6, 1 / 9, 1 / 9])
    assert cells["affected_in_deadlocked"].tolist() == pytest.approx([1 / 2, 1 / 2, 1 / 3, 1 / 3])
    # the stranded reading: its three HAV-level shares add up to 1, its intervals hold its means
    stranded = cells[["hav_stranded_success", "hav_stranded_deadlock", "hav_stranded_livelock"]].sum(axis=1)
    assert stranded.tolist() == pytest.approx([1.0] * 4)
    for outcome in ("deadlock", "livelock"):
        mean, low, high = (cells[f"stranded_in_{outcome}ed{s}"] for s in ("", "_lo", "_hi"))
        assert ((low <= mean) & (mean <= high)).all()
    claims = pd.read_csv(tmp_path / "report" / "paper_claims.csv")
    assert len(claims) == 18 and set(claims["verdict"]) <= {"holds", "does not hold", "not shown", "undecided"}
    assert "statement by statement" in printed
    havs = pd.read_parquet(tmp_path / "report" / "havs.parquet")
    assert len(havs) == 6 * 2 * 2 + 6 * 3 * 2
    for name in ("outcomes", "failures", "path_deviation", "avg_speed"):
        assert (tmp_path / "report" / f"{name}.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_the_avoid_jack_report_compares_with_the_papers_table(tmp_path, capsys):
    assert main(["study", "avoid-jack", "--runs", "2", "--max-steps", "100", "--workers", "1", "--no-progress",
                 "--out", str(tmp_path)]) == 0
    assert main(["report", str(tmp_path)]) == 0
    printed = capsys.readouterr().out
    assert "Comparison to Avoid-Jack" in printed and "83.4" in printed
    comparison = pd.read_csv(tmp_path / "report" / "comparison.csv")
    assert comparison["n_havs"].tolist() == [1, 2] and (tmp_path / "report" / "completion.png").exists()


# --- bad input ------------------------------------------------------------------------------------------


def free_port() -> int:
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return sock.getsockname()[1]


@pytest.mark.parametrize(("extra", "message"), [
    (["swarm", "--sizes", ""], "--sizes is empty"),
    (["swarm", "--sizes", "2,x"], "--sizes must be a comma-separated list of ints"),
    (["swarm", "--densities", "0.1,1.5"], "density ρ must be in (0, 1); got 1.5"),
    (["avoid-jack", "--density", "0"], "density ρ must be in (0, 1); got 0.0"),
    (["swarm", "--runs", "0"], "--runs must be an integer in [1, "),
    (["swarm", "--params", "no-such-preset"], "unknown preset 'no-such-preset'"),
    (["params", "--parameters", "evade.nothing"], "unknown parameter 'evade.nothing'"),
])
def test_bad_study_options_give_one_line_errors(tmp_path, capsys, extra, message):
    assert main(["study", *extra, "--out", str(tmp_path / "out"), "--workers", "1"]) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1 and err.startswith("pj study: error: ")


def test_an_unknown_study_name_is_refused_by_argparse(tmp_path, capsys):
    with pytest.raises(SystemExit) as exit_info:
        main(["study", "swarms", "--out", str(tmp_path)])
    assert exit_info.value.code == 2
    assert "invalid choice: 'swarms'" in capsys.readouterr().err


def test_an_unwritable_output_folder_gives_a_one_line_error(tmp_path, capsys):
    blocker = tmp_path / "a-file"
    blocker.write_text("not a folder")
    assert main(["study", "swarm", "--out", str(blocker / "study"), "--workers", "1"]) == 2
    err = capsys.readouterr().err
    assert "cannot write to output folder" in err and err.count("\n") == 1


def test_an_unreachable_scheduler_gives_a_one_line_error(tmp_path, capsys):
    address = f"tcp://127.0.0.1:{free_port()}"
    assert main(["study", "swarm", "--runs", "1", "--out", str(tmp_path), "--scheduler", address,
                 "--scheduler-timeout", "1"]) == 2
    err = capsys.readouterr().err
    assert f"cannot reach the Dask scheduler at '{address}' within 1 s" in err and err.count("\n") == 1


def test_a_different_design_in_the_same_folder_is_refused(tmp_path, capsys):
    base = ["study", "swarm", "--sizes", "1", "--densities", "0.1", "--runs", "1", "--max-steps", "20",
            "--workers", "1", "--no-progress", "--out", str(tmp_path)]
    assert main(base) == 0
    capsys.readouterr()
    assert main([*base, "--max-steps", "30"]) == 2
    err = capsys.readouterr().err
    assert "different design (differs in: max_steps)" in err and err.count("\n") == 1
    assert main(["study", "avoid-jack", "--out", str(tmp_path), "--workers", "1"]) == 2
    assert "holds a 'swarm' study, not 'avoid-jack'" in capsys.readouterr().err


def test_a_report_of_a_folder_that_is_no_study_gives_a_one_line_error(tmp_path, capsys):
    assert main(["report", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert "is not a study folder" in err and err.count("\n") == 1


def test_a_hav_is_stranded_only_if_it_does_not_stand_at_the_current_goal():
    from pj_studies.tables import _stranded_fraction

    assert _stranded_fraction([1, 1, 0, 0]) == 0.5  # stuck before the second hand-out: two at goal 0
    assert _stranded_fraction([2, 1, 1, 2]) == 0.5  # second stage: two done, two not at goal 1
    assert _stranded_fraction([0, 0]) == 1.0


def test_two_parameter_sets_on_the_same_scenarios_are_compared_scenario_by_scenario(tmp_path, capsys):
    run_study(tiny_design(runs=6), tmp_path / "ref", workers=1, progress=False, log=lambda _: None,
              execute=fake_execute_by_seed)  # seeds 0..5: s d l s d l
    run_study(tiny_design(runs=6, params_name="other"), tmp_path / "new", workers=1, progress=False,
              log=lambda _: None, execute=fake_execute_all_but_seed_0_succeed)  # d s s s s s
    assert main(["report", str(tmp_path / "new"), "--no-figures", "--against", str(tmp_path / "ref")]) == 0
    table = pd.read_csv(tmp_path / "new" / "report" / "against.csv")
    assert len(table) == 2 and (table["paired_runs"] == 6).all()  # N_H = 1 and 2
    row = table.iloc[0]
    # Seeds 1, 2, 4, 5 failed in the reference and complete here; seed 0 is the reverse.
    assert (row.reference_success, row.success, row.fixed, row.broke) == (2, 5, 4, 1)
    assert row.p_paired == pytest.approx(0.375)  # 2 · P(X ≤ 1), X ~ Bin(5, 1/2) = 2 · 6/32
    assert "fixed 4, broke 1, McNemar p = 0.38" in capsys.readouterr().out


def test_studies_whose_equal_seeds_are_different_scenarios_are_not_paired(tmp_path, capsys):
    from pj_studies.paired import compare_studies

    run_study(tiny_design(runs=2), tmp_path / "a", workers=1, progress=False, log=lambda _: None,
              execute=fake_execute_by_seed)
    run_study(tiny_design(runs=2, world="plane"), tmp_path / "b", workers=1, progress=False, log=lambda _: None,
              execute=fake_execute_by_seed)
    with pytest.raises(ValueError, match="differ in world"):
        compare_studies(tmp_path / "a", tmp_path / "b")
    run_study(tiny_design(runs=2, densities=(0.2,)), tmp_path / "c", workers=1, progress=False,
              log=lambda _: None, execute=fake_execute_by_seed)
    with pytest.raises(ValueError, match="share no cell"):
        compare_studies(tmp_path / "a", tmp_path / "c")
    run_study(tiny_design(runs=2, seed_base=100), tmp_path / "d", workers=1, progress=False,
              log=lambda _: None, execute=fake_execute_by_seed)  # same cells, other seeds: nothing to pair
    with pytest.raises(ValueError, match="share no cell and seed"):
        compare_studies(tmp_path / "a", tmp_path / "d")


def test_a_single_run_with_an_overlap_among_many_is_counted_not_rounded_away(tmp_path):
    run_study(tiny_design(sizes=(2,), runs=300), tmp_path, workers=1, progress=False, log=lambda _: None,
              execute=fake_execute_seed_1_overlaps)
    report = write_report(tmp_path, figures=False)
    assert report.cells["collision_run_count"].tolist() == [1]
    assert "0/1/0" in report.text  # jackknife / footprint overlap / chain collision runs; 1/300 is "0.3 %"


def test_the_params_figure_names_each_parameter_by_its_symbol_and_unit_from_the_params_docstrings():
    from pj_studies.figures import parameter_label

    assert parameter_label("evade.lookahead") == ("$d_{evade}^{LA}$", "m")
    assert parameter_label("progress.period") == ("$N_{prog}$", "steps")
    assert parameter_label("evade.weight") == ("$w_{evade}$", "")
    labels = [parameter_label(path) for path in studies.DEFAULT_PARAMETERS]
    assert all(symbol.startswith("$") for symbol, _ in labels)  # none falls back to its code name


def test_a_grid_runs_seed_by_seed_through_all_cells_so_a_stopped_study_is_balanced():
    design = studies.swarm_design(sizes=(2, 20), densities=(0.05, 0.25), runs=3, params={})
    tasks = design.tasks()
    cells = {(t.n_havs, t.density) for t in tasks}
    assert len(tasks) == 12 and len(cells) == 4
    for k in range(3):  # each block of four tasks is one seed in every cell, the hardest cell included
        block = tasks[4 * k: 4 * k + 4]
        assert {(t.n_havs, t.density) for t in block} == cells and {t.seed for t in block} == {k}
