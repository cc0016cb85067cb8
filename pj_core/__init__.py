"""The controller, the kinematic twin, the run judge and the scenarios: numpy and scipy only.

Exported names (`from pj_core import Twin, load_preset`) are imported on first use, so that importing one module
of the package (the `pj` command reads `pj_core.run` to build its options) does not import the rest. A name is
never a module's name (pj_core.twin stays the module). ARCHITECTURE.md: an __init__ imports only from its own
package.
"""

from __future__ import annotations

import importlib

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
    "save_scenario": "pj_core.scenario_io",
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

__all__ = sorted(_EXPORTS)


def __getattr__(name: str):
    """Import an exported name's module on first use (PEP 562) and keep the name here."""
    if name not in _EXPORTS:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    module, _, attribute = _EXPORTS[name].partition(":")
    value = getattr(importlib.import_module(module), attribute or name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted({*globals(), *_EXPORTS})
