"""The run judge, the same for every simulator: goals, arrival, safety events, outcome, trace.

A HAV whose rear axle is within `arrival_distance` of its goal with heading within `arrival_heading` has
arrived: it stands still and stays an obstacle. When all HAVs have arrived, all get their next goal. A
run ends in

    success   every HAV reached every goal
    deadlock  in one step nobody moved (no HAV covered more than STANDSTILL_DISTANCE = 1 mm), some HAV
              has not arrived, and every HAV that has not arrived has all its moving (v > 0) grid actions
              blocked
    livelock  the step cap was reached

The trace (`RunResult.trace`) has one row per (step, HAV), the state before the step and the command
executed from it; the last step's row holds the final state with NaN commands. Besides the contract
columns it has `phi_goal` (φ_C, the goal attraction's steering) and `evading` (an evasive decision, see
`pj_core.controller.Decision`). It is a dict of equal-length numpy columns (pj_core stays numpy/scipy
only): ``pandas.DataFrame(result.trace)`` makes it a table.

A simulator owns a `FleetState`, asks a `RunMonitor` what the fleet observes before each control step,
hands it the decision, and lets it judge the state after the step (`pj_core.twin`, `pj_mujoco.sim.scene`).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from pj_core import budget, kernel_seam, metrics
from pj_core.checks import is_finite_number, is_integer, require
from pj_core.controller import Decision, Observation
from pj_core.events import SAFETY_EVENTS, Event, EventKind, Outcome
from pj_core.params import ControllerParams
from pj_core.scenario import Scenario
from pj_core.vehicle import MAX_TRAILERS, articulation, pad_lengths, wrap_angle

MAX_STEPS = 1_000_000
"""Largest step cap: 14 h of driving at 20 Hz, 50x the paper's longest cap (20,000)."""


STANDSTILL_DISTANCE = 1e-3
"""[m] A HAV that covers no more than this in a step did not move (the deadlock rule)."""


@dataclass(frozen=True)
class RunParams:
    """How a run is judged and how long it may last (any simulator).

    max_steps         [steps]  step cap; reaching it is a livelock (10,000 or 20,000 in the paper); at most
                               MAX_STEPS
    arrival_distance  [m]      rear axle within this distance of the goal position
    arrival_heading   [rad]    truck heading within this angle of the goal heading
    """

    max_steps: int = 10_000
    arrival_distance: float = 1.0
    arrival_heading: float = math.radians(15.0)

    def __post_init__(self) -> None:
        require(is_integer(self.max_steps)
                and 1 <= self.max_steps <= MAX_STEPS, "RunParams", "max_steps", self.max_steps,
                f"an integer in [1, {MAX_STEPS}]")
        require(is_finite_number(self.arrival_distance) and self.arrival_distance > 0, "RunParams",
                "arrival_distance", self.arrival_distance, "> 0 m")
        require(is_finite_number(self.arrival_heading) and 0 < self.arrival_heading <= math.pi, "RunParams",
                "arrival_heading", self.arrival_heading, "in (0, π] rad")


@dataclass
class RunResult:
    """Outcome, summary (the JSON contract of `pj twin --json`) and trace of one run."""

    summary: dict[str, Any]
    trace: dict[str, np.ndarray]
    events: list[Event] = field(default_factory=list)
    paths: list[dict[str, Any]] = field(default_factory=list)
    """Each planned Dubins path: {"step", "hav", "xy": (M, 2)} (only with a trace)."""
    context_maps: dict[str, Any] | None = None
    """Merged maps over time: {"hav", "steps", "speeds", "steerings", "filtered", "blocked"} of the run's
    `context_hav` ((T, n_v, n_φ) each), and "fleet_filtered", "fleet_blocked" (T, H, n_v, n_φ) of every HAV."""

    @property
    def outcome(self) -> Outcome:
        return Outcome(self.summary["outcome"])


class FleetState:
    """Positions and headings of a fleet, padded to the longest HAV (mutable, owned by a simulator)."""

    def __init__(self, scenario: Scenario):
        havs = scenario.havs
        self.n_segments = np.array([len(h.geometry.lengths) for h in havs])
        width = int(self.n_segments.max())
        self.lengths, self.valid = pad_lengths([h.geometry for h in havs], n_trailers=width - 1)
        self.rear_axle = np.array([h.start[:2] for h in havs], dtype=float)
        self.headings = np.repeat(np.array([h.start[2] for h in havs], dtype=float)[:, None], width, axis=1)


class RunMonitor:
    """Judges one run for any simulator: goals, arrival, safety events, outcome, trace and summary.

    A simulator calls `observe` before each control step, `record` with the decision, and `judge` with
    the state after the step; `judge` returns the outcome once the run is over (None while it goes on).
    The twin and the MuJoCo scene share it, so both are judged by the same rules.
    """

    def __init__(self, scenario: Scenario, params: ControllerParams, run: RunParams, record_trace: bool = True,
                 context_hav: int | None = None):
        self.scenario, self.params, self.run_params = scenario, params, run
        self.world = scenario.world
        n = len(scenario.havs)
        self.goals = np.array([h.goals for h in scenario.havs], dtype=float)  # (H, G, 3)
        self.radii = np.array([h.geometry.collision_radius for h in scenario.havs])
        self.stage = 0
        self.arrived = np.zeros(n, dtype=bool)
        self.reached = np.zeros(n, dtype=int)
        self.distance = np.zeros(n)
        self.driving_time = np.zeros(n)
        self.jackknifed = np.zeros(n, dtype=bool)
        self.was_blocked = np.zeros(n, dtype=bool)
        self.overlapping: set[tuple[int, int]] = set()
        self.chained: set[tuple[int, int]] = set()
        self.counts = dict.fromkeys((*EventKind, "rechecks"), 0)
        """Events booked per kind, and the re-check fallbacks."""
        self.events: list[Event] = []
        self.record_trace = record_trace
        width = 1 + scenario.max_trailers
        budget.check_run(n, width, params, run.max_steps, record_trace, scenario)
        self.log = _TraceLog(run.max_steps + 1 if record_trace else 1, n, width)
        self.context_hav = context_hav
        self.context_steps: list[int] = []
        self.context_filtered: list[np.ndarray] = []
        self.context_blocked: list[np.ndarray] = []
        self.paths: list[dict[str, Any]] = []
        self.steps = 0
        self.final_state: FleetState | None = None
        """The state `result` was given: the run's last state (the environments' last observation)."""
        self.outcome = Outcome.LIVELOCK
        self.kernels = kernel_seam.kernels()
        """The compiled kernels that judge the state (the same tests), None = numpy (PJ_KERNELS)."""
        self._pairs: np.ndarray | None = None
        self._events: np.ndarray | None = None
        self.started = time.perf_counter()

    @property
    def wants_maps(self) -> bool:
        return self.context_hav is not None

    def observe(self, state: FleetState) -> Observation:
        """What the fleet observes now: positions, headings, current goals, who still drives."""
        n = len(self.arrived)
        return Observation(state.rear_axle.copy(), state.headings.copy(), self.goals[:, self.stage],
                           np.full(n, self.stage), ~self.arrived)

    def record(self, step: int, state: FleetState, decision: Decision, controller) -> None:
        """Log the state and the decision taken from it (controller: any of `pj_core.protocol`; its planned paths
        are logged when it has `followers`)."""
        if self.record_trace:
            self.log.record(state, decision.speed, decision.steering, self.stage, self.arrived,
                            decision.goal_steering, decision.evading)
        # (each count and event list behind a count: most steps have none of them)
        if np.count_nonzero(decision.replanned):
            self.counts[EventKind.REPLAN] += int(decision.replanned.sum())
            followers = getattr(controller, "followers", None)
            for i in np.flatnonzero(decision.replanned):
                self.events.append(Event(step, int(i), EventKind.REPLAN))
                follower = followers[i] if followers is not None else None
                if self.record_trace and follower is not None:
                    self.paths.append({"step": step, "hav": int(i), "xy": follower.samples[::5, :2].copy()})
        if np.count_nonzero(decision.rechecked_failed):
            self.counts["rechecks"] += int(decision.rechecked_failed.sum())
        if np.count_nonzero(decision.moving_blocked):
            for i in np.flatnonzero(decision.moving_blocked & ~self.was_blocked):
                self.counts[EventKind.BLOCKED] += 1
                self.events.append(Event(step, int(i), EventKind.BLOCKED))
        self.was_blocked = decision.moving_blocked
        if self.wants_maps and decision.maps:
            self.context_steps.append(step)
            self.context_filtered.append(decision.filtered.copy())  # every HAV's: (H, n_v, n_φ)
            self.context_blocked.append(decision.blocked.copy())

    def judge(self, step: int, state: FleetState, decision: Decision, driven) -> str | None:
        """Book the step that led to `state` (driven: (H,) distance [m] each HAV covered in it)."""
        if self.kernels is not None:
            return self._judge_compiled(step, state, decision, driven)
        dt, limit, world = self.params.dt, self.params.jackknife.limit, self.world
        self.steps = step
        self.distance += driven
        self.driving_time += np.where(self.arrived, 0.0, dt)

        # Safety: jackknife onsets, footprint and chain overlap onsets.
        now_jackknifed = ((np.abs(articulation(state.headings)) > limit) & state.valid).any(axis=1)
        for i in np.flatnonzero(now_jackknifed & ~self.jackknifed):
            self._book(Event(step, int(i), EventKind.JACKKNIFE))
        self.jackknifed = now_jackknifed
        self._book_overlaps(step, state, metrics.overlapping_pairs(state.rear_axle, self.radii, world))

        # Arrival and the next goal.
        goal = self.goals[:, self.stage]
        to_goal = world.distance(state.rear_axle, goal[:, :2])
        heading_error = np.abs(wrap_angle(state.headings[:, 0] - goal[:, 2]))
        newly = ~self.arrived & (to_goal <= self.run_params.arrival_distance) & (
            heading_error <= self.run_params.arrival_heading)
        for i in np.flatnonzero(newly):
            self._book(Event(step, int(i), EventKind.ARRIVAL, goal=self.stage))
        self.arrived |= newly
        self.reached += newly
        return self._next_goal_or_end(decision, bool((np.asarray(driven) > STANDSTILL_DISTANCE).any()))

    def _judge_compiled(self, step: int, state: FleetState, decision: Decision, driven) -> str | None:
        """`judge` with its arithmetic in one compiled kernel (pj_kernels.kernels.judge): the same bookings."""
        world, n = self.world, len(self.arrived)
        self.steps = step
        if self._pairs is None:
            self._pairs = np.empty((n * (n - 1) // 2, 2), dtype=np.int64)
            self._events = np.empty((2, n), dtype=np.int64)
        onsets, n_pairs, arrivals, moved, all_arrived = self.kernels.judge(
            state.rear_axle, state.headings, state.valid, self.radii, self.goals, self.stage,
            self.params.jackknife.limit, world.is_torus, float(world.size) if world.is_torus else 1.0,
            self.run_params.arrival_distance, self.run_params.arrival_heading, np.asarray(driven, dtype=float),
            self.params.dt, STANDSTILL_DISTANCE, self.distance, self.driving_time, self.arrived, self.reached,
            self.jackknifed, self._events, self._pairs)
        for i in self._events[0, :onsets].tolist():
            self._book(Event(step, i, EventKind.JACKKNIFE))
        if n_pairs or self.overlapping:
            self._book_overlaps(step, state, set(map(tuple, self._pairs[:n_pairs].tolist())))
        for i in self._events[1, :arrivals].tolist():
            self._book(Event(step, i, EventKind.ARRIVAL, goal=self.stage))
        return self._next_goal_or_end(decision, moved, all_arrived)

    def _book_overlaps(self, step: int, state: FleetState, pairs: set[tuple[int, int]]) -> None:
        """Footprint overlap onsets, then chain (eq. 6) overlap onsets among the overlapping pairs."""
        world = self.world
        for pair in sorted(pairs - self.overlapping):
            self._book(Event(step, pair[0], EventKind.FOOTPRINT, other=pair[1]))
        self.overlapping = pairs
        chains = metrics.chain_pairs(pairs, state.rear_axle, state.headings, state.lengths,
                                     state.n_segments, world) if pairs else set()
        for pair in sorted(chains - self.chained):
            self._book(Event(step, pair[0], EventKind.CHAIN, other=pair[1]))
        self.chained = chains

    def _book(self, event: Event) -> None:
        self.counts[event.kind] += 1
        self.events.append(event)

    def _next_goal_or_end(self, decision: Decision, moved: bool, all_arrived: bool | None = None) -> str | None:
        """After the arrivals: the next goal for all, success, deadlock or None (the run goes on)."""
        if self.arrived.all() if all_arrived is None else all_arrived:
            if self.stage + 1 < self.goals.shape[1]:
                self.stage += 1
                self.arrived[:] = False
                return None
            self.outcome = Outcome.SUCCESS
            return self.outcome
        # Deadlock on physical motion: nobody moved more than STANDSTILL_DISTANCE (in the ideal twin the
        # same as every command v = 0: a moving command covers at least v^max / (n_v^int − 1) · Δt).
        if not moved and decision.moving_blocked[~self.arrived].all():
            self.outcome = Outcome.DEADLOCK
            return self.outcome
        return None

    def result(self, state: FleetState, controller, extra: dict[str, Any] | None = None) -> RunResult:
        """The run's summary (the `pj twin --json` contract), trace and events (controller: any of
        `pj_core.protocol`; without `initial_path_lengths` the path deviation is None)."""
        self.final_state = state
        wall = time.perf_counter() - self.started
        n = len(self.arrived)
        if self.record_trace:
            nan = np.full(n, np.nan)
            self.log.record(state, nan, nan, self.stage, self.arrived, nan, np.zeros(n, dtype=bool))
        scenario, dt, step = self.scenario, self.params.dt, self.steps
        initial = getattr(controller, "initial_path_lengths", None) or [{} for _ in range(n)]
        planned = np.array([sum(lengths.values()) if lengths else np.nan for lengths in initial])
        avg_speed = metrics.average_speed(self.distance, self.driving_time)
        deviation = metrics.path_deviation(self.distance, planned)
        complete = self.reached >= self.goals.shape[1]
        summary = {
            "outcome": self.outcome.value,
            "steps": step,
            "dt": dt,
            "sim_time_s": step * dt,
            "wall_time_s": wall,
            "real_time_factor": step * dt / wall if wall > 0 else math.inf,
            **{kind.summary_key: self.counts[kind] for kind in (*SAFETY_EVENTS, EventKind.REPLAN)},
            "recheck_fallbacks": self.counts["rechecks"],
            EventKind.BLOCKED.summary_key: self.counts[EventKind.BLOCKED],
            "affected_fraction": 0.0 if self.outcome == Outcome.SUCCESS else float(np.mean(~complete)),
            "world": self.world.to_dict(),
            "scenario": scenario.name,
            "seed": scenario.seed,
            "havs": [
                {
                    "lengths": list(hav.geometry.lengths),
                    "radius": hav.geometry.collision_radius,
                    "reached": int(self.reached[i]),
                    "distance": float(self.distance[i]),
                    "avg_speed": _finite_or_none(avg_speed[i]),
                    "path_deviation": _finite_or_none(deviation[i]),
                }
                for i, hav in enumerate(scenario.havs)
            ],
            **(extra or {}),
        }
        trace = self.log.frame(self.world, state.n_segments, dt) if self.record_trace else {}
        context = None
        if self.context_steps and hasattr(controller, "grid"):
            grid = controller.grid
            fleet_filtered, fleet_blocked = np.array(self.context_filtered), np.array(self.context_blocked)
            i = self.context_hav
            context = {"hav": i, "steps": np.array(self.context_steps), "speeds": grid.speeds,
                       "steerings": grid.steerings, "filtered": fleet_filtered[:, i], "blocked": fleet_blocked[:, i],
                       "fleet_filtered": fleet_filtered, "fleet_blocked": fleet_blocked}
        return RunResult(summary=summary, trace=trace, events=self.events, paths=self.paths, context_maps=context)


def _finite_or_none(value) -> float | None:
    return float(value) if np.isfinite(value) else None


class _TraceLog:
    """Preallocated per-step arrays, turned into the trace DataFrame at the end of a run."""

    def __init__(self, capacity: int, n: int, width: int):
        self.rows = 0
        self.xy = np.empty((capacity, n, 2))
        self.headings = np.empty((capacity, n, width))
        self.command = np.empty((capacity, n, 2))
        self.goal = np.empty((capacity, n), dtype=np.int16)
        self.arrived = np.empty((capacity, n), dtype=bool)
        self.goal_steering = np.empty((capacity, n))
        self.evading = np.empty((capacity, n), dtype=bool)

    def record(self, state: FleetState, speed, steering, stage, arrived, goal_steering, evading) -> None:
        k = self.rows
        self.goal_steering[k], self.evading[k] = goal_steering, evading
        self.xy[k] = state.rear_axle
        self.headings[k] = state.headings
        self.command[k, :, 0], self.command[k, :, 1] = speed, steering
        self.goal[k] = stage
        self.arrived[k] = arrived
        self.rows += 1

    def frame(self, world, n_segments, dt: float) -> dict[str, np.ndarray]:
        k = self.rows
        steps, n = k, self.xy.shape[1]
        xy = world.wrap(self.xy[:k]).reshape(-1, 2)
        columns: dict[str, Any] = {
            "step": np.repeat(np.arange(steps, dtype=np.int64), n),
            "hav": np.tile(np.arange(n, dtype=np.int64), steps),
        }
        columns["t"] = columns["step"] * dt
        columns["x"], columns["y"] = xy[:, 0], xy[:, 1]
        headings = self.headings[:k]
        for j in range(MAX_TRAILERS + 1):
            if j < headings.shape[2]:
                values = np.where(j < n_segments[None, :], headings[:, :, j], np.nan).reshape(-1)
            else:
                values = np.full(steps * n, np.nan)
            columns[f"theta_{j}"] = values
        columns["v"] = self.command[:k, :, 0].reshape(-1)
        columns["phi"] = self.command[:k, :, 1].reshape(-1)
        columns["goal"] = self.goal[:k].reshape(-1).astype(np.int64)
        columns["arrived"] = self.arrived[:k].reshape(-1)
        columns["phi_goal"] = self.goal_steering[:k].reshape(-1)
        columns["evading"] = self.evading[:k].reshape(-1)
        return columns
