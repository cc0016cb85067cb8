"""The shipped scenario catalogue: every scenario file of the testbed, by name.

`find(name_or_path)` accepts a shipped scenario name (the files in pj_app/data/scenarios: `three-havs`,
`ten-havs`, `crossing-two`) or a path to a scenario JSON file (format: `pj_core.scenario_io`). HAVs may
give a vehicle `preset` instead of `lengths`; its kinematic lengths come from `pj_mujoco.model.vehicle_spec`.
"""

from __future__ import annotations

from pathlib import Path

from pj_core.scenario import Scenario
from pj_core.scenario_io import read_scenario
from pj_mujoco.model.vehicle_spec import kinematic_lengths, preset

SCENARIO_DIR = Path(__file__).parent / "data" / "scenarios"
"""Where the shipped scenarios live (package data)."""


def shipped() -> dict[str, Path]:
    """Scenario name -> file."""
    return {p.stem: p for p in sorted(SCENARIO_DIR.glob("*.json"))}


def preset_lengths(name: str) -> tuple[float, ...]:
    """Kinematic lengths (l0, l1, ...) of a vehicle preset."""
    return kinematic_lengths(preset(name))


def find(name_or_path: str | Path) -> Scenario:
    """A shipped scenario by name, or a scenario file; ValueError names what is wrong and where."""
    files = shipped()
    path = files.get(str(name_or_path), Path(name_or_path))
    if not path.is_file():
        raise ValueError(f"unknown scenario {str(name_or_path)!r}: not a file and not one of {sorted(files)}")
    return read_scenario(path, resolve_preset=preset_lengths)
