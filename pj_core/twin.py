"""The kinematic twin: a scenario driven by Prevent-Jack with the paper's kinematics (SPEC 5).

At each 20 Hz step every HAV that has not arrived observes the fleet, the controller decides, and the
fleet moves by one exact step of eq. 1-2 (`pj_core.kinematics.step`). A HAV whose rear axle is within
`arrival_distance` of its goal with heading within `arrival_heading` has arrived: it stands still and
stays an obstacle. When all HAVs have arrived, all get their next goal. A run ends in

    success   every HAV reached every goal
    deadlock  in one step nobody moved, some HAV has not arrived, and every HAV that has not arrived has
              all its moving (v > 0) grid actions blocked
    livelock  the step cap was reached

The trace (`RunResult.trace`) has one row per (step, HAV), the state before the step and the command
executed from it; the last step's row holds the final state with NaN commands. It is a dict of equal-length
numpy columns (pj_core stays numpy/scipy only): ``pandas.DataFrame(result.trace)`` makes it a table.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from pj_core import kinematics, metrics
from pj_core.controller import Decision, Observation, PreventJack
from pj_core.params import ControllerParams
from pj_core.scenario import Scenario
from pj_core.vehicle import MAX_TRAILERS, articulation, wrap_angle


@dataclass(frozen=True)
class RunParams:
    """How a twin run is judged and how long it may last.

    max_steps         [steps]  step cap; reaching it is a livelock (10,000 or 20,000 in the paper)
    arrival_distance  [m]      rear axle within this distance of the goal position
    arrival_heading   [rad]    truck heading within this angle of the goal heading
    """

    max_steps: int = 10_000
    arrival_distance: float = 1.0
    arrival_heading: float = math.radians(15.0)

    def __post_init__(self) -> None:
        if not (isinstance(self.max_steps, int) and self.max_steps >= 1):
            raise ValueError(f"RunParams.max_steps must be an integer >= 1; got {self.max_steps!r}")
        if not (math.isfinite(self.arrival_distance) and self.arrival_distance > 0):
            raise ValueError(f"RunParams.arrival_distance must be > 0 m; got {self.arrival_distance!r}")
        if not (0 < self.arrival_heading <= math.pi):
            raise ValueError(f"RunParams.arrival_heading must be in (0, π] rad; got {self.arrival_heading!r}")


@dataclass
class RunResult:
    """Outcome, summary (the JSON contract of `pj twin --json`) and trace of one run."""

    summary: dict[str, Any]
    trace: dict[str, np.ndarray]
    events: list[dict[str, Any]] = field(default_factory=list)

    @property
    def outcome(self) -> str:
        return self.summary["outcome"]


class FleetState:
    """Positions and headings of a fleet, padded to the longest HAV (mutable, owned by a simulator)."""

    def __init__(self, scenario: Scenario):
        havs = scenario.havs
        self.n_segments = np.array([len(h.geometry.lengths) for h in havs])
        width = int(self.n_segments.max())
        self.lengths = np.ones((len(havs), width))
        for i, hav in enumerate(havs):
            self.lengths[i, : self.n_segments[i]] = hav.geometry.lengths
        self.valid = np.arange(1, width)[None, :] < self.n_segments[:, None]
        self.rear_axle = np.array([h.start[:2] for h in havs], dtype=float)
        self.headings = np.repeat(np.array([h.start[2] for h in havs], dtype=float)[:, None], width, axis=1)


class Twin:
    """Runs one scenario in the kinematic twin.

    scenario: HAVs, starts, goals, world; params: controller parameters; run: judging and the step cap.
    """

    def __init__(self, scenario: Scenario, params: ControllerParams | None = None, run: RunParams | None = None):
        self.scenario = scenario
        self.params = params or ControllerParams()
        self.run_params = run or RunParams()
        self.controller = PreventJack([h.geometry for h in scenario.havs], self.params, scenario.world)

    def run(self, on_step=None, record_trace: bool = True) -> RunResult:
        """Simulate until success, deadlock or the step cap.

        on_step(k, decision) is called after each decision; record_trace=False skips the trace (studies).
        """
        scenario, world, dt = self.scenario, self.scenario.world, self.params.dt
        limit = self.params.jackknife.limit
        cap = self.run_params.max_steps
        n = len(scenario.havs)
        goals = np.array([h.goals for h in scenario.havs], dtype=float)  # (H, G, 3)
        n_goals = goals.shape[1]
        radii = np.array([h.geometry.collision_radius for h in scenario.havs])
        state = FleetState(scenario)
        self.controller.reset()

        stage = 0
        arrived = np.zeros(n, dtype=bool)
        reached = np.zeros(n, dtype=int)
        distance = np.zeros(n)
        driving_time = np.zeros(n)
        jackknifed = np.zeros(n, dtype=bool)
        overlapping: set[tuple[int, int]] = set()
        chained: set[tuple[int, int]] = set()
        counts = {"jackknife": 0, "collision": 0, "chain": 0, "replans": 0, "rechecks": 0}
        events: list[dict[str, Any]] = []
        log = _TraceLog(cap + 1 if record_trace else 1, n, state.headings.shape[1])
        outcome = "livelock"
        started = time.perf_counter()

        step = 0
        while True:
            if step >= cap:
                break
            goal_index = np.full(n, stage)
            obs = Observation(state.rear_axle.copy(), state.headings.copy(), goals[:, stage], goal_index,
                              ~arrived)
            decision: Decision = self.controller.decide(obs)
            if on_step is not None:
                on_step(step, decision)
            if record_trace:
                log.record(step, state, decision.speed, decision.steering, stage, arrived)
            counts["replans"] += int(decision.replanned.sum())
            counts["rechecks"] += int(decision.rechecked_failed.sum())
            for i in np.flatnonzero(decision.replanned):
                events.append({"step": step, "hav": int(i), "event": "replan"})

            state.rear_axle, state.headings = kinematics.step(state.rear_axle, state.headings, state.lengths,
                                                              decision.speed, decision.steering, dt)
            distance += decision.speed * dt
            driving_time += np.where(arrived, 0.0, dt)
            step += 1

            # Safety: jackknife onsets, footprint and chain overlap onsets.
            now_jackknifed = ((np.abs(articulation(state.headings)) > limit) & state.valid).any(axis=1)
            for i in np.flatnonzero(now_jackknifed & ~jackknifed):
                counts["jackknife"] += 1
                events.append({"step": step, "hav": int(i), "event": "jackknife"})
            jackknifed = now_jackknifed
            pairs = metrics.overlapping_pairs(state.rear_axle, radii, world)
            for pair in sorted(pairs - overlapping):
                counts["collision"] += 1
                events.append({"step": step, "hav": pair[0], "other": pair[1], "event": "collision"})
            overlapping = pairs
            chains = metrics.chain_pairs(pairs, state.rear_axle, state.headings, state.lengths,
                                         state.n_segments, world) if pairs else set()
            for pair in sorted(chains - chained):
                counts["chain"] += 1
                events.append({"step": step, "hav": pair[0], "other": pair[1], "event": "chain_collision"})
            chained = chains

            # Arrival and the next goal.
            to_goal = world.distance(state.rear_axle, goals[:, stage, :2])
            heading_error = np.abs(wrap_angle(state.headings[:, 0] - goals[:, stage, 2]))
            newly = ~arrived & (to_goal <= self.run_params.arrival_distance) & (
                heading_error <= self.run_params.arrival_heading)
            for i in np.flatnonzero(newly):
                events.append({"step": step, "hav": int(i), "event": f"arrived at goal {stage}"})
            arrived |= newly
            reached += newly
            if arrived.all():
                if stage + 1 < n_goals:
                    stage += 1
                    arrived[:] = False
                else:
                    outcome = "success"
                    break
            elif not decision.speed.any() and decision.moving_blocked[~arrived].all():
                outcome = "deadlock"
                break

        wall = time.perf_counter() - started
        if record_trace:
            log.record(step, state, np.full(n, np.nan), np.full(n, np.nan), stage, arrived)
        planned = np.array([sum(lengths.values()) for lengths in self.controller.initial_path_lengths])
        avg_speed = metrics.average_speed(distance, driving_time)
        deviation = metrics.path_deviation(distance, planned)
        complete = reached >= n_goals
        summary = {
            "outcome": outcome,
            "steps": step,
            "dt": dt,
            "sim_time_s": step * dt,
            "wall_time_s": wall,
            "real_time_factor": step * dt / wall if wall > 0 else math.inf,
            "jackknife_events": counts["jackknife"],
            "collision_events": counts["collision"],
            "chain_collision_events": counts["chain"],
            "replans": counts["replans"],
            "recheck_fallbacks": counts["rechecks"],
            "affected_fraction": 0.0 if outcome == "success" else float(np.mean(~complete)),
            "world": world.to_dict(),
            "scenario": scenario.name,
            "seed": scenario.seed,
            "havs": [
                {
                    "lengths": list(hav.geometry.lengths),
                    "radius": hav.geometry.collision_radius,
                    "reached": int(reached[i]),
                    "distance": float(distance[i]),
                    "avg_speed": _finite_or_none(avg_speed[i]),
                    "path_deviation": _finite_or_none(deviation[i]),
                }
                for i, hav in enumerate(scenario.havs)
            ],
        }
        trace = log.frame(world, state.n_segments, dt) if record_trace else {}
        return RunResult(summary=summary, trace=trace, events=events)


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

    def record(self, step, state: FleetState, speed, steering, stage, arrived) -> None:
        k = self.rows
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
        return columns
