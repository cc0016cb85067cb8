"""Gymnasium and PettingZoo environments over the three simulators (the optional `envs` extra).

    train.py      `pj/BaggageTrain-v0` (gymnasium): one baggage train, any simulator
    fleet.py      `BaggageFleetEnv` (PettingZoo ParallelEnv): a fleet, one agent per HAV
    session.py    one run of a simulator stepped from outside; the default reward; the judge's step report
    spaces.py     observation and action spaces in real units;  scenarios.py  the random baggage scenarios
    render.py     rgb_array frames: MuJoCo's renderer (physics), a top view (twins)

pj_envs imports pj_core, pj_mujoco, gymnasium, pettingzoo and numpy; never pj_studies or the application.
Importing the package registers `pj/BaggageTrain-v0` with gymnasium: the one import a package __init__ of this
project makes (ARCHITECTURE.md); the entry point is a string, so the environment's module loads on gym.make.
"""

import gymnasium

gymnasium.register(id="pj/BaggageTrain-v0", entry_point="pj_envs.train:BaggageTrainEnv")
