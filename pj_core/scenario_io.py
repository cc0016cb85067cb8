"""Scenario files: JSON, headings in degrees there and radians everywhere inside.

    {"name": "crossing-two",
     "world": {"kind": "plane", "size": null},
     "havs": [{"name": "a", "preset": "baggage-2cart", "lengths": [1.8, 1.3, 2.4, 1.3, 2.4],
               "start": {"x": -30, "y": 0, "heading_deg": 0},
               "goals": [{"x": 30, "y": 0, "heading_deg": 0}, {"x": -30, "y": 0, "heading_deg": 180}]}]}

A HAV may give "preset" without "lengths"; pj_core then needs a `resolve_preset` callable (the MuJoCo
side has one) to turn the preset name into lengths. A degree value in a file converts back to the same
radian value to within a few ulp, not always bit for bit (180/π is not exact in binary).
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

from pj_core.checks import is_integer
from pj_core.scenario import HAVTask, Pose, Scenario
from pj_core.vehicle import HAVGeometry
from pj_core.world import World

PresetResolver = Callable[[str], Sequence[float]]
"""Turns a vehicle preset name (e.g. "baggage-2cart") into its kinematic lengths (l0, l1, ..., lN) [m]."""


def scenario_to_dict(scenario: Scenario) -> dict[str, Any]:
    """The file form (module docstring): headings in degrees, plain JSON types."""
    data: dict[str, Any] = {"name": scenario.name}
    if scenario.description:
        data["description"] = scenario.description
    if scenario.seed is not None:
        data["seed"] = scenario.seed
    data["world"] = scenario.world.to_dict()
    data["havs"] = [_hav_to_dict(hav) for hav in scenario.havs]
    return data


def scenario_from_dict(data: Any, resolve_preset: PresetResolver | None = None) -> Scenario:
    """Build and validate a scenario from its file form; ValueError names the offending field.

    resolve_preset: turns a preset name into lengths, for HAVs that give "preset" but no "lengths".
    """
    _check_keys(data, "scenario", required=("world", "havs"), optional=("name", "seed", "description"))
    name = _string(data.get("name", ""), "name")
    description = _string(data.get("description", ""), "description")
    seed = data.get("seed")
    if seed is not None and not (is_integer(seed)):
        raise ValueError(f"seed must be an integer or null; got {seed!r}")
    world = _world_from_dict(data["world"])
    havs_data = data["havs"]
    if not isinstance(havs_data, list) or not havs_data:
        raise ValueError(f"havs must be a non-empty list of HAVs; got {havs_data!r}")
    havs = tuple(_hav_from_dict(hav, f"havs[{i}]", resolve_preset) for i, hav in enumerate(havs_data))
    return Scenario(world=world, havs=havs, name=name, seed=seed, description=description)


def write_scenario(scenario: Scenario, path: str | Path) -> None:
    """Write `scenario` as a readable JSON file (one HAV field per line)."""
    Path(path).write_text(_format_json(scenario_to_dict(scenario)), encoding="utf-8")


def read_scenario(path: str | Path, resolve_preset: PresetResolver | None = None) -> Scenario:
    """Read and validate a scenario file. Every problem is a one-line ValueError that starts with the path.

    JSON's non-standard NaN / Infinity literals are refused (the message names the field); so are
    unknown keys, missing keys, bad lengths (via HAVGeometry) and overlapping footprints.
    """
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except UnicodeDecodeError as error:
        raise ValueError(f"{path}: the scenario file is not UTF-8 text (byte {error.start}: {error.reason})") from None
    except OSError as error:
        raise ValueError(f"{path}: cannot read scenario file ({error.strerror or error})") from error
    try:
        data = json.loads(text, parse_constant=_JSONConstant)
        return scenario_from_dict(data, resolve_preset=resolve_preset)
    except json.JSONDecodeError as error:
        where = f"line {error.lineno} column {error.colno}"
        raise ValueError(f"{path}: invalid JSON at {where}: {error.msg}") from None
    except (ValueError, TypeError) as error:
        message = " ".join(str(error).split())
        raise ValueError(f"{path}: {message}") from None


# --- helpers: the file form -----------------------------------------------------------------------

_POSE_KEYS = ("x", "y", "heading_deg")


class _JSONConstant:
    """Stands in for a JSON NaN / Infinity literal so that the field check names where it was."""

    def __init__(self, name: str) -> None:
        self.name = name

    def __repr__(self) -> str:
        return self.name


def _check_keys(data: Any, where: str, required: tuple[str, ...], optional: tuple[str, ...] = ()) -> None:
    if not isinstance(data, Mapping):
        raise ValueError(f"{where} must be a JSON object; got {data!r}")
    allowed = sorted(required + optional)
    for key in data:
        if key not in allowed:
            raise ValueError(f"{where}: unknown key {key!r}; allowed: {allowed}")
    for key in required:
        if key not in data:
            raise ValueError(f"{where}: missing required key {key!r}")


def _number(value: Any, where: str) -> float:
    if isinstance(value, _JSONConstant):
        raise ValueError(f"{where} is the JSON literal {value.name}; every number must be finite")
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise ValueError(f"{where} must be a number; got {value!r}")
    try:
        value = float(value)
    except OverflowError:
        raise ValueError(f"{where} is {value:.3e}; every number must be finite (and fit a float)") from None
    if not math.isfinite(value):
        raise ValueError(f"{where} is {value}; every number must be finite")
    return value


def _string(value: Any, where: str) -> str:
    if not isinstance(value, str):
        raise ValueError(f"{where} must be a string; got {value!r}")
    return value


def _world_from_dict(data: Any) -> World:
    _check_keys(data, "world", required=("kind",), optional=("size",))
    kind = data["kind"]
    if kind not in ("plane", "torus"):
        raise ValueError(f"world.kind must be 'plane' or 'torus'; got {kind!r}")
    size = data.get("size")
    if size is not None:
        size = _number(size, "world.size")
    try:
        return World(kind=kind, size=size)
    except ValueError as error:
        raise ValueError(f"world: {error}") from None


def _pose_from_dict(data: Any, where: str) -> Pose:
    _check_keys(data, where, required=_POSE_KEYS)
    x, y, heading_deg = (_number(data[key], f"{where}.{key}") for key in _POSE_KEYS)
    return (x, y, math.radians(heading_deg))


def _pose_to_dict(pose: Pose) -> dict[str, float]:
    x, y, heading = pose
    return {"x": x, "y": y, "heading_deg": math.degrees(heading)}


def _hav_from_dict(data: Any, where: str, resolve_preset: PresetResolver | None) -> HAVTask:
    _check_keys(data, where, required=("start", "goals"), optional=("name", "lengths", "preset"))
    name = _string(data.get("name", ""), f"{where}.name")
    preset = data.get("preset")
    if preset is not None:
        preset = _string(preset, f"{where}.preset")
    if "lengths" in data:
        source = f"{where}.lengths"
        lengths = data["lengths"]
        if not isinstance(lengths, list):
            raise ValueError(f"{source} must be a list of wheelbases [m]; got {lengths!r}")
        lengths = [_number(length, f"{source}[{j}]") for j, length in enumerate(lengths)]
    elif preset is not None:
        source = f"{where}.lengths (from preset {preset!r})"
        if resolve_preset is None:
            raise ValueError(
                f"{where}: gives preset {preset!r} but no 'lengths', and no resolve_preset was passed "
                "to turn the preset into lengths"
            )
        try:
            lengths = tuple(resolve_preset(preset))
        except (KeyError, ValueError, TypeError) as error:
            raise ValueError(f"{where}.preset {preset!r} could not be resolved: {error}") from None
    else:
        raise ValueError(f"{where}: missing required key 'lengths' (or a 'preset' to resolve them from)")
    try:
        geometry = HAVGeometry(lengths=tuple(lengths))
    except (TypeError, ValueError) as error:
        raise ValueError(f"{source}: {error}") from None
    start = _pose_from_dict(data["start"], f"{where}.start")
    goals = data["goals"]
    if not isinstance(goals, list) or not goals:
        raise ValueError(f"{where}.goals must be a non-empty list of poses; got {goals!r}")
    goals = tuple(_pose_from_dict(goal, f"{where}.goals[{k}]") for k, goal in enumerate(goals))
    return HAVTask(geometry=geometry, start=start, goals=goals, name=name, preset=preset)


def _hav_to_dict(hav: HAVTask) -> dict[str, Any]:
    data: dict[str, Any] = {"name": hav.name}
    if hav.preset is not None:
        data["preset"] = hav.preset
    data["lengths"] = list(hav.geometry.lengths)
    data["start"] = _pose_to_dict(hav.start)
    data["goals"] = [_pose_to_dict(goal) for goal in hav.goals]
    return data


def _format_json(data: dict[str, Any]) -> str:
    """JSON with one top-level field per line and one line per HAV field (poses stay on one line)."""

    def dump(value: Any) -> str:
        return json.dumps(value, allow_nan=False, ensure_ascii=False)

    lines = ["{"]
    top = [(key, value) for key, value in data.items() if key != "havs"]
    for key, value in top:
        lines.append(f"  {dump(key)}: {dump(value)},")
    lines.append('  "havs": [')
    for i, hav in enumerate(data["havs"]):
        lines.append("    {")
        fields = list(hav.items())
        for j, (key, value) in enumerate(fields):
            comma = "," if j < len(fields) - 1 else ""
            if key == "goals":
                goals = ",\n".join(f"        {dump(goal)}" for goal in value)
                lines.append(f"      {dump(key)}: [\n{goals}\n      ]{comma}")
            else:
                lines.append(f"      {dump(key)}: {dump(value)}{comma}")
        lines.append("    }" + ("," if i < len(data["havs"]) - 1 else ""))
    lines.append("  ]")
    lines.append("}")
    return "\n".join(lines) + "\n"
