"""PreventJack.decide on the compiled kernels (`pj_kernels.kernels`), for the paper's controller.

`CompiledDecide` holds the fleet's path-follower state as arrays (every HAV's path samples in one
buffer, its segments, its last nearest sample) and runs a control step as four kernel calls and two
numpy calls (the straightening level's tanh and the upsampling matmul, kept as numpy computes them):

    1. follow: φ_C per HAV; HAVs with a new goal, past e_P^max or past their path's end are planned by
       the controller's own `_plan` (the numpy planner, so the paths are the reference's) and followed
       again;
    2. maps: gaps, rollouts, the six maps, the merge (Algorithm 1) up to C_F;
    3. the upsampling U = C_F · A (numpy, the same matmul as the reference);
    4. select: argmax, the danger re-check, the fallback.

It reads the controller's arrays and parameters and keeps its `followers`, `planned_goal`,
`standstill_steps` and `last_speed` as the numpy path does, so that a run may switch paths between
steps (`hand_over` before a numpy step, a reload before the next compiled one).
"""

from __future__ import annotations

import functools

import numpy as np

from pj_core.params import field_value
from pj_kernels import kernels

READ_THROUGH_THE_CONTROLLER = ("grid.n_v", "grid.n_phi", "grid.n_v_int", "grid.n_phi_int", "goal.lookahead_factor",
                               "goal.cross_track_gain", "goal.heading_reference", "straighten.decay",
                               "collision.sample_step")
"""The ControllerParams fields the compiled step takes through the controller's own arrays (the action grid, the
path followers, the straightening weights, the collision samples) or a derived config value, not by field path
(`kernels.CONFIG_PARAMETERS` has the others). Every field of the paper's controller is in one of the two
(tests/test_kernels.py): a new behavior's parameter fails that test until the compiled step reads it."""


@functools.cache
def cabs_variant() -> int:
    """numpy's complex-|z| form on this machine (kernels.cabs_variant), found once per process."""
    return kernels.cabs_variant()


def applies(params) -> bool:
    """True when the compiled path can run this controller: the paper's controller, and numpy's complex |z|
    matched by one of the kernels' forms."""
    return params.physical is None and cabs_variant() >= 0


class CompiledDecide:
    """The compiled control step of one `PreventJack` (built by it when `applies(params)`)."""

    def __init__(self, controller):
        self.controller = controller
        params, grid = controller.params, controller.grid
        n = len(controller.geometries)
        world = controller.world
        derived = {"torus": world.is_torus, "size": world.size if world.is_torus else 1.0,
                   "cell": 2 * params.grid.phi_max / (params.grid.n_phi_int - 1),
                   "stanley": params.goal.cross_track_gain / params.grid.v_max, "variant": cabs_variant()}
        self.config = np.array([float(field_value(params, path)) for path in kernels.CONFIG_PARAMETERS]
                               + [float(derived[name]) for name in kernels.CONFIG_DERIVED])
        """The kernels' scalar parameters, laid out as `kernels.CONFIG`."""
        self.paths = np.zeros((n, kernels.PATH_WIDTH))
        self.state = np.zeros((n, 4), dtype=np.int64)
        self.nearest = np.zeros((n, 2))
        self.samples = np.empty((4096, 4))
        self.used = 0
        self.loaded: list = [None] * n
        self.followers: list | None = None
        """The controller's followers list the arrays were loaded from (a reset makes a new one)."""
        self.owner = "numpy"
        """Which path last moved the followers: "compiled" (state in these arrays) or "numpy" (in theirs)."""
        self.speeds, self.steerings = grid.speeds, grid.steerings
        self.fine_speeds, self.fine_steerings = grid.fine_speeds, grid.fine_steerings
        self.local_rollouts = np.ascontiguousarray(controller.local_rollouts)
        self.step_bound = np.ascontiguousarray(controller.step_bound)
        self.lengths = np.ascontiguousarray(controller.lengths)
        self.valid = np.ascontiguousarray(controller.valid)
        # The straightening weights j^−0.2 as straightening_level computes them (numpy's power), their sum last.
        n_joints = controller.n_segments - 1
        joint = np.arange(1, n_joints + 1, dtype=float)
        weights = np.where(self.valid, joint ** -params.straighten.decay, 0.0)
        self.straighten = np.concatenate([weights, weights.sum(axis=-1)[:, None]], axis=1)
        n_v, n_phi = grid.shape
        self.filtered = np.empty((n, n_v, n_phi))
        self.blocked = np.empty((n, n_v, n_phi), dtype=bool)
        self.argument = np.empty((n, n_joints))
        self.gap = np.empty((n, n))

    # -- the followers' state ---------------------------------------------------------------------
    def _load(self, i: int) -> None:
        """Copy follower i (its path, samples and search state) into the arrays."""
        follower = self.controller.followers[i]
        samples = follower.samples
        m = len(samples)
        if self.used + m > len(self.samples):
            self._compact(extra=m)
        self.samples[self.used: self.used + m] = samples
        self.state[i] = (self.used, m, follower._window, follower.index)
        self.used += m
        self.paths[i] = kernels.pack_path(follower)
        self.nearest[i] = follower._nearest_xy
        self.loaded[i] = follower

    def _compact(self, extra: int) -> None:
        """Rebuild the sample buffer with only the current paths, room for `extra` more rows."""
        live = [i for i, follower in enumerate(self.loaded) if follower is not None]
        need = sum(int(self.state[i, kernels.COUNT]) for i in live) + extra
        buffer = np.empty((max(2 * need, 4096), 4))
        used = 0
        for i in live:
            start, count = self.state[i, kernels.OFFSET], self.state[i, kernels.COUNT]
            buffer[used: used + count] = self.samples[start: start + count]
            self.state[i, kernels.OFFSET] = used
            used += count
        self.samples, self.used = buffer, used

    def hand_over(self) -> None:
        """Before a numpy step: write the followers' search state back into them."""
        if self.owner == "compiled":
            for i, follower in enumerate(self.loaded):
                if follower is not None:
                    follower.reset(int(self.state[i, kernels.INDEX]))
                    follower._nearest_xy = (float(self.nearest[i, 0]), float(self.nearest[i, 1]))
        self.owner = "numpy"

    def _take_over(self) -> None:
        """Before a compiled step after numpy steps or a reset: load every follower."""
        self.followers = self.controller.followers
        self.loaded = [None] * len(self.loaded)
        self.used = 0
        for i, follower in enumerate(self.followers):
            if follower is not None:
                self._load(i)
        self.owner = "compiled"

    # -- the step ------------------------------------------------------------------------------------
    def _plan(self, obs, flags, row: int, final: bool) -> int:
        """Plan the HAVs flagged in flags[row] (the controller's own `_plan`) and follow them again."""
        controller = self.controller
        rows = np.flatnonzero(flags[row])
        flags[row] = False
        for i in rows.tolist():
            controller._plan(i, obs.rear_axle[i], float(obs.headings[i, 0]), obs.goals[i], int(obs.goal_index[i]))
            self._load(i)
        flags[kernels.REPLANNED, rows] = True
        return kernels.follow(rows, obs.rear_axle, obs.headings, self.samples, self.paths, self.state, self.nearest,
                              controller.planned_goal, obs.goal_index, self.config, final, self._floats, flags,
                              controller.standstill_steps, self._floats[0], False)

    def decide(self, obs) -> dict:
        """The fields of the step's `Decision` (what PreventJack.decide returns with with_maps=False)."""
        controller, k = self.controller, kernels
        if self.owner != "compiled" or controller.followers is not self.followers:
            self._take_over()
        n = len(self.loaded)
        index = obs.active.nonzero()[0]
        floats = self._floats = np.zeros((5, n))
        flags = np.zeros((7, n), dtype=bool)
        positions, headings = obs.rear_axle, obs.headings

        # 1. n_standstill, then path following: plan a new goal's path, replan past e_P^max or the path's end
        #    (at most once a step, as PreventJack._follow)
        last_speed = controller.last_speed
        code = k.follow(index, positions, headings, self.samples, self.paths, self.state, self.nearest,
                        controller.planned_goal, obs.goal_index, self.config, False, floats, flags,
                        controller.standstill_steps, floats[0] if last_speed is None else last_speed,
                        last_speed is not None)
        if code & 1:
            code |= self._plan(obs, flags, k.NEW_GOAL, final=False)
        if code & 2:
            self._plan(obs, flags, k.REPLAN_NEEDED, final=True)

        # 2-4. maps, merge (the straightening level's tanh and the upsampling in numpy)
        count = len(index)
        argument = self.argument[:count]
        k.straighten_argument(index, headings, argument)
        filtered, blocked = self.filtered[:count], self.blocked[:count]
        may_collide = k.maps(index, positions, headings, self.lengths, self.valid, controller.radii, self.step_bound,
                             controller.standstill_steps, np.tanh(argument), self.straighten, self.local_rollouts,
                             self.speeds, self.steerings, self.config, floats, flags, filtered, blocked, self.gap)
        fine = controller.upsampler(filtered)

        # 4-5. argmax, re-check, fallback
        out_blocked = np.zeros((n, *blocked.shape[1:]), dtype=bool)
        k.select(index, obs.active, fine, filtered, blocked, may_collide, positions, headings, self.lengths,
                 self.valid, controller.radii, self.step_bound, self.speeds, self.steerings, self.fine_speeds,
                 self.fine_steerings, controller.collision_distances, self.config, floats, flags, out_blocked,
                 self.gap)
        controller.last_speed = floats[k.SPEED]
        controller.last_steering = floats[k.STEERING]
        return {"speed": floats[k.SPEED], "steering": floats[k.STEERING], "blocked": out_blocked,
                "moving_blocked": flags[k.MOVING_BLOCKED], "replanned": flags[k.REPLANNED],
                "rechecked_failed": flags[k.FAILED], "cross_track_error": floats[k.CROSS_TRACK],
                "heading_error": floats[k.HEADING_ERROR], "goal_steering": floats[k.TARGET],
                "evading": flags[k.EVADING]}
