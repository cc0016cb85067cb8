"""The controller, the kinematic twin, the run judge and the scenarios: numpy and scipy only.

Exported names (`from pj_core import Twin, load_preset`) are imported on first use, so that importing one module
of the package (the `pj` command reads `pj_core.run` to build its options) does not import the rest. A name is
never a module's name (pj_core.twin stays the module). ARCHITECTURE.md: an __init__ imports nothing of the
project but pj_core.exports (lazy_exports).
"""

from __future__ import annotations

from pj_core.exports import lazy_exports

_EXPORTS = {
    "ControllerParams": "pj_core.params",
    "load_preset": "pj_core.params",
    "save_preset": "pj_core.params",
    "HAVGeometry": "pj_core.vehicle",
    "World": "pj_core.world",
    "HAVTask": "pj_core.scenario",
    "Scenario": "pj_core.scenario",
    "random_scenario": "pj_core.scenario_random",
    "scenario_from_dict": "pj_core.scenario_io",
    "scenario_to_dict": "pj_core.scenario_io",
    "write_scenario": "pj_core.scenario_io",
    "PreventJack": "pj_core.controller",
    "RunParams": "pj_core.run",
    "RunResult": "pj_core.run",
    "Twin": "pj_core.twin",
    "ActuatedTwin": "pj_core.actuated_twin",
    "Command": "pj_core.protocol",
    "ControlContext": "pj_core.protocol",
    "Controller": "pj_core.protocol",
    "ControllerSpec": "pj_core.protocol",
    "load_controller": "pj_core.protocol",
    "PathFollowing": "pj_core.reference",
}
"""Exported name -> "module" or "module:attribute" of this package."""

__getattr__, __dir__, __all__ = lazy_exports(__name__, _EXPORTS)
