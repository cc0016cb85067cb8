"""The comparison harness: one scenario in up to three simulators, and how far their runs diverge.

The simulators and the compared pairs are `pj_mujoco.harness.simulators`' (twin, actuated, physics; the pairs
twin_physics, actuated_physics, twin_actuated). All use the same controller type and parameters and produce the
same trace format.

Per HAV and pair (A, B) (`per_pair`; `pj_core.divergence` explains each measure and its bias):

    split_step                      first control step at which the runs decide differently (`decision_split`:
                                    one evades and the other not, one has arrived or is on another goal, or their
                                    speed commands differ; −1: never); before it both take the same decisions
    mean_error_before_split_m,      time-aligned rear-axle distance up to the split: what the simulators
    max_error_before_split_m        themselves do differently while the controller does the same
    frechet_before_split_m          equal-arc Fréchet distance up to the split (shape alone: no start-up lag)
    frechet_m                       equal-arc Fréchet distance of the whole runs
    hausdorff_m                     directed Hausdorff distance from the path that got less far to the other
    arrival_delay_s                 t_B − t_A of the arrival at the last goal both reached
    overshoot_difference_m          B's rest overshoot minus A's at that goal
    outcome_agree                   both runs end the same way (success, deadlock, livelock, diverged)
    events_agree, first_event_a/b   both have the same safety events (kind and other HAV); the first of each

Per HAV and simulator (`per_hav`): goals reached, rest overshoot past each goal (max), and the counts of
jackknife, footprint and chain events. The time series (`divergence`): time-aligned position and heading
error per pair. Shape is compared at equal arc length: before the split a time window would measure the
start-up lag v²/(2a) instead (docs/comparison.md).
"""

from __future__ import annotations

import contextlib
import math
from collections.abc import Iterator, Sequence
from concurrent.futures import Executor
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pandas as pd

import pj_kernels
from pj_core import divergence
from pj_core.clocks import Clocks
from pj_core.events import SAFETY_EVENTS, Event, EventKind, Outcome
from pj_core.params import ControllerParams, GridParams
from pj_core.protocol import ControllerSpec
from pj_core.run import RunParams, RunResult
from pj_core.scenario import Scenario
from pj_mujoco.harness import simulators as registry
from pj_mujoco.harness.simulators import PAIRS, pair_name
from pj_mujoco.model.vehicle_spec import VehicleSpec
from pj_mujoco.params import COMPARISON_RUN, PhysicsParams
from pj_mujoco.sim.scene import PhysicsDiverged


@dataclass
class Comparison:
    """The runs and what the harness measured on them."""

    scenario: Scenario
    runs: dict[str, RunResult]
    """Simulator name -> its run (a physics run that blew up: the part before it did)."""
    per_pair: pd.DataFrame
    per_hav: pd.DataFrame
    divergence: pd.DataFrame
    """Time series per HAV: t, hav, and per pair {pair}_position_error_m, {pair}_heading_error_deg."""
    errors: dict[str, str] = field(default_factory=dict)
    """Simulator name -> why it stopped early (PhysicsDiverged)."""
    settings: dict[str, Any] = field(default_factory=dict)

    @property
    def twin(self) -> RunResult:
        return self.runs["twin"]

    @property
    def physics(self) -> RunResult:
        return self.runs["physics"]

    @property
    def physics_error(self) -> str | None:
        return self.errors.get("physics")

    def outcome(self, simulator: str) -> Outcome:
        """How a simulator's run ended; diverged where the physics blew up."""
        return Outcome.DIVERGED if simulator in self.errors else self.runs[simulator].outcome

    def outcomes(self) -> dict[str, str]:
        return {name: self.outcome(name).value for name in self.runs}

    def run_summary(self) -> dict[str, Any]:
        """One row for the whole run (the sweep's table): outcomes, event counts, per pair median and max."""
        row: dict[str, Any] = {**self.settings}
        for name, run in self.runs.items():
            row[f"{name}_outcome"] = self.outcome(name).value
            row[f"{name}_steps"] = run.summary["steps"]
            for kind in SAFETY_EVENTS:
                row[f"{name}_{kind}_events"] = run.summary[kind.summary_key]
        if "physics" in self.runs:
            row["physics_real_time_factor"] = self.physics.summary["real_time_factor"]
        for pair, group in self.per_pair.groupby("pair", sort=False):
            for column in ("mean_error_before_split_m", "max_error_before_split_m", "frechet_before_split_m",
                           "frechet_m", "hausdorff_m", "arrival_delay_s"):
                values = group[column].to_numpy(dtype=float)
                finite = values[np.isfinite(values)]
                row[f"{pair}_{column.removesuffix('_m').removesuffix('_s')}_median"] = (
                    float(np.median(finite)) if len(finite) else math.nan)
                row[f"{pair}_{column.removesuffix('_m').removesuffix('_s')}_max"] = (
                    float(finite.max()) if len(finite) else math.nan)
            split = group["split_step"].to_numpy()
            row[f"{pair}_first_split_step"] = int(split[split >= 0].min()) if (split >= 0).any() else -1
            row[f"{pair}_outcome_agree"] = bool(group["outcome_agree"].iloc[0])
            row[f"{pair}_events_agree"] = bool(group["events_agree"].all())
        return row


# --- one HAV's view of a run -----------------------------------------------------------------------


def _per_hav_trace(trace: dict[str, np.ndarray], hav: int) -> dict[str, np.ndarray]:
    rows = trace["hav"] == hav
    return {name: values[rows] for name, values in trace.items()}


def _arrivals(result: RunResult, hav: int) -> dict[int, int]:
    """Goal index -> control step of one HAV's arrival."""
    return {event.goal: event.step for event in result.events if event.kind is EventKind.ARRIVAL and event.hav == hav}


def _safety_events(result: RunResult, hav: int) -> list[Event]:
    return [event for event in result.events if event.kind.is_safety and event.involves(hav)]


def event_text(event: Event | None, hav: int) -> str:
    """"footprint@374 (with 2)" as seen from `hav`, or "" for none."""
    if event is None:
        return ""
    other = event.partner(hav)
    return f"{event.kind.value}@{event.step}" + ("" if other is None else f" (with {other})")


def _event_kinds(events: Sequence[Event], hav: int) -> list[tuple[str, int | None]]:
    """(kind, other HAV) of each event, sorted: what must agree between two runs (steps may differ)."""
    kinds = [(event.kind.value, event.partner(hav)) for event in events]
    return sorted(kinds, key=lambda k: (k[0], -1 if k[1] is None else k[1]))


@dataclass(frozen=True)
class _Track:
    """One HAV in one run: path (K, 2), headings (K,), the discrete decisions per step (evading, arrived, goal
    index, speed command v [m/s], steering command φ [rad], a new path planned), arrivals, safety events."""

    path: np.ndarray
    heading: np.ndarray
    evading: np.ndarray
    arrived: np.ndarray
    goal: np.ndarray
    speed: np.ndarray
    steering: np.ndarray
    replanned: np.ndarray
    arrivals: dict[int, int]
    events: list[Event]


def _track(result: RunResult, hav: int) -> _Track:
    rows = _per_hav_trace(result.trace, hav)
    replanned = np.zeros(len(rows["step"]), dtype=bool)
    steps = [event.step for event in result.events if event.kind is EventKind.REPLAN and event.hav == hav]
    replanned[[step for step in steps if step < len(replanned)]] = True
    return _Track(np.column_stack([rows["x"], rows["y"]]), rows["theta_0"], rows["evading"], rows["arrived"],
                  rows["goal"], rows["v"], rows["phi"], replanned, _arrivals(result, hav), _safety_events(result, hav))


STEERING_CELLS = 1.0
"""How many upsampled steering cells two steering commands may lie apart and still be the same decision: the
paper's controller executes the argmax of a 20 × 40 upsampled map, so its steering moves in cells of
2 φ^max / (n_φ^int − 1) (2.56° by default); one cell is pure pursuit steering continuously on slightly different
states, more is the argmax jumping to another bin (docs/comparison.md, `tools/split_rule.py`, training seeds)."""


def _steering_threshold(grid: GridParams, cells: float) -> float:
    """`cells` upsampled steering cells 2 φ^max / (n_φ^int − 1) [rad], plus 1e-9 rad so that a difference of
    exactly that many cells does not split."""
    return cells * 2 * grid.phi_max / (grid.n_phi_int - 1) + 1e-9


@dataclass(frozen=True)
class SplitRule:
    """When two runs of one HAV decide differently (`decision_split`): every discrete decision of the controller.

    speed     [m/s]  speed commands further apart than this (the grid's speeds are 1 m/s apart)
    steering  [rad]  steering commands further apart than this: the context map's argmax jumped to another of
                     its bins, not pure pursuit noise (inf: the steering is left out); `SplitRule.of(grid)` sets
                     it to STEERING_CELLS upsampled cells
    replans   -      a new Dubins path planned in one run and not in the other
    """

    speed: float = 1e-6
    steering: float = _steering_threshold(GridParams(), STEERING_CELLS)
    replans: bool = True

    @classmethod
    def of(cls, grid: GridParams, cells: float = STEERING_CELLS) -> SplitRule:
        """The rule for a controller grid: the steering threshold `cells` upsampled steering cells."""
        return cls(steering=_steering_threshold(grid, cells))

    def __post_init__(self) -> None:
        for name in ("speed", "steering"):
            value = getattr(self, name)
            if not (isinstance(value, int | float) and value > 0):
                raise ValueError(f"SplitRule.{name} must be > 0 (inf: left out); got {value!r}")


DECISIONS_BEFORE_STEERING = SplitRule(steering=math.inf, replans=False)
"""The rule before the steering and the replans counted: evading, arrival, goal and speed only (kept to compare
the before-split errors of both rules, docs/comparison.md)."""


def decision_split(a: _Track, b: _Track, rule: SplitRule = SplitRule()) -> int | None:
    """First control step at which the two runs of one HAV decide differently, or None: one evades and the other
    not, one has arrived (or is on another goal) and the other not, the speed commands differ by more than
    `rule.speed`, the steering commands by more than `rule.steering`, or one replanned and the other not."""
    n = min(len(a.evading), len(b.evading)) - 1  # the last row is the final state, not a decision
    if n <= 0:
        return None
    differs = ((a.evading[:n] != b.evading[:n]) | (a.arrived[:n] != b.arrived[:n]) | (a.goal[:n] != b.goal[:n])
               | (np.abs(a.speed[:n] - b.speed[:n]) > rule.speed))
    if math.isfinite(rule.steering):
        differs |= np.abs(a.steering[:n] - b.steering[:n]) > rule.steering
    if rule.replans:
        differs |= a.replanned[:n] != b.replanned[:n]
    first = np.flatnonzero(differs)
    return int(first[0]) if len(first) else None


@dataclass(frozen=True)
class _RunView:
    """One run seen per HAV, extracted once: its tracks, and the step each goal set was handed out at (every HAV
    had arrived there; goal index -> step)."""

    tracks: list[_Track]
    stage_ends: dict[int, int]


def _view(result: RunResult, n_havs: int) -> _RunView:
    tracks = [_track(result, i) for i in range(n_havs)]
    arrivals = [track.arrivals for track in tracks]
    ends = {k: max(a[k] for a in arrivals) for k in arrivals[0] if all(k in a for a in arrivals)}
    return _RunView(tracks, ends)


def _overshoot(track: _Track, goal_index: int, goals: np.ndarray, ends: dict[int, int]) -> float:
    """Rest overshoot past goal `goal_index`; NaN where the HAV never came to rest there (the last to arrive)."""
    step = track.arrivals.get(goal_index)
    if step is None or step >= len(track.path):
        return math.nan
    return divergence.rest_overshoot(track.path, step, goals[goal_index], end=ends.get(goal_index))


# --- the measures -----------------------------------------------------------------------------------


def measure_pair(scenario: Scenario, a: _RunView, b: _RunView, names: tuple[str, str], dt: float,
                 outcomes: tuple[str, str], rule: SplitRule = SplitRule()) -> tuple[list[dict[str, Any]], pd.DataFrame]:
    """(rows per HAV, time series) of run B against run A."""
    rows, series = [], []
    pair = pair_name(*names)
    goals = scenario.goals
    ends_a, ends_b = a.stage_ends, b.stage_ends
    for i, hav in enumerate(scenario.havs):
        ta, tb = a.tracks[i], b.tracks[i]
        error = divergence.time_aligned_error(ta.path, tb.path)
        heading = divergence.heading_error(ta.heading, tb.heading)
        first = decision_split(ta, tb, rule)
        split = len(error) if first is None else max(first, 2)
        shorter, longer = sorted((ta.path, tb.path), key=lambda p: divergence.arc_length(p)[-1])
        common_goals = sorted(set(ta.arrivals) & set(tb.arrivals))
        last = common_goals[-1] if common_goals else None
        kinds_a, kinds_b = _event_kinds(ta.events, i), _event_kinds(tb.events, i)
        rows.append({
            "hav": i,
            "name": hav.name,
            "preset": hav.preset,
            "pair": pair,
            "split_step": -1 if first is None else first,
            "mean_error_before_split_m": float(error[:split].mean()),
            "max_error_before_split_m": float(error[:split].max()),
            "frechet_before_split_m": divergence.equal_arc_frechet(ta.path[:split], tb.path[:split]),
            "frechet_m": divergence.equal_arc_frechet(ta.path, tb.path),
            "hausdorff_m": divergence.directed_hausdorff(shorter, longer),
            "mean_error_m": float(error.mean()),
            "arrival_delay_s": math.nan if last is None else (tb.arrivals[last] - ta.arrivals[last]) * dt,
            "overshoot_difference_m": math.nan if last is None else (
                _overshoot(tb, last, goals[i], ends_b) - _overshoot(ta, last, goals[i], ends_a)),
            "outcome_agree": outcomes[0] == outcomes[1],
            "events_agree": kinds_a == kinds_b,
            "first_event_a": event_text(ta.events[0] if ta.events else None, i),
            "first_event_b": event_text(tb.events[0] if tb.events else None, i),
        })
        series.append(pd.DataFrame({"t": np.arange(len(error)) * dt, "hav": i,
                                    f"{pair}_position_error_m": error,
                                    f"{pair}_heading_error_deg": np.degrees(heading)}))
    return rows, pd.concat(series, ignore_index=True)


def measure_two_runs(scenario: Scenario, a: RunResult, b: RunResult, names: tuple[str, str], dt: float,
                     outcomes: tuple[str, str], rule: SplitRule = SplitRule()) -> pd.DataFrame:
    """The per-HAV rows of run B measured against run A (`per_pair`'s columns), for two runs of one scenario's HAVs
    that no Comparison holds together (a run against the same simulator's run from a moved start)."""
    rows, _ = measure_pair(scenario, _view(a, scenario.n_havs), _view(b, scenario.n_havs), names, dt, outcomes,
                           rule)
    return pd.DataFrame(rows)


def measure_runs(scenario: Scenario, runs: dict[str, RunResult], dt: float, outcomes: dict[str, str],
                 rule: SplitRule = SplitRule()):
    """(per_hav, per_pair, divergence) of a set of runs of one scenario."""
    per_hav = []
    goals = scenario.goals
    views = {name: _view(run, scenario.n_havs) for name, run in runs.items()}
    for i, hav in enumerate(scenario.havs):
        row: dict[str, Any] = {"hav": i, "name": hav.name, "preset": hav.preset}
        for name, run in runs.items():
            track, ends = views[name].tracks[i], views[name].stage_ends
            row[f"{name}_reached"] = run.summary["havs"][i]["reached"]
            overshoots = [v for k in sorted(track.arrivals) if np.isfinite(v := _overshoot(track, k, goals[i], ends))]
            row[f"{name}_overshoot_m"] = max(overshoots) if overshoots else math.nan
            for kind in SAFETY_EVENTS:
                row[f"{name}_{kind}_events"] = sum(1 for event in track.events if event.kind is kind)
        per_hav.append(row)
    pair_rows, series = [], None
    for a, b in PAIRS:
        if a in runs and b in runs:
            rows, frame = measure_pair(scenario, views[a], views[b], (a, b), dt, (outcomes[a], outcomes[b]), rule)
            pair_rows += rows
            series = frame if series is None else series.merge(frame, on=["t", "hav"], how="outer")
    series = series.sort_values(["hav", "t"], ignore_index=True) if series is not None else pd.DataFrame()
    return pd.DataFrame(per_hav), pd.DataFrame(pair_rows), series


# --- running it --------------------------------------------------------------------------------------


def simulate(simulator: str, scenario: Scenario, params: ControllerParams, run: RunParams, physics: PhysicsParams,
             context_hav: int | None = None, on_step=None, controller: ControllerSpec | None = None,
             on_scene=None, specs: Sequence[VehicleSpec] | None = None) -> tuple[RunResult, str | None]:
    """One simulator's run of `scenario`: (result, error), error being why a physics run stopped early
    (PhysicsDiverged; the result is then the part before it) or None. A top-level function, so that an
    Executor can run it in another process (`compare` for the arguments; on_scene is called with a physical
    simulator before it runs)."""
    pj_kernels.install()  # also in a worker process
    try:
        built = registry.build(simulator, scenario, params, run, physics, controller=controller, specs=specs)
        if on_scene is not None and registry.simulator(simulator).physical:
            on_scene(built)
        return built.run(context_hav=context_hav, on_step=on_step), None
    except PhysicsDiverged as diverged:
        return diverged.partial, str(diverged)


def _comparison(scenario: Scenario, params: ControllerParams, physics: PhysicsParams,
                finished: dict[str, tuple[RunResult, str | None]], controller: ControllerSpec | None) -> Comparison:
    """The Comparison of finished runs {simulator: (result, error)}, in the registry's order."""
    runs = {name: finished[name][0] for name in registry.NAMES if name in finished}
    errors = {name: finished[name][1] for name in runs if finished[name][1] is not None}
    outcomes = {name: (Outcome.DIVERGED if name in errors else result.outcome) for name, result in runs.items()}
    per_hav, per_pair, series = measure_runs(scenario, runs, params.dt, outcomes, SplitRule.of(params.grid))
    settings = {"acceleration": physics.acceleration, "steering_rate": physics.steering_rate,
                "timestep": physics.timestep, "controller": "PreventJack" if controller is None else controller.path}
    return Comparison(scenario, runs, per_pair, per_hav, series, errors, settings)


def compare(scenario: Scenario, params: ControllerParams | None = None, run: RunParams | None = None,
            physics: PhysicsParams | None = None, context_hav: int | None = 0, twin: RunResult | None = None,
            on_step=None, simulators: Sequence[str] = registry.NAMES, progress=None,
            controller: ControllerSpec | None = None, on_scene=None,
            specs: Sequence[VehicleSpec] | None = None, executor: Executor | None = None) -> Comparison:
    """Run `scenario` in the named simulators and measure every pair of them.

    twin: a finished ideal-twin run to reuse (the sweep runs the twin once). A physics run that blows up is
    compared up to where it stopped; `errors["physics"]` says why and its outcome is diverged.
    on_step(simulator, k, decision): called after every control step's decision; progress(simulator): a
    context manager that yields such a callback for one simulator's run (the CLI's progress bars).
    The compiled kernels are installed first (`pj_kernels.install()`; PJ_KERNELS picks the path).
    controller: None = PreventJack with `params`, or a controller by import path (`pj_core.protocol`), the same
    in every simulator.
    on_scene(scene): called with the `PhysicsScene` before it runs (a video attaches to its model and data).
    specs: the physical vehicles of the physics run, one per HAV (default: each HAV's preset). Both twins keep
    the HAVs' presets (their identified actuators and limits): a spec that differs from its preset is a real
    vehicle that differs from the nominal one the kinematic side assumes (the validity map).
    executor: where the simulators run (`compare_settings`): None = one after the other in this process;
    a process pool runs them side by side (the same results bit for bit; on_step, progress and on_scene
    need None).
    """
    pj_kernels.install()  # the measures' Fréchet distance; `simulate` installs them where the runs go
    return next(compare_settings(scenario, params, run, [physics or PhysicsParams()], context_hav=context_hav,
                                 twin=twin, on_step=on_step, simulators=simulators, progress=progress,
                                 controller=controller, on_scene=on_scene, specs=specs, executor=executor))


def compare_settings(scenario: Scenario, params: ControllerParams | None, run: RunParams | None,
                     settings: Sequence[PhysicsParams], *, context_hav: int | None = 0,
                     twin: RunResult | None = None, on_step=None, simulators: Sequence[str] = registry.NAMES,
                     progress=None, controller: ControllerSpec | None = None, on_scene=None,
                     specs: Sequence[VehicleSpec] | None = None,
                     executor: Executor | None = None) -> Iterator[Comparison]:
    """`compare` for each PhysicsParams of `settings` (the sweep), the ideal twin run once for all of them;
    yields one Comparison per setting, in order.

    With an executor every run of every setting is submitted at the first `next` (they are independent),
    and each Comparison is measured here once its runs are back; runs, outcomes and measures are those of
    the serial loop (executor None) bit for bit.
    """
    registry.check_names(simulators, "compare: simulators", at_least=2)
    if executor is not None and (on_step is not None or progress is not None or on_scene is not None):
        raise ValueError("compare: on_step, progress and on_scene need executor=None (the runs go to other "
                         "processes)")
    params, run = params or ControllerParams(), run or COMPARISON_RUN
    settings = list(settings)
    if not settings:
        raise ValueError("compare_settings needs at least one PhysicsParams; got none")
    for physics in settings:  # clocks that do not fit are refused before any simulator runs
        Clocks(params.dt, physics.timestep, physics.sample_rate)
    jobs = [("twin", 0)] if "twin" in simulators and twin is None else []
    jobs += [(name, k) for k in range(len(settings)) for name in registry.NAMES
             if name in simulators and name != "twin"]

    def serial(name: str, k: int) -> tuple[RunResult, str | None]:
        with (progress(name) if progress is not None else contextlib.nullcontext(None)) as tick:
            def step(i, decision, _name=name, _tick=tick):
                if on_step is not None:
                    on_step(_name, i, decision)
                if _tick is not None:
                    _tick(i, decision)

            return simulate(name, scenario, params, run, settings[k], context_hav, step, controller, on_scene, specs)

    futures = {} if executor is None else {
        job: executor.submit(simulate, job[0], scenario, params, run, settings[job[1]], context_hav, None, controller,
                             None, specs)
        for job in jobs}

    def result(job):
        return serial(*job) if executor is None else futures[job].result()

    twin_run = (twin, None) if twin is not None else result(("twin", 0)) if ("twin", 0) in jobs else None
    for k, physics in enumerate(settings):
        finished = {name: result((name, k)) for name in registry.NAMES if name != "twin" and (name, k) in jobs}
        if twin_run is not None:
            finished["twin"] = twin_run
        yield _comparison(scenario, params, physics, finished, controller)
