"""A reference controller for the protocol: Dubins path following without any avoidance (ours, not the paper's).

Each HAV plans a Dubins path (radius R_min) from its rear-axle pose to its goal, follows it with the paper's
pure pursuit + Stanley (`pj_core.path_follow`, eq. 7-11, the gains of `ControllerParams.goal`) and replans
where Prevent-Jack does: on a new goal, past e_P^max, or past the path's end. It drives at a constant speed
and looks at nobody: no jackknife check, no collision check, never blocked (a run of it ends in success or at
the step cap, with whatever safety events the judge counts). It is the floor any avoiding controller should
beat, and the simplest example of a controller of your own:

    pj compare --scenario three-havs --controller pj_core.reference:PathFollowing --out out/reference
"""

from __future__ import annotations

import numpy as np

from pj_core.checks import is_finite_number
from pj_core.controller import Observation
from pj_core.dubins import plan
from pj_core.path_follow import PathFollower
from pj_core.protocol import Command, ControlContext, ControllerError


class PathFollowing:
    """Follow each HAV's Dubins path at `speed_fraction` · v^max; no avoidance.

    context         the fleet, world and parameters (`pj_core.protocol.ControlContext`)
    speed_fraction  [-]  the constant speed as a share of v^max, in (0, 1] (default 1: v^max)
    """

    def __init__(self, context: ControlContext, speed_fraction: float = 1.0):
        if not (is_finite_number(speed_fraction) and 0 < speed_fraction <= 1):
            raise ControllerError(f"PathFollowing.speed_fraction must be in (0, 1]; got {speed_fraction!r}")
        self.context = context
        self.speed = speed_fraction * context.v_max
        self.reset()

    def reset(self) -> None:
        n = len(self.context.geometries)
        self.followers: list[PathFollower | None] = [None] * n
        self.planned_goal = np.full(n, -1)
        self.initial_path_lengths: list[dict[int, float]] = [{} for _ in range(n)]
        """Length [m] of the first path planned to each goal index, per HAV (the judge's path deviation)."""

    def _plan(self, i: int, observation: Observation) -> None:
        world, geometry, params = self.context.world, self.context.geometries[i], self.context.params
        rear_axle, goal = observation.rear_axle[i], observation.goals[i]
        goal_image = rear_axle + world.displacement(rear_axle, goal[:2])
        path = plan((rear_axle[0], rear_axle[1], observation.headings[i, 0]),
                    (goal_image[0], goal_image[1], goal[2]), geometry.min_turning_radius)
        self.followers[i] = PathFollower(path, geometry.truck_wheelbase, params.goal, params.grid.v_max,
                                         params.grid.phi_max)
        self.planned_goal[i] = observation.goal_index[i]
        self.initial_path_lengths[i].setdefault(int(observation.goal_index[i]), path.length)

    def decide(self, observation: Observation) -> Command:
        n = len(self.context.geometries)
        speed, steering = np.zeros(n), np.zeros(n)
        replanned = np.zeros(n, dtype=bool)
        for i in np.flatnonzero(observation.active):
            heading = float(observation.headings[i, 0])
            if self.followers[i] is None or self.planned_goal[i] != observation.goal_index[i]:
                self._plan(i, observation)
                replanned[i] = True
            follower = self.followers[i]
            result = follower.update(follower.localize(self.context.world, observation.rear_axle[i]), heading)
            if result.needs_replan or result.arc_length > follower.path.length:
                self._plan(i, observation)
                replanned[i] = True
                follower = self.followers[i]
                result = follower.update(follower.localize(self.context.world, observation.rear_axle[i]), heading)
            speed[i], steering[i] = self.speed, result.steering
        return Command(speed=speed, steering=steering, goal_steering=steering.copy(), replanned=replanned)
