"""The paper's studies as designs: which runs make them up, and (params study) how optima are picked.

    swarm       paper 5.5: N_H ∈ {2,3,5,7,10,20} × ρ ∈ {5,10,15,20,25} %, 500 scenarios per cell, torus,
                20,000-step cap: 15,000 runs
    avoid-jack  paper 5.4: N_H ∈ {1, 2}, 2,500 scenarios each, 10,000-step cap. The paper does not give
                the density; ρ = 12 % (that of its parameter study) is our default
    params      paper 5.2: one parameter at a time from the baseline, the same 100 scenarios of
                5 HAVs at ρ = 12 % for every value, 10,000-step cap; per parameter the value with the fewest
                failures (ties: fewer deadlocks, then the baseline value) goes into the tuned set, which is
                then run once more on the same scenarios ("tuned") and saved as a preset

Seeds: run k of a cell uses scenario seed `seed_base + k`. Every cell of a grid study therefore uses the
seeds seed_base .. seed_base + runs − 1; the scenarios still differ from cell to cell (the torus edge
depends on ρ and the fleet on N_H), but the first HAVs' geometries are shared between sizes (common
random numbers: cell differences are less noisy). In the params study equal seeds are the point: every
parameter set meets the identical 100 scenarios.

Params study candidates (`candidate_values`): n_v ∈ {2, 3, 5, 7, 9} and n_φ ∈ {3, 5, 7, 9} (the paper's);
every other parameter 0.5×, 0.75×, 1.5×, 2× its baseline value (integers rounded, duplicates dropped).
The default parameters (`DEFAULT_PARAMETERS`) are those the paper's figure discusses: progress increment
and period, evade lookahead, exponent, weight and band, collision lookahead. With the two resolutions
that is 1 baseline + 4 + 3 + 7 × 4 = 36 parameter sets, plus the tuned set: 37 × 100 = 3,700 runs, the
paper's count. Any other numeric field (e.g. goal.cross_track_gain) can be named with --parameters.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import Any

from pj_core.checks import is_integer
from pj_studies.runs import RunTask, grid_cell
from pj_studies.stats import paired_outcomes

ABSOLUTE_CANDIDATES = {"grid.n_v": (2, 3, 5, 7, 9), "grid.n_phi": (3, 5, 7, 9)}
"""The paper's context-map resolutions (5.2); these do not scale with the baseline."""

MULTIPLIERS = (0.5, 0.75, 1.5, 2.0)
"""Candidates of every other parameter, as multiples of its baseline value."""

DEFAULT_PARAMETERS = ("grid.n_v", "grid.n_phi", "progress.increment", "progress.period", "evade.lookahead",
                      "evade.exponent", "evade.weight", "evade.band", "collision.lookahead")

PAPER_AVOID_JACK = {1: {"prevent_jack": 1.000, "avoid_jack": 0.834}, 2: {"prevent_jack": 0.732, "avoid_jack": 0.651}}
"""Task completion in the paper's Table "Comparison to Avoid-Jack"."""


def parse_list(text: str, kind: type, option: str) -> tuple:
    """'2,3,5' -> (2, 3, 5); a clear ValueError for an empty list or a bad item."""
    items = [item.strip() for item in str(text).split(",")]
    if not any(items):
        raise ValueError(f"{option} is empty; give a comma-separated list, e.g. {option} 2,3,5")
    if not all(items):
        raise ValueError(f"{option} has an empty item: {text!r}; give a comma-separated list, e.g. {option} 2,3,5")
    try:
        values = tuple(kind(item) for item in items)
    except ValueError:
        raise ValueError(f"{option} must be a comma-separated list of {kind.__name__}s; got {text!r}") from None
    if len(set(values)) != len(values):
        raise ValueError(f"{option} lists a value twice: {text!r}")
    return values


def check_sizes(sizes: Iterable[int], option: str = "--sizes") -> tuple[int, ...]:
    sizes = tuple(sizes)
    if not sizes:
        raise ValueError(f"{option} is empty; give swarm sizes N_H, e.g. {option} 2,3,5")
    for n in sizes:
        if not (isinstance(n, int) and n >= 1):
            raise ValueError(f"swarm size N_H must be an integer >= 1; got {n!r} in {option}")
    return sizes


def check_densities(densities: Iterable[float], option: str = "--densities") -> tuple[float, ...]:
    densities = tuple(float(d) for d in densities)
    if not densities:
        raise ValueError(f"{option} is empty; give densities ρ in (0, 1), e.g. {option} 0.05,0.10")
    for d in densities:
        if not (0.0 < d < 1.0):
            raise ValueError(f"density ρ must be in (0, 1); got {d!r} in {option}")
    return densities


def _check_positive_int(value: int, option: str, high: int | None = None) -> int:
    if not (is_integer(value) and value >= 1 and (high is None or value <= high)):
        allowed = ">= 1" if high is None else f"in [1, {high}]"
        raise ValueError(f"{option} must be an integer {allowed}; got {value!r}")
    return value


MAX_STUDY_RUNS = 1_000_000
"""Most runs one study may name (66x the paper's 15,000-run swarm study): its tasks are listed in memory."""


def _check_runs(cells: int, runs: int, seed_base: int, max_steps: int) -> None:
    """--runs, --seed-base (seeds seed_base .. seed_base + runs − 1 fit a part's int64) and --max-steps."""
    from pj_core.run import MAX_STEPS
    from pj_core.scenario_random import MAX_SEED

    _check_positive_int(runs, "--runs", MAX_STUDY_RUNS // max(1, cells))
    _check_positive_int(max_steps, "--max-steps", MAX_STEPS)
    if not (is_integer(seed_base) and 0 <= seed_base <= MAX_SEED - runs + 1):
        raise ValueError(f"--seed-base must be an integer in [0, 2**63 − runs] (seeds up to seed_base + runs − 1 "
                         f"must fit an int64); got {seed_base!r}")


def _check_memory(n_havs: int, params: dict[str, Any], max_steps: int) -> None:
    """The largest run's memory (the longest HAVs the random scenarios draw), before any run starts."""
    from pj_core.budget import check_run
    from pj_core.params import ControllerParams
    from pj_core.vehicle import MAX_TRAILERS

    check_run(n_havs, MAX_TRAILERS + 1, ControllerParams.from_dict(params), max_steps, record_trace=False)


# --- grid studies: swarm and avoid-jack --------------------------------------------------------------


@dataclass(frozen=True)
class GridDesign:
    """N_H × ρ cells, `runs` scenarios each (swarm: paper 5.5; avoid-jack: paper 5.4)."""

    study: str
    sizes: tuple[int, ...]
    densities: tuple[float, ...]
    runs: int
    max_steps: int
    params: dict[str, Any]
    params_name: str = "baseline"
    world: str = "torus"
    seed_base: int = 0
    n_goals: int = 2
    controller: dict[str, Any] | None = None
    """A controller by import path (`pj_core.protocol.ControllerSpec.to_dict()`), None = PreventJack with `params`."""

    def __post_init__(self) -> None:
        check_sizes(self.sizes)
        check_densities(self.densities)
        _check_runs(len(self.sizes) * len(self.densities), self.runs, self.seed_base, self.max_steps)
        _check_memory(max(self.sizes), self.params, self.max_steps)

    def identity(self) -> dict[str, Any]:
        """What makes two invocations the same study (everything but `runs`; no controller key for PreventJack,
        as in the folders written before there was a choice)."""
        data = dataclasses.asdict(self)
        data.pop("runs")
        data.pop("study")
        if data["controller"] is None:
            data.pop("controller")
        return data

    def cells(self) -> list[tuple[int, float]]:
        return [(n, d) for n in self.sizes for d in self.densities]

    def tasks(self) -> list[RunTask]:
        """Seed by seed through all cells, so that a study stopped partway has about as many runs in every cell
        (the 500-run grid spans sessions; its hardest cell is not left for last)."""
        return [RunTask(self.study, grid_cell(n, d), n, d, self.seed_base + k, self.max_steps, self.params,
                        world=self.world, n_goals=self.n_goals, controller=self.controller)
                for k in range(self.runs) for n, d in self.cells()]


@dataclass(frozen=True)
class GridStudy:
    """The paper's size of a grid study: the defaults of `pj study swarm` / `pj study avoid-jack`.

    sizes      N_H values;  densities  ρ values;  runs  scenarios per cell;  max_steps  step cap (livelock beyond)
    """

    sizes: tuple[int, ...]
    densities: tuple[float, ...]
    runs: int
    max_steps: int


SWARM = GridStudy(sizes=(2, 3, 5, 7, 10, 20), densities=(0.05, 0.10, 0.15, 0.20, 0.25), runs=500, max_steps=20_000)
"""Paper 5.5: N_H x ρ, 500 runs per cell, 20,000-step cap (15,000 runs)."""

AVOID_JACK = GridStudy(sizes=(1, 2), densities=(0.12,), runs=2500, max_steps=10_000)
"""Paper 5.4: N_H = 1 and 2, 2,500 runs each; the paper does not give ρ, 12 % is ours."""


def swarm_design(sizes=SWARM.sizes, densities=SWARM.densities, runs=SWARM.runs, max_steps=SWARM.max_steps,
                 **kw) -> GridDesign:
    return GridDesign("swarm", tuple(sizes), tuple(densities), runs, max_steps, **kw)


def avoid_jack_design(density=AVOID_JACK.densities[0], runs=AVOID_JACK.runs, max_steps=AVOID_JACK.max_steps,
                      sizes=AVOID_JACK.sizes, **kw) -> GridDesign:
    return GridDesign("avoid-jack", tuple(sizes), (density,), runs, max_steps, **kw)


# --- the parameter study --------------------------------------------------------------------------


def parameter_value(params, path: str):
    """The value of a dotted field path, e.g. "evade.weight"; ValueError for an unknown or non-numeric one."""
    obj = params
    for part in path.split("."):
        if not dataclasses.is_dataclass(obj) or part not in {f.name for f in dataclasses.fields(obj)}:
            raise ValueError(f"unknown parameter {path!r}; e.g. {', '.join(DEFAULT_PARAMETERS[:4])}")
        obj = getattr(obj, part)
    if isinstance(obj, bool) or not isinstance(obj, int | float):
        raise ValueError(f"parameter {path!r} is not numeric ({obj!r}); it cannot be studied")
    return obj


def candidate_values(path: str, baseline) -> tuple[float | int, ...]:
    """The values of `path` tried in the params study (see the module docstring), baseline included."""
    base = parameter_value(baseline, path)
    if path in ABSOLUTE_CANDIDATES:
        values = set(ABSOLUTE_CANDIDATES[path])
    elif isinstance(base, int):
        values = {max(1, int(round(base * m))) for m in MULTIPLIERS}
    else:
        values = {round(base * m, 12) for m in MULTIPLIERS}
    values.add(base)
    return tuple(sorted(values))


def format_value(value: float) -> str:
    return f"{value:g}" if float(value) == float(f"{value:g}") else repr(float(value))


@dataclass(frozen=True)
class ParamsDesign:
    """One parameter at a time from the baseline (paper 5.2)."""

    candidates: tuple[tuple[str, tuple[float, ...]], ...]
    params: dict[str, Any]
    params_name: str = "baseline"
    runs: int = 100
    n_havs: int = 5
    density: float = 0.12
    max_steps: int = 10_000
    world: str = "torus"
    seed_base: int = 0
    n_goals: int = 2
    study: str = "params"

    def __post_init__(self) -> None:
        check_sizes((self.n_havs,), "--havs")
        check_densities((self.density,), "--density")
        _check_runs(1 + sum(len(values) for _, values in self.candidates), self.runs, self.seed_base, self.max_steps)
        _check_memory(self.n_havs, self.params, self.max_steps)
        if not self.candidates:
            raise ValueError("--parameters is empty; name at least one parameter, e.g. evade.weight")

    def identity(self) -> dict[str, Any]:
        data = dataclasses.asdict(self)
        data.pop("runs")
        data.pop("study")
        return data

    @property
    def baseline(self):
        from pj_core.params import ControllerParams

        return ControllerParams.from_dict(self.params)

    def variants(self) -> list[tuple[str, str, float | None, dict[str, Any]]]:
        """(cell, parameter, value, params dict) of every parameter set of the first phase."""
        baseline = self.baseline
        out = [("baseline", "baseline", None, self.params)]
        for path, values in self.candidates:
            base = parameter_value(baseline, path)
            for value in values:
                if value == base:
                    continue
                typed = int(value) if isinstance(base, int) else float(value)
                out.append((f"{path}={format_value(typed)}", path, float(typed),
                            baseline.replace(path, typed).to_dict()))
        return out

    def _tasks(self, cell: str, parameter: str, value, params: dict[str, Any]) -> list[RunTask]:
        return [RunTask(self.study, cell, self.n_havs, self.density, self.seed_base + k, self.max_steps, params,
                        world=self.world, n_goals=self.n_goals, parameter=parameter, value=value)
                for k in range(self.runs)]

    def tasks(self) -> list[RunTask]:
        """The first phase: the baseline and every candidate value."""
        return [task for variant in self.variants() for task in self._tasks(*variant)]

    def tuned_tasks(self, tuned) -> list[RunTask]:
        """The second phase: the jointly tuned set on the same scenarios.

        The cell name carries a fingerprint of the tuned set (``tuned-1a2b3c4d``): when more scenarios
        (a larger --runs) change the optima, the new tuned set gets new run ids instead of reusing the
        parts of the old one.
        """
        return self._tasks(tuned_cell(tuned), "tuned", None, tuned.to_dict())


def tuned_cell(tuned) -> str:
    """``tuned-`` and the first 8 hex digits of the SHA-256 of the tuned set's canonical JSON."""
    import hashlib
    import json

    canonical = json.dumps(tuned.to_dict(), sort_keys=True, separators=(",", ":"))
    return "tuned-" + hashlib.sha256(canonical.encode()).hexdigest()[:8]


def params_design(parameters: Sequence[str] = DEFAULT_PARAMETERS, params=None, **kw) -> ParamsDesign:
    from pj_core.params import ControllerParams

    params = params or ControllerParams()
    candidates = tuple((path, candidate_values(path, params)) for path in parameters)
    return ParamsDesign(candidates=candidates, params=params.to_dict(), **kw)


def pick_optima(runs, design: ParamsDesign):
    """Per parameter, the candidate with the fewest failures (paper 5.2).

    runs: the first phase's rows (columns parameter, value, seed, outcome; baseline rows have parameter
    "baseline"). Failures are runs that did not succeed (deadlock, livelock, error). Ties go to fewer
    deadlocks, then to the baseline value, then to the value nearest the baseline, then to the smaller.

    Every value meets the baseline's scenarios, so each row also compares it with the baseline scenario by
    scenario (the paper picks by counts alone; this says how much of a difference is noise): fixed, broke
    and p_paired of `pj_studies.stats.paired_outcomes` (the exact McNemar test).
    A parameter is decided only once every one of its values has all `design.runs` runs (a study still
    running, or reported partway, must not pick a value for having no failures yet): until then none of
    its values is selected and its rows have complete = False.
    Returns a DataFrame, one row per (parameter, value), with columns parameter, value, baseline_value,
    runs, failures, deadlocks, livelocks, errors, fixed, broke, p_paired, complete (bool), selected (bool).
    """
    import pandas as pd

    baseline = design.baseline
    base_rows = runs[runs["parameter"] == "baseline"]
    base_outcomes = base_rows.set_index("seed")["outcome"]
    records = []
    for path, values in design.candidates:
        base = parameter_value(baseline, path)
        for value in values:
            rows = base_rows if value == base else runs[(runs["parameter"] == path) &
                                                        (runs["value"] == float(value))]
            outcome = rows["outcome"]
            paired = paired_outcomes(base_outcomes, rows.set_index("seed")["outcome"])
            records.append({
                "parameter": path, "value": float(value), "baseline_value": float(base), "runs": len(rows),
                "failures": int((outcome != "success").sum()), "deadlocks": int((outcome == "deadlock").sum()),
                "livelocks": int((outcome == "livelock").sum()), "errors": int((outcome == "error").sum()),
                "fixed": paired["fixed"], "broke": paired["broke"], "p_paired": paired["p_paired"],
            })
    table = pd.DataFrame.from_records(records)
    table["complete"] = table.groupby("parameter", sort=False)["runs"].transform("min") >= design.runs
    table["selected"] = False
    for _, group in table.groupby("parameter", sort=False):
        if not group["complete"].all():
            continue
        ranked = sorted(group.itertuples(), key=lambda row: (row.failures, row.deadlocks,
                                                             row.value != row.baseline_value,
                                                             abs(row.value - row.baseline_value), row.value))
        table.loc[ranked[0].Index, "selected"] = True
    return table


def tuned_params(optima, design: ParamsDesign):
    """The baseline with every selected value applied (the paper's "final" configuration)."""
    params = design.baseline
    for row in optima[optima["selected"]].itertuples():
        base = parameter_value(params, row.parameter)
        params = params.replace(row.parameter, int(row.value) if isinstance(base, int) else float(row.value))
    return params


def describe_optima(optima) -> str:
    chosen = optima[optima["selected"]]
    changed = [f"{r.parameter}={format_value(r.value)}" for r in chosen.itertuples() if r.value != r.baseline_value]
    text = ", ".join(changed) if changed else "no change from the baseline"
    undecided = optima.loc[~optima["complete"], "parameter"].unique()
    if len(undecided):
        some = "1 parameter still lacks runs and stays" if len(undecided) == 1 else \
            f"{len(undecided)} parameters still lack runs and stay"
        text += f" (not final: {some} at the baseline: {', '.join(undecided)})"
    return text


def design_from_manifest(manifest: dict[str, Any]):
    """The design a study folder's study.json describes."""
    study, data, runs = manifest.get("study"), dict(manifest.get("design", {})), manifest.get("runs")
    if study in ("swarm", "avoid-jack"):
        data["sizes"], data["densities"] = tuple(data["sizes"]), tuple(data["densities"])
        return GridDesign(study=study, runs=runs, **data)
    if study == "params":
        data["candidates"] = tuple((path, tuple(values)) for path, values in data["candidates"])
        return ParamsDesign(runs=runs, **data)
    raise ValueError(f"unknown study {study!r} in the manifest; known: swarm, avoid-jack, params")


def design_tasks(design, store) -> list[RunTask]:
    """Every task of a design as it stands on disk in `store` (a `StudyStore`; params study: with the tuned phase
    when optima exist)."""
    tasks = design.tasks()
    if isinstance(design, ParamsDesign) and not missing_runs(store, tasks):
        rows = store.read_table(columns=["run_id", "parameter", "value", "seed", "outcome"]).to_pandas()
        rows = rows[rows["run_id"].isin({t.run_id for t in tasks})]
        tasks = tasks + design.tuned_tasks(tuned_params(pick_optima(rows, design), design))
    return tasks


def missing_runs(store, tasks) -> int:
    """How many of `tasks` have no part in `store` yet."""
    done = store.done_ids(tasks[0].study) if tasks else set()
    return sum(task.run_id not in done for task in tasks)
