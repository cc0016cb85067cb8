"""Scenario files for the physics side: shipped names and vehicle presets (issue 4).

`load(name_or_path)` accepts a shipped scenario name (`three-havs`, `ten-havs`, the files in
pj_mujoco/data/scenarios) or a path to a scenario JSON file (format: pj_core.scenario). HAVs may give a
vehicle `preset` instead of `lengths`; its kinematic lengths come from `pj_mujoco.vehicle_spec`.
"""

from __future__ import annotations

from pathlib import Path

from pj_core.scenario import SCENARIO_DIR as CORE_SCENARIO_DIR
from pj_core.scenario import Scenario, load_scenario
from pj_mujoco.vehicle_spec import kinematic_lengths, preset

SCENARIO_DIR = Path(__file__).parent / "data" / "scenarios"


def shipped() -> dict[str, Path]:
    """Scenario name -> file, the physics scenes first."""
    files = {p.stem: p for p in sorted(CORE_SCENARIO_DIR.glob("*.json"))}
    files.update({p.stem: p for p in sorted(SCENARIO_DIR.glob("*.json"))})
    return files


def preset_lengths(name: str) -> tuple[float, ...]:
    """Kinematic lengths (l0, l1, ...) of a vehicle preset."""
    return kinematic_lengths(preset(name))


def load(name_or_path: str | Path) -> Scenario:
    """A shipped scenario by name, or a scenario file; ValueError names what is wrong and where."""
    files = shipped()
    path = files.get(str(name_or_path), Path(name_or_path))
    if not path.is_file():
        raise ValueError(f"unknown scenario {str(name_or_path)!r}: not a file and not one of {sorted(files)}")
    return load_scenario(path, resolve_preset=preset_lengths)
