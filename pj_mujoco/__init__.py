"""The physics backend: MuJoCo models of baggage tractors (MjSpec), the physics scene, the comparison.

    compare_simulators   pj_mujoco.harness.compare.compare: one scenario in the twin, the actuated twin and MuJoCo
    vehicle_preset       pj_mujoco.model.vehicle_spec.preset: a physical vehicle by name

Exported names (`from pj_mujoco import PhysicsScene, compare_simulators`) are imported on first use, so that
importing one module of the package (the `pj` command reads `pj_mujoco.params` to build its options) does not
import the rest (MuJoCo reads MUJOCO_GL when it is imported, and `pj view --png` sets it first). A name is never
a module's name (pj_mujoco.harness.compare stays the module). ARCHITECTURE.md: an __init__ imports nothing of the
project but pj_core.exports (lazy_exports).
"""

from __future__ import annotations

from pj_core.exports import lazy_exports

_EXPORTS = {
    "PhysicsParams": "pj_mujoco.params",
    "COMPARISON_RUN": "pj_mujoco.params",
    "PhysicsScene": "pj_mujoco.sim.scene",
    "PhysicsDiverged": "pj_mujoco.sim.scene",
    "Comparison": "pj_mujoco.harness.compare",
    "compare_simulators": "pj_mujoco.harness.compare:compare",
    "VehicleSpec": "pj_mujoco.model.vehicle_spec",
    "TractorSpec": "pj_mujoco.model.vehicle_spec",
    "CartSpec": "pj_mujoco.model.vehicle_spec",
    "vehicle_preset": "pj_mujoco.model.vehicle_spec:preset",
    "fleet_spec": "pj_mujoco.model.mjcf",
    "vehicle_model": "pj_mujoco.model.mjcf",
    "identify_actuators": "pj_mujoco.identify.actuators",
}
"""Exported name -> "module" or "module:attribute" of this package."""

__getattr__, __dir__, __all__ = lazy_exports(__name__, _EXPORTS)
