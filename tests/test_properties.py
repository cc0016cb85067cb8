"""Property tests: the paper's guarantee holds for what is executed (section 4.5).

Whatever the situation, the action the controller executes never jackknifes a HAV and never makes two
footprints overlap in the next step.
"""

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from pj_core import kinematics
from pj_core.controller import Observation, PreventJack
from pj_core.metrics import overlapping_pairs
from pj_core.vehicle import HAVGeometry, articulation
from pj_core.world import World

lengths = st.lists(st.floats(2.0, 12.0), min_size=2, max_size=6).map(tuple)
limit = math.pi / 2


@st.composite
def situations(draw):
    n = draw(st.integers(1, 4))
    geometries = [HAVGeometry(draw(lengths)) for _ in range(n)]
    width = 1 + max(g.n_trailers for g in geometries)
    positions, headings = [], []
    for geometry in geometries:
        for _ in range(50):  # place without footprint overlap, close enough to interact
            p = np.array([draw(st.floats(0, 60)), draw(st.floats(0, 60))])
            if all(np.linalg.norm(p - q) > geometry.collision_radius + r + 1e-6
                   for q, r in zip(positions, [g.collision_radius for g in geometries], strict=False)):
                break
        else:
            p = np.array([1000.0 * (len(positions) + 1), 0.0])
        positions.append(p)
        theta = [draw(st.floats(-math.pi, math.pi))]
        for _ in range(width - 1):  # articulations up to the limit
            theta.append(theta[-1] + draw(st.floats(-limit + 1e-3, limit - 1e-3)))
        headings.append(theta)
    goals = np.array([[draw(st.floats(-100, 100)), draw(st.floats(-100, 100)), draw(st.floats(-3, 3))]
                      for _ in range(n)])
    torus = draw(st.booleans())
    return geometries, np.array(positions), np.array(headings), goals, torus


@settings(max_examples=120, deadline=None)
@given(situations())
def test_no_executed_action_jackknifes_or_overlaps_a_footprint(situation):
    geometries, positions, headings, goals, torus = situation
    world = World("torus", 500.0) if torus else World()
    controller = PreventJack(geometries, world=world)
    n = len(geometries)
    obs = Observation(positions, headings, goals, np.zeros(n, int), np.ones(n, bool))
    decision = controller.decide(obs)
    lengths = controller.lengths
    _, after = kinematics.step(positions, headings, lengths, decision.speed, decision.steering, 0.05)
    new_positions, _ = kinematics.truck_arc(positions, headings[:, 0], np.tan(decision.steering) / lengths[:, 0],
                                            decision.speed * 0.05)
    was_jackknifed = (np.abs(articulation(headings)) > limit) & controller.valid
    now_jackknifed = (np.abs(articulation(after)) > limit) & controller.valid
    assert not (now_jackknifed & ~was_jackknifed).any()
    radii = controller.radii
    assert overlapping_pairs(new_positions, radii, world) <= overlapping_pairs(positions, radii, world)
    assert (decision.speed >= 0).all() and (np.abs(decision.steering) <= math.radians(50) + 1e-12).all()
