"""Gymnasium and PettingZoo environments over the three simulators (the optional `envs` extra).

    train.py      `pj/BaggageTrain-v0` (gymnasium): one baggage train, any simulator
    fleet.py      `BaggageFleetEnv` (PettingZoo ParallelEnv): a fleet, one agent per HAV
    session.py    one run of a simulator stepped from outside; the default reward; the judge's step report
    spaces.py     observation and action spaces in real units;  scenarios.py  the random baggage scenarios
    render.py     rgb_array frames: MuJoCo's renderer (physics), a top view (twins)

pj_envs imports pj_core, pj_mujoco, gymnasium, pettingzoo and numpy; never pj_studies or the application.
Importing the package registers `pj/BaggageTrain-v0` with gymnasium: the one import of another library a package
__init__ of this project makes (ARCHITECTURE.md); the entry point is a string, so the environment's module loads
on gym.make. The exported names (`from pj_envs import BaggageFleetEnv`) are imported on first use, as in every
package of the project; a name is never a module's name.
"""

import gymnasium

from pj_core.exports import lazy_exports

gymnasium.register(id="pj/BaggageTrain-v0", entry_point="pj_envs.train:BaggageTrainEnv")

_EXPORTS = {
    "BaggageTrainEnv": "pj_envs.train",
    "BaggageFleetEnv": "pj_envs.fleet",
}
"""Exported name -> "module" or "module:attribute" of this package."""

__getattr__, __dir__, __all__ = lazy_exports(__name__, _EXPORTS)
