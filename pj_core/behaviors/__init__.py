"""The six behaviors of Prevent-Jack (paper section 4), one module each.

Each turns a situation into a context map over the action grid: (H, n_v, n_φ) arrays, one map per HAV,
of danger (to block actions) or interest (to choose among the rest) values in [0, 1].

    goal.py          interest  Dubins goal attraction             4.1, eq. 7-11
    jackknife.py     danger    jackknife prevention               4.2.1, eq. 3-4
    straighten.py    interest  straightening attraction           4.2.2, eq. 12-13
    collision.py     danger    collision prevention               4.3.1, eq. 5
    evade.py         interest  evade attraction                   4.3.2, eq. 14-15
    progress.py      interest  progress attraction                4.4, eq. 16

The physical controller (ours, opt-in: `PhysicalParams`) adds:

    braking.py       danger    collision prevention over the braking rollout, others swept along
                               their velocities (replaces collision.py's check)
    jackknife.py     danger    `predicted_jackknife_danger`: articulation along the braking rollout
                               under the steering-rate limit (replaces the one-step check)
    feasibility.py   danger    friction (v² tan|φ| / l0 ≤ a_lat) and goal slowdown
"""
