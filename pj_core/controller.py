"""The Prevent-Jack controller: what each HAV observes -> the action (v0, φ) it executes (paper section 4).

One `PreventJack` object decides for a whole fleet at once, with numpy arrays over HAVs and actions for
speed, but each HAV's decision uses only what that HAV observes (paper 4, "Information"): its own
articulation, its goal, and the others' rear-axle positions and footprint radii.

A control step, per HAV (the numbered comments in `decide` follow it):
  1. follow the Dubins path to the goal (plan on a new goal, replan past e_P^max): steering φ_C;
  2. roll every grid action out: one step of the full kinematics for jackknifing, the truck's rear axle
     over d_coll^LA and d_evade^LA for the collision behaviors;
  3. build the six context maps;
  4. merge them (Algorithm 1), upsample, take the argmax;
  5. re-check the executed action against both danger behaviors (upsampling can lift an action that
     lies between blocked grid points); if it fails, take the best unblocked grid action.

With `ControllerParams.physical` set (ours, opt-in: `pj_core.params.PhysicalParams`) steps 2-5 check
each action as the escape it leaves: a braking rollout (latency, braking deceleration, steering ramp)
against the others swept along their velocities, estimated from the previous observation's positions;
articulation predicted along it; friction; a goal slowdown. When every moving action is blocked the HAV
brakes along the escape checked last (it steers toward the last executed moving action's φ), and with
`shape_commands` the executed speed falls by at most a_b·Δt and the steering moves by at most
φ̇^max·Δt per step. With `physical` None none of this runs.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from pj_core import budget, kernel_seam, kinematics
from pj_core.behaviors.braking import braking_rollout, braking_sweeps, clearance_danger, swept_gaps
from pj_core.behaviors.collision import collision_danger
from pj_core.behaviors.evade import evade_interest, separation_penalty
from pj_core.behaviors.feasibility import friction_danger, goal_speed_danger
from pj_core.behaviors.goal import curve_speed, goal_interest
from pj_core.behaviors.jackknife import (
    articulation_step_bound,
    can_reach_limit,
    jackknife_danger,
    predicted_jackknife_danger,
)
from pj_core.behaviors.progress import progress_interest
from pj_core.behaviors.straighten import straighten_interest
from pj_core.context_map import ActionGrid, Upsampler, argmax_prefer_fast, merge
from pj_core.dubins import plan
from pj_core.params import ControllerParams, VehicleLimits
from pj_core.path_follow import PathFollower
from pj_core.vehicle import HAVGeometry, articulation, pad_lengths
from pj_core.world import World

INTEREST_NAMES = ("goal", "straighten", "evade", "progress")
"""The interest maps, in the order of their weights in the merge."""

MAP_NAMES = (*INTEREST_NAMES, "jackknife", "collision")
"""Context maps in `Decision.maps`, interest maps first, then danger maps."""

PHYSICAL_MAP_NAMES = ("friction", "goal_speed")
"""The physical controller's further danger maps in `Decision.maps` (with `ControllerParams.physical`)."""


@dataclass(frozen=True)
class Observation:
    """What the fleet's HAVs observe at one control step (arrays over the H HAVs of the fleet).

    rear_axle   (H, 2)        truck rear axles (x1, y1) [m], any image on a torus
    headings    (H, N_max+1)  segment headings Θ0..ΘN [rad]; slots beyond a HAV's trailers are ignored
    goals       (H, 3)        goal pose (x, y, Θ) of each HAV's rear axle [m, rad]
    goal_index  (H,) int      which goal this is; a change makes the HAV plan a new path
    active      (H,) bool     HAVs that still drive; the others stand (arrived) and are only obstacles

    It is what every controller receives each control step (the contract: `pj_core.protocol`).
    """

    rear_axle: np.ndarray
    headings: np.ndarray
    goals: np.ndarray
    goal_index: np.ndarray
    active: np.ndarray


@dataclass
class Decision:
    """The controller's output for one step, and what it based it on.

    speed, steering   (H,) the executed action (v0 [m/s], φ [rad]); (0, 0) for inactive HAVs
    blocked           (H, n_v, n_φ) the block mask B
    moving_blocked    (H,) every grid action with v > 0 is blocked (the deadlock condition)
    replanned         (H,) a new Dubins path was planned this step (new goal or e_P > e_P^max)
    rechecked_failed  (H,) the upsampled action failed the danger re-check; the best grid action ran
    cross_track_error, heading_error  (H,) signed e_P [m] and e_H [rad] of the path follower
    goal_steering     (H,) φ_C, the steering the goal attraction wants [rad]
    evading           (H,) an evasive decision: another HAV is within reach of the evade rollouts and the
                      executed steering departs from φ_C by more than one upsampled steering cell
    maps              name -> (H, n_v, n_φ), the six context maps, and `PHYSICAL_MAP_NAMES` with the
                      physical controller (only with `with_maps=True`)
    filtered          (H, n_v, n_φ) the filtered merged interest C_F (only with `with_maps=True`)
    """

    speed: np.ndarray
    steering: np.ndarray
    blocked: np.ndarray
    moving_blocked: np.ndarray
    replanned: np.ndarray
    rechecked_failed: np.ndarray
    cross_track_error: np.ndarray
    heading_error: np.ndarray
    goal_steering: np.ndarray
    evading: np.ndarray
    maps: dict[str, np.ndarray] = field(default_factory=dict)
    filtered: np.ndarray | None = None


@dataclass
class _Step:
    """Steps 2-5 of one control step for the active HAVs (k of them): the maps, Algorithm 1's choice, the re-check.

    maps            name -> (k, n_v, n_φ) context maps;  blocked, filtered  (k, n_v, n_φ) B and C_F
    speed, steering (k,) the executed action;  failed  (k,) the upsampled action failed its re-check
    neighbour_near  (k,) another HAV is within reach of the evade rollouts
    waiting         the physical controller's first step (no velocities known): blocked is a wait, not a deadlock
    """

    maps: dict[str, np.ndarray]
    blocked: np.ndarray
    filtered: np.ndarray
    speed: np.ndarray
    steering: np.ndarray
    failed: np.ndarray
    neighbour_near: np.ndarray
    waiting: bool


class PreventJack:
    """Prevent-Jack for a fleet of HAVs.

    geometries: the HAVs' wheelbases; params: all controller parameters; world: plane or torus;
    limits: one `VehicleLimits` per HAV for the physical controller (a simulator's identified braking and
    steering numbers), None = `params.physical.limits` for every HAV; only with `params.physical`.
    State kept per HAV between steps: its Dubins path and follower, its standstill count n_standstill;
    the physical controller also keeps the executed steering and the previous observation's positions.
    """

    def __init__(self, geometries: Sequence[HAVGeometry], params: ControllerParams | None = None,
                 world: World | None = None, limits: Sequence[VehicleLimits] | None = None):
        if not geometries:
            raise ValueError("PreventJack needs at least one HAV geometry")
        self.geometries = tuple(geometries)
        self.params = params or ControllerParams()
        self.world = world or World()
        budget.check_controller(len(self.geometries), 1 + max(g.n_trailers for g in self.geometries), self.params)
        self.grid = ActionGrid(self.params.grid)
        self.upsampler = Upsampler(self.grid)
        self.n_segments = 1 + max(g.n_trailers for g in self.geometries)
        lengths, valid = pad_lengths(self.geometries)
        self.lengths = lengths[:, : self.n_segments]
        self.valid = valid[:, : self.n_segments - 1]
        self.radii = np.array([g.collision_radius for g in self.geometries])
        self.action_speed, self.action_steering = self.grid.flat_actions()
        self.step_bound = articulation_step_bound(self.lengths, self.params.grid.v_max,
                                                  self.params.grid.phi_max, self.params.dt)
        collision = self.params.collision
        n_samples = max(1, int(np.ceil(collision.lookahead / collision.sample_step)))
        self.collision_distances = np.linspace(collision.lookahead / n_samples, collision.lookahead, n_samples)
        # Every rollout of a v > 0 action is an arc of the truck's rear axle fixed in the truck's frame:
        # compute the samples once per HAV and steering, (H, n_φ, K + 1, 2), and only rotate and shift them
        # each step. Samples 0..K-1 serve collision prevention, sample K (at d_evade^LA) evade attraction.
        distances = np.append(self.collision_distances, self.params.evade.lookahead)
        curvature = np.tan(self.grid.steerings)[None, :] / self.lengths[:, :1]
        self.local_rollouts = kinematics.arc_samples(np.zeros(2), 0.0, curvature, distances)
        self._set_limits(limits)
        kernels = kernel_seam.kernels()
        self.compiled = kernels.compiled_decide(self) if kernels is not None else None
        """The compiled control step (pj_kernels.compiled, PJ_KERNELS), None = numpy only."""
        self.reset()

    def _set_limits(self, limits: Sequence[VehicleLimits] | None) -> None:
        """Per-HAV arrays of the physical limits and the rollouts' sample times."""
        physical, n = self.params.physical, len(self.geometries)
        if physical is None:
            if limits is not None:
                raise ValueError("PreventJack.limits needs params.physical; got limits with params.physical None")
            return
        each = [physical.limits] * n if limits is None else list(limits)
        if len(each) != n or not all(isinstance(limit, VehicleLimits) for limit in each):
            raise ValueError(f"PreventJack.limits must be one VehicleLimits per HAV ({n}); got {limits!r}")
        self.braking_deceleration = np.array([limit.braking_deceleration for limit in each])
        self.braking_latency = np.array([limit.braking_latency for limit in each])
        self.steering_rate = np.array([limit.steering_rate for limit in each])
        self.lateral_acceleration = np.array([limit.lateral_acceleration for limit in each])
        self.articulation_limit = np.array([limit.articulation_limit for limit in each])
        v_max = self.params.grid.v_max
        self.braking_horizon = self.braking_latency + v_max / self.braking_deceleration  # (H,) T at v^max
        self.braking_reach = v_max * self.braking_latency + v_max ** 2 / (2 * self.braking_deceleration)
        # Collision samples every sample_step metres at v^max; articulation in RK4 steps of at most
        # prediction_distance along the longest rollout.
        step = self.params.collision.sample_step / v_max
        self.braking_times = step * np.arange(int(np.ceil(self.braking_horizon.max() / step)) + 1)
        self.prediction_steps = max(1, int(np.ceil(self.braking_reach.max() / physical.prediction_distance)))

    def reset(self) -> None:
        """Forget paths, goals and standstill counts (a new run)."""
        n = len(self.geometries)
        self.followers: list[PathFollower | None] = [None] * n
        self.planned_goal = np.full(n, -1)
        self.standstill_steps = np.zeros(n, dtype=int)
        self.last_speed: np.ndarray | None = None
        self.last_steering = np.zeros(n)
        """The executed steering φ of the last step [rad], the physical controller's current steering."""
        self.escape_steering = np.zeros(n)
        """The target φ of the last moving action executed [rad]: the physical controller brakes toward it."""
        self.previous_positions: np.ndarray | None = None
        """Rear axles of the previous observation [m], for the physical controller's velocity estimates."""
        self.initial_path_lengths: list[dict[int, float]] = [{} for _ in range(n)]
        """Length [m] of the first Dubins path planned to each goal index, per HAV (path deviation)."""

    # -- 1. path following -------------------------------------------------------------------------
    def _plan(self, i: int, rear_axle, heading: float, goal, goal_index: int) -> None:
        goal_image = rear_axle + self.world.displacement(rear_axle, goal[:2])
        path = plan((rear_axle[0], rear_axle[1], heading), (goal_image[0], goal_image[1], goal[2]),
                    self.geometries[i].min_turning_radius)
        grid = self.params.grid
        self.followers[i] = PathFollower(path, self.geometries[i].truck_wheelbase, self.params.goal,
                                         grid.v_max, grid.phi_max)
        self.planned_goal[i] = goal_index
        self.initial_path_lengths[i].setdefault(goal_index, path.length)

    def _follow(self, obs: Observation, index):
        """φ_C per HAV (eq. 9-11), planning and replanning as needed."""
        n = len(self.geometries)
        target = np.zeros(n)
        cross_track, heading_error = np.zeros(n), np.zeros(n)
        replanned = np.zeros(n, dtype=bool)
        positions, headings = obs.rear_axle.tolist(), obs.headings[:, 0].tolist()
        goal_index = obs.goal_index.tolist()
        for i in index.tolist():
            rear_axle, heading = positions[i], headings[i]
            if self.followers[i] is None or self.planned_goal[i] != goal_index[i]:
                self._plan(i, obs.rear_axle[i], heading, obs.goals[i], goal_index[i])
                replanned[i] = True
            follower = self.followers[i]
            result = follower.update(follower.localize(self.world, rear_axle), heading)
            # Replan past e_P^max (paper 4.1), and when the HAV has driven past the path's end without
            # arriving: the follower would otherwise follow the goal heading's straight extension forever.
            if result.needs_replan or result.arc_length > follower.path.length:
                self._plan(i, obs.rear_axle[i], heading, obs.goals[i], goal_index[i])
                replanned[i] = True
                follower = self.followers[i]
                result = follower.update(follower.localize(self.world, rear_axle), heading)
            target[i] = result.steering
            cross_track[i], heading_error[i] = result.cross_track_error, result.heading_error
        return target, cross_track, heading_error, replanned

    # -- 2. rollouts --------------------------------------------------------------------------------
    def _jackknife_danger(self, obs: Observation, index, speed, steering):
        """(len(index), A) danger of actions (speed, steering) of shape (A,) or (len(index), A)."""
        limit = self.params.jackknife.limit
        headings = obs.headings[index, : self.n_segments]
        danger = np.zeros((len(index), np.shape(speed)[-1]))
        near = can_reach_limit(articulation(headings), self.valid[index], self.step_bound[index], limit)
        if near.any():
            rows = np.flatnonzero(near)
            sub = index[rows]
            speed_rows = np.broadcast_to(speed, danger.shape)[rows]
            steering_rows = np.broadcast_to(steering, danger.shape)[rows]
            _, after = kinematics.step(
                obs.rear_axle[sub][:, None, :], headings[rows][:, None, :], self.lengths[sub][:, None, :],
                speed_rows, steering_rows, self.params.dt,
            )
            danger[rows] = jackknife_danger(after, self.valid[sub], limit)
        return danger

    def _rollouts(self, obs: Observation, index):
        """World-frame rollout samples (len(index), n_φ, K + 1, 2) of the grid steerings."""
        heading = obs.headings[index, 0]
        cos, sin = np.cos(heading)[:, None, None], np.sin(heading)[:, None, None]
        local = self.local_rollouts[index]
        x = obs.rear_axle[index, 0][:, None, None] + cos * local[..., 0] - sin * local[..., 1]
        y = obs.rear_axle[index, 1][:, None, None] + sin * local[..., 0] + cos * local[..., 1]
        return np.stack([x, y], axis=-1)

    # -- the whole step -----------------------------------------------------------------------------
    def decide(self, obs: Observation, with_maps: bool = False) -> Decision:
        """The action every active HAV executes next (Algorithm 1, the executed action re-checked): the path
        follower for all (step 1), then steps 2-5 of the paper's controller (`_paper_step`) or of the physical one
        (`_physical_step`), the fleet's decision put together from them (`_decision`)."""
        if self.compiled is not None:  # the same step on compiled kernels (pj_kernels.compiled)
            if not with_maps:
                return Decision(**self.compiled.decide(obs))
            self.compiled.hand_over()
        index = np.flatnonzero(obs.active)
        if self.last_speed is not None:
            self.standstill_steps = np.where(self.last_speed == 0, self.standstill_steps + 1, 0)

        # 1. Dubins goal attraction: the path follower's steering.
        target, cross_track, heading_error, replanned = self._follow(obs, index)
        gap = self._gaps(obs, index)  # (k, H) current separations g = ‖p_i − p_h‖ − d_{i,h}, inf to oneself
        if self.params.physical is None:
            step = self._paper_step(obs, index, target, gap)
        else:
            step = self._physical_step(obs, index, target, gap)
        return self._decision(obs, index, step, target, cross_track, heading_error, replanned, with_maps)

    def _paper_step(self, obs: Observation, index, target, gap) -> _Step:
        """Steps 2-5 of the paper's controller for the active HAVs `index` (target φ_C, gap: (k, H))."""
        params, (n_v, n_phi) = self.params, self.grid.shape
        # 2. Rollouts. They are in distance, so every v > 0 action with the same φ takes the same path: roll out
        #    the n_φ steering values and share them across speeds. A rollout stays within its lookahead of the
        #    rear axle, so neighbours further away than d_i + d_h + lookahead cannot enter a map: when no HAV has
        #    one that close, the rollout is skipped and the map is exact anyway.
        jack = self._jackknife_danger(obs, index, self.action_speed, self.action_steering)
        may_collide = bool((gap <= params.collision.lookahead).any())
        samples, neighbour_near = self._near_rollouts(obs, index, gap, may_collide)

        # 3. Context maps, (k, n_v, n_φ) each. A v = 0 action stays put: it is never blocked.
        collision = np.zeros((len(index), n_v, n_phi))
        if may_collide:
            K = len(self.collision_distances)
            collision[:, self.grid.speeds > 0, :] = collision_danger(samples[:, :, :K], index, obs.rear_axle,
                                                                     self.radii, self.world)[:, None, :]
        maps = self._interest_maps(obs, index, target, gap, samples, neighbour_near, params.grid.v_max)
        maps["jackknife"], maps["collision"] = jack.reshape(len(index), n_v, n_phi), collision

        # 4. Merge and select (Algorithm 1).
        blocked, filtered, speed, steering = self._merge_select(maps, ("jackknife", "collision"))

        # 5. Re-check the executed action; fall back to the best unblocked grid action; stand when all is blocked.
        failed = self._fails_danger(obs, index, speed, steering, may_collide)
        speed, steering = self._fallback(failed, blocked, filtered, speed, steering)
        all_blocked = blocked.reshape(len(index), -1).all(axis=1)
        speed, steering = np.where(all_blocked, 0.0, speed), np.where(all_blocked, 0.0, steering)
        return _Step(maps, blocked, filtered, speed, steering, failed, neighbour_near, waiting=False)

    def _physical_step(self, obs: Observation, index, target, gap) -> _Step:
        """Steps 2-5 of the physical controller (ours, opt-in) for the active HAVs `index`: every action checked
        as the escape it leaves (`_physical`), articulation predicted along it, the command shaped."""
        params, (n_v, n_phi) = self.params, self.grid.shape
        # The first step knows no velocities and assumes the others may be coming at full speed: what that
        # blocks is a wait for the first estimate, not a deadlock.
        waiting = self._motion_unknown()
        velocities = self._velocities(obs)
        goal_distance = self.world.distance(obs.rear_axle[index], obs.goals[index, :2])
        # 2. Braking rollouts of the moving actions only (a v = 0 action is never blocked); the articulation
        #    prediction, the costly part, comes after the interest maps.
        go = self.action_speed > 0
        moving_actions = (np.broadcast_to(self.action_speed[go], (len(index), go.sum())),
                          np.broadcast_to(self.action_steering[go], (len(index), go.sum())))
        dangers = {}
        for name, danger in self._physical(obs, index, *moving_actions, gap, velocities, goal_distance).items():
            dangers[name] = np.zeros((len(index), n_v * n_phi))
            dangers[name][:, go] = danger
        samples, neighbour_near = self._near_rollouts(obs, index, gap, may_collide=False)

        # 3. Context maps: the goal attraction slowed by the friction-feasible curve speed.
        v_goal = curve_speed(target[index], self.lengths[index, 0], self.lateral_acceleration[index],
                             params.grid.v_max)
        maps = self._interest_maps(obs, index, target, gap, samples, neighbour_near, v_goal)
        maps["jackknife"] = np.zeros((len(index), n_v, n_phi))
        for name in ("collision", *PHYSICAL_MAP_NAMES):
            maps[name] = dangers[name].reshape(len(index), n_v, n_phi)
        # The action Algorithm 1 would pick if nothing jackknifed is predicted together with the grid (one
        # batch); when it is also the action picked, its re-check needs no further rollout.
        _, _, candidate_speed, candidate_steering = self._merge_select(maps, ("collision", *PHYSICAL_MAP_NAMES))
        predicted = self._predicted_jackknife(obs, index,
                                              np.concatenate([moving_actions[0], candidate_speed[:, None]], 1),
                                              np.concatenate([moving_actions[1], candidate_steering[:, None]], 1))
        maps["jackknife"][:, go.reshape(n_v, n_phi)] = predicted[:, :-1]

        # 4. Merge and select (Algorithm 1).
        blocked, filtered, speed, steering = self._merge_select(maps, ("jackknife", "collision", *PHYSICAL_MAP_NAMES))

        # 5. Re-check the executed action as an escape; fall back to the best unblocked grid action; brake along
        #    the escape when every moving action is blocked, the command shaped.
        rechecked = self._physical(obs, index, speed[:, None], steering[:, None], gap, velocities, goal_distance)
        jackknife = predicted[:, -1].copy()
        other = np.flatnonzero((speed != candidate_speed) | (steering != candidate_steering))
        if len(other):
            jackknife[other] = self._predicted_jackknife(obs, index[other], speed[other, None],
                                                         steering[other, None])[:, 0]
        failed = np.any([danger[:, 0] > params.danger_threshold for danger in rechecked.values()]
                        + [jackknife > params.danger_threshold], axis=0)
        speed, steering = self._fallback(failed, blocked, filtered, speed, steering)
        speed, steering = self._physical_command(index, speed, steering, blocked[:, self.grid.speeds > 0, :])
        self.previous_positions = obs.rear_axle.copy()
        return _Step(maps, blocked, filtered, speed, steering, failed, neighbour_near, waiting)

    # -- the parts both steps share ------------------------------------------------------------------
    def _near_rollouts(self, obs: Observation, index, gap, may_collide: bool):
        """(rollout samples (k, n_φ, K + 1, 2) or None, neighbour_near (k,)): the grid steerings' rollouts, only
        when some HAV could meet another within the collision lookahead or the evade band."""
        neighbour_near = (gap < self.params.evade.band + self.params.evade.lookahead).any(axis=1)  # (k,)
        samples = self._rollouts(obs, index) if (may_collide or neighbour_near.any()) else None
        return samples, neighbour_near

    def _interest_maps(self, obs: Observation, index, target, gap, samples, neighbour_near,
                       v_goal) -> dict[str, np.ndarray]:
        """The four interest maps (k, n_v, n_φ): goal (centred on (φ_C, v_goal)), straighten, evade, progress.
        A v = 0 action stays put: its evade interest is that of the current position."""
        params, grid = self.params, self.grid
        n_v, n_phi = grid.shape
        moving = grid.speeds > 0
        evade = np.ones((len(index), n_v, n_phi))
        if neighbour_near.any():
            K = len(self.collision_distances)
            evade[:, moving, :] = evade_interest(samples[:, :, K], index, obs.rear_axle, self.radii, self.world,
                                                 params.evade)[:, None, :]
            standing_penalty = separation_penalty(gap, params.evade).sum(axis=-1)
            evade[:, ~moving, :] = np.maximum(0.0, 1.0 - standing_penalty)[:, None, None]
        current_articulation = articulation(obs.headings[index, : self.n_segments])
        return {
            "goal": goal_interest(target[index], grid.speeds, grid.steerings, v_goal, params.goal),
            "straighten": straighten_interest(current_articulation, self.valid[index], n_v, grid.steerings,
                                              params.straighten),
            "evade": evade,
            "progress": progress_interest(self.standstill_steps[index], grid.speeds, n_phi, params.progress),
        }

    def _merge_select(self, maps: dict[str, np.ndarray], dangers: Sequence[str]):
        """Algorithm 1 over the named danger maps and the four interest maps: (B, C_F, v, φ), the block mask and
        the filtered interest (k, n_v, n_φ) and the argmax of the upsampled C_F (k,) each (ties to the faster)."""
        params, grid = self.params, self.grid
        weights = (params.goal.weight, params.straighten.weight, params.evade.weight, params.progress.weight)
        blocked, filtered = merge([maps[name] for name in dangers], [maps[name] for name in INTEREST_NAMES],
                                  weights, params.danger_threshold)
        p, q = argmax_prefer_fast(self.upsampler(filtered))
        return blocked, filtered, grid.fine_speeds[p], grid.fine_steerings[q]

    def _fallback(self, failed, blocked, filtered, speed, steering):
        """Where the executed action failed its re-check, the best unblocked grid action instead."""
        if not failed.any():
            return speed, steering
        best_m, best_n = argmax_prefer_fast(np.where(blocked, -np.inf, filtered))
        return (np.where(failed, self.grid.speeds[best_m], speed),
                np.where(failed, self.grid.steerings[best_n], steering))

    def _decision(self, obs: Observation, index, step: _Step, target, cross_track, heading_error, replanned,
                  with_maps: bool) -> Decision:
        """The fleet's Decision from the active HAVs' step: every array padded back to (H, …), 0 for the others."""
        params, grid = self.params, self.grid
        n = len(self.geometries)

        def fleet(values, dtype=float):
            out = np.zeros((n, *np.shape(values)[1:]), dtype=dtype)
            out[index] = values
            return out

        speed, steering = fleet(step.speed), fleet(step.steering)
        blocked = fleet(step.blocked, bool)
        cell = 2 * params.grid.phi_max / (params.grid.n_phi_int - 1)
        self.last_speed, self.last_steering = speed, steering
        decision = Decision(
            speed=speed, steering=steering, blocked=blocked,
            moving_blocked=blocked[:, grid.speeds > 0, :].reshape(n, -1).all(axis=1) & obs.active
            & (not step.waiting),
            replanned=replanned, rechecked_failed=fleet(step.failed, bool),
            cross_track_error=cross_track, heading_error=heading_error, goal_steering=target,
            evading=fleet(step.neighbour_near & (np.abs(step.steering - target[index]) > cell), bool),
        )
        if with_maps:
            decision.filtered = fleet(step.filtered)
            decision.maps = {name: fleet(values) for name, values in step.maps.items()}
        return decision

    # -- the physical controller (ours, opt-in) -----------------------------------------------------------
    def _velocities(self, obs: Observation):
        """(H, 2) rear-axle velocities [m/s] from the previous observation's positions; 0 at the first step."""
        if self.previous_positions is None or not self.params.physical.closing_motion:
            return np.zeros_like(obs.rear_axle)
        return self.world.displacement(self.previous_positions, obs.rear_axle) / self.params.dt

    def _motion_unknown(self) -> bool:
        """The physical controller sweeps the others along their motion but has no velocity estimate yet."""
        return self.params.physical.closing_motion and self.previous_positions is None

    def _hold_speed(self, index, speed):
        """The speed each action's rollout holds for t_l: v, or with `shape_commands` at least the last
        executed speed less a_b·Δt (what `_physical_command` executes). speed: (k, A). returns (k, A)."""
        if not self.params.physical.shape_commands or self.last_speed is None:
            return speed
        floor = self.last_speed[index] - self.braking_deceleration[index] * self.params.dt
        return np.where(speed > 0, np.maximum(speed, floor[:, None]), 0.0)

    def _physical(self, obs: Observation, index, speed, steering, gap, velocities, goal_distance):
        """Danger name -> (k, A) of actions (speed, steering), each (k, A); v = 0 actions get 0 everywhere.

        collision   braking rollout against the others swept along their velocities
        friction    v² tan|φ| / l0 > a_lat, at the held speed
        goal_speed  the held speed above max(√(2 a_b d_goal), v_1)
        """
        physical = self.params.physical
        hold = self._hold_speed(index, speed)
        current = self.last_steering[index]
        braking = (self.braking_deceleration[index], self.braking_latency[index], self.steering_rate[index])
        wheelbase = self.lengths[index, 0]
        collision = np.zeros(np.shape(speed))
        # The others' footprints swept along their estimated velocities: over this rollout's horizon, or over
        # their own braking reach (`others_brake`). Before any velocity is known (the first observation) each
        # other footprint is grown by its braking reach at v^max: it may be coming at full speed.
        if physical.others_brake:
            sweeps = braking_sweeps(velocities, self.braking_latency, self.braking_deceleration)
            sweep_length = np.hypot(sweeps[:, 0], sweeps[:, 1])[None, :]
        else:
            sweep_length = np.hypot(velocities[:, 0], velocities[:, 1])[None, :] * self.braking_horizon[index][:, None]
        unknown = self.braking_reach if self._motion_unknown() else None
        # A rollout stays within the HAV's braking reach of its rear axle and another's swept footprint
        # within its sweep of its own: rows with nobody that close (clearance included) are exactly 0.
        near = self.braking_reach[index][:, None] + sweep_length + physical.clearance
        if unknown is not None:
            near = near + unknown[None, :]
        rows = np.flatnonzero((gap <= near).any(axis=1))
        if len(rows):
            sub = index[rows]
            samples, horizon = braking_rollout(obs.rear_axle[sub], obs.headings[sub, 0], wheelbase[rows],
                                               hold[rows], steering[rows], current[rows],
                                               tuple(limit[rows] for limit in braking), self.braking_times)
            if not physical.others_brake:
                sweeps = velocities[None, None, :, :] * horizon[:, :, None, None]
            gaps = swept_gaps(samples, sub, obs.rear_axle, sweeps, self.radii, self.world)
            if unknown is not None:
                gaps = gaps - unknown[None, None, :]
            # Where each rollout comes to rest: an action inside the clearance must end further away than now.
            escape_gaps = self._separations(samples[:, :, -1], sub, obs.rear_axle) if physical.clearance > 0 else None
            collision[rows] = clearance_danger(gaps, escape_gaps, gap[rows], physical.clearance)
        dangers = {
            "collision": collision,
            "friction": friction_danger(hold, steering, wheelbase, self.lateral_acceleration[index]),
            "goal_speed": (goal_speed_danger(hold, goal_distance, self.braking_deceleration[index],
                                             float(self.grid.speeds[1]))
                           if physical.goal_slowdown else np.zeros(np.shape(speed))),
        }
        moving = np.asarray(speed) > 0
        return {name: np.where(moving, danger, 0.0) for name, danger in dangers.items()}

    def _predicted_jackknife(self, obs: Observation, index, speed, steering):
        """(k, A) danger of the articulation predicted along the braking rollouts of actions (k, A); 0 at v = 0."""
        hold = self._hold_speed(index, speed)
        limits = (self.braking_deceleration[index], self.braking_latency[index], self.steering_rate[index],
                  self.articulation_limit[index])
        danger = predicted_jackknife_danger(obs.headings[index, : self.n_segments], self.lengths[index],
                                            self.valid[index], hold, steering, self.last_steering[index], limits,
                                            self.prediction_steps)
        return np.where(np.asarray(speed) > 0, danger, 0.0)

    def _physical_command(self, index, speed, steering, moving_blocked_map):
        """The physical controller's executed (v, φ).

        A HAV whose every moving action is blocked, or that picked a v = 0 action, brakes and steers
        toward the escape steering: the target φ of the last moving action it executed, the one whose
        braking rollout was checked (without `shape_commands` that is the current steering). With
        `shape_commands` the speed falls by at most a_b·Δt and the steering moves by at most φ̇^max·Δt
        toward its target. moving_blocked_map: (k, n_v − 1, n_φ) the block mask of the v > 0 actions.
        """
        stuck = moving_blocked_map.reshape(len(index), -1).all(axis=1)
        brake = stuck | (speed == 0)
        speed = np.where(brake, 0.0, speed)
        steering = np.where(brake, self.escape_steering[index], steering)
        self.escape_steering[index] = steering
        if self.params.physical.shape_commands:
            dt = self.params.dt
            if self.last_speed is not None:
                speed = np.maximum(speed, self.last_speed[index] - self.braking_deceleration[index] * dt)
            current = self.last_steering[index]
            turn = self.steering_rate[index] * dt
            steering = current + np.clip(steering - current, -turn, turn)
        return speed, steering

    def _separations(self, points, index, positions):
        """(k, A, H) separations ‖q − p_h‖ − (d_i + d_h) [m] of rear-axle points q (k, A, 2) of HAVs `index` to
        the footprints of every HAV at `positions` (H, 2); +inf to oneself."""
        offsets = self.world.displacement(points[:, :, None, :], positions[None, None, :, :])
        reach = self.radii[index][:, None, None] + self.radii[None, None, :]
        gap = np.hypot(offsets[..., 0], offsets[..., 1]) - reach
        gap[np.arange(len(index)), :, index] = np.inf
        return gap

    def _gaps(self, obs: Observation, index):
        """(len(index), H) separations g = ‖p_i − p_h‖ − (d_i + d_h) [m] of HAVs `index` to all; inf to oneself."""
        return self._separations(obs.rear_axle[index][:, None, :], index, obs.rear_axle)[:, 0]

    def _fails_danger(self, obs: Observation, index, speed, steering, may_collide: bool):
        """(len(index),) True where the action (speed, steering) per HAV would be blocked."""
        threshold = self.params.danger_threshold
        failed = self._jackknife_danger(obs, index, speed[:, None], steering[:, None])[:, 0] > threshold
        if may_collide:
            curvature = np.tan(steering) / self.lengths[index, 0]
            path = kinematics.arc_samples(obs.rear_axle[index], obs.headings[index, 0], curvature,
                                          self.collision_distances)
            hits = collision_danger(path[:, None], index, obs.rear_axle, self.radii, self.world)[:, 0]
            failed |= (speed > 0) & (hits > threshold)
        return failed
