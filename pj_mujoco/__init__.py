"""The physics backend: MuJoCo models of baggage tractors (MjSpec), the physics scene, the comparison.

    compare_simulators   pj_mujoco.compare.compare: one scenario in the twin, the actuated twin and MuJoCo
    vehicle_preset       pj_mujoco.vehicle_spec.preset: a physical vehicle by name

Exported names (`from pj_mujoco import PhysicsScene, compare_simulators`) are imported on first use, so that
importing one module of the package (the `pj` command reads `pj_mujoco.params` to build its options) does not
import the rest (MuJoCo reads MUJOCO_GL when it is imported, and `pj view --png` sets it first). A name is never
a module's name (pj_mujoco.compare stays the module). ARCHITECTURE.md: an __init__ imports only from its own
package.
"""

from __future__ import annotations

import importlib

_EXPORTS = {
    "PhysicsParams": "pj_mujoco.params",
    "COMPARISON_RUN": "pj_mujoco.params",
    "PhysicsScene": "pj_mujoco.scene",
    "PhysicsDiverged": "pj_mujoco.scene",
    "Comparison": "pj_mujoco.compare",
    "compare_simulators": "pj_mujoco.compare:compare",
    "VehicleSpec": "pj_mujoco.vehicle_spec",
    "TractorSpec": "pj_mujoco.vehicle_spec",
    "CartSpec": "pj_mujoco.vehicle_spec",
    "vehicle_preset": "pj_mujoco.vehicle_spec:preset",
    "fleet_spec": "pj_mujoco.mjcf",
    "vehicle_model": "pj_mujoco.mjcf",
    "identify_actuators": "pj_mujoco.identify",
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
