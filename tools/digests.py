"""Digests of pinned runs in every simulator: a restructuring that changes no behaviour leaves them all equal.

    PYTHONPATH=. .venv/bin/python tools/digests.py --out before.json           # on the old commit
    PYTHONPATH=. .venv/bin/python tools/digests.py --against before.json       # on the new one: what differs
    PJ_KERNELS=numpy PYTHONPATH=. .venv/bin/python tools/digests.py ...        # the numpy reference

Each entry is a SHA-256 over a run's trace columns (the bytes of every array), its summary (without wall-clock
times) and its events (step, HAV, other HAV, kind), or over a study row (without wall-clock times). The runs:
the ideal twin on random torus scenarios with the baseline, tuned and physical presets; the comparison of
three-havs in all three simulators with the baggage-tractor and physical presets (runs and measures); the
split physics model of ten-havs on two threads; the actuated twin at a 5 ms timestep; validation and
avoid-jack study rows; a Gymnasium environment's observations. About two minutes on one core.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import math
import sys
from pathlib import Path

import numpy as np

WALL_CLOCK = {"traceback", "wall_time_s", "real_time_factor", "physics_s", "controller_s", "actuated_s",
              "physics_real_time_factor", "twin_wall_time_s", "actuated_wall_time_s", "physics_wall_time_s"}
"""Summary and row fields that measure the machine, not the run."""

EVENT_KINDS = {"collision": "footprint", "chain_collision": "chain"}
"""Older spellings of the event kinds, so that digests compare across the rename."""


def _hash(value) -> str:
    return hashlib.sha256(json.dumps(value, sort_keys=True, default=_plain).encode()).hexdigest()[:16]


def _plain(value):
    if isinstance(value, np.ndarray):
        if value.dtype == object:  # strings or lists: their values, not their addresses
            return [_plain(item) if isinstance(item, np.ndarray | np.generic) else item for item in value.tolist()]
        return hashlib.sha256(np.ascontiguousarray(value).tobytes()).hexdigest()
    if isinstance(value, np.generic):
        return value.item()
    if hasattr(value, "value"):  # an enum
        return value.value
    if hasattr(value, "__dataclass_fields__"):
        return {name: getattr(value, name) for name in value.__dataclass_fields__}
    return str(value)


def _event(event) -> tuple:
    get = event.get if isinstance(event, dict) else lambda key, default=None: getattr(event, key, default)
    kind = get("event", None) or get("kind")
    kind = getattr(kind, "value", kind)
    if isinstance(kind, str) and kind.startswith("arrived at goal "):
        kind, goal = "arrival", int(kind.rsplit(" ", 1)[1])
    elif kind in ("arrival", "arrived"):
        goal = get("goal")
    else:
        goal = None
    if kind == "all moving actions blocked":
        kind = "blocked"
    return (int(get("step")), int(get("hav")), get("other"), EVENT_KINDS.get(kind, kind), goal)


def _summary(summary: dict) -> dict:
    return {key: value for key, value in summary.items() if key not in WALL_CLOCK}


def run_digest(result) -> dict[str, str]:
    return {"trace": _hash({name: np.asarray(values) for name, values in sorted(result.trace.items())}),
            "summary": _hash(_summary(result.summary)),
            "events": _hash([_event(e) for e in result.events])}


RENAMED = {"twin-physics": "twin_physics", "actuated-physics": "actuated_physics", "twin-actuated": "twin_actuated",
           "_chain_collision_events": "_chain_events", "_collision_events": "_footprint_events",
           "chain_collision@": "chain@", "collision@": "footprint@"}
"""Older spellings in the comparison's tables (pair names, event columns and texts), so that digests compare across
the rename: a frame's digest is taken over its values in today's spelling."""


def _spelled(text: str) -> str:
    for old, new in RENAMED.items():
        if old in text and new not in text:
            text = text.replace(old, new)
    return text


def _frame(frame) -> str:
    columns = {}
    for column in frame.columns:
        values = frame[column].to_numpy()
        if values.dtype == object:
            values = np.array([_spelled(v) if isinstance(v, str) else v for v in values], dtype=object)
        columns[_spelled(str(column))] = values
    return _hash({column: columns[column] for column in sorted(columns)})


def _row(row: dict) -> str:
    clean = {}
    for key, value in row.items():
        if key in WALL_CLOCK or key.endswith("wall_time_s"):
            continue
        if isinstance(value, float) and math.isnan(value):
            value = None
        clean[key] = value
    return _hash(clean)


def digests() -> dict[str, object]:
    import pj_kernels

    pj_kernels.install()
    out: dict[str, object] = {}
    from pj_core.params import load_preset
    from pj_core.run import RunParams
    from pj_core.scenario_random import random_scenario
    from pj_core.twin import Twin

    for preset, n, seeds, cap in (("baseline", 2, (0, 1, 2, 3), 3000), ("baseline", 5, (7,), 3000),
                                  ("tuned", 3, (11,), 2000), ("physical", 3, (11, 12), 2000)):
        for seed in seeds:
            scenario = random_scenario(n, 0.12, world="torus", seed=seed)
            result = Twin(scenario, load_preset(preset), RunParams(max_steps=cap)).run()
            out[f"twin/{preset}/n{n}/seed{seed}"] = run_digest(result)

    from pj_mujoco.params import COMPARISON_RUN, PhysicsParams

    try:  # the modules before and after the restructuring
        from pj_mujoco.actuated import actuated_twin
        from pj_mujoco.scene import PhysicsScene

        from pj_app.scenarios import load as load_scenario
        from pj_mujoco import compare
    except ImportError:
        from pj_app.scenarios import find as load_scenario
        from pj_mujoco.harness import compare
        from pj_mujoco.harness.actuated import actuated_twin
        from pj_mujoco.sim.scene import PhysicsScene

    for preset in ("baggage-tractor", "physical"):
        result = compare.compare(load_scenario("three-havs"), load_preset(preset), COMPARISON_RUN, context_hav=None)
        for name, run in result.runs.items():
            out[f"compare/three-havs/{preset}/{name}"] = run_digest(run)
        out[f"compare/three-havs/{preset}/per_pair"] = _frame(result.per_pair)
        out[f"compare/three-havs/{preset}/per_hav"] = _frame(result.per_hav)
        out[f"compare/three-havs/{preset}/divergence"] = _frame(result.divergence)

    scene = PhysicsScene(load_scenario("ten-havs"), load_preset("baggage-tractor"), RunParams(max_steps=400),
                         PhysicsParams(split_vehicles=True, threads=2))
    out["physics/split/ten-havs/400"] = run_digest(scene.run())
    scene = PhysicsScene(load_scenario("three-havs"), load_preset("baggage-tractor"), RunParams(max_steps=400),
                         PhysicsParams(timestep=0.005))
    out["physics/fleet/three-havs/5ms/400"] = run_digest(scene.run())

    twin = actuated_twin(load_scenario("three-havs"), load_preset("baggage-tractor"), RunParams(max_steps=1500),
                         PhysicsParams(timestep=0.005))
    out["actuated/three-havs/5ms"] = run_digest(twin.run())

    from pj_studies.validation import VALIDATION, ValidationTask, execute_validation

    for preset in ("baggage-tractor", "physical"):
        for n, seed in ((1, 3), (2, 5)):
            task = ValidationTask("validate", f"n{n}", n, 0.12, seed, 800, load_preset(preset).to_dict(),
                                  preset=preset, vehicle_presets=VALIDATION.vehicle_presets)
            row = execute_validation(task)
            assert row["outcome"] != "error", row["error"]
            out[f"study/validate/{preset}/n{n}/seed{seed}"] = _row(row)

    from pj_studies.runs import RunTask, execute_task

    for seed in range(4):
        task = RunTask("avoid-jack", "n2-rho0.12", 2, 0.12, seed, 3000, load_preset("baseline").to_dict())
        out[f"study/avoid-jack/n2/seed{seed}"] = _row(execute_task(task))

    import gymnasium as gym

    import pj_envs  # noqa: F401  (registers the environment)

    for simulator in ("twin", "physics"):
        env = gym.make("pj/BaggageTrain-v0", simulator=simulator)
        observation, _ = env.reset(seed=3)
        observations = [observation]
        rewards = []
        for _ in range(60):
            observation, reward, terminated, truncated, _ = env.step(np.array([1.5, 0.2]))
            observations.append(observation)
            rewards.append(reward)
            if terminated or truncated:
                break
        env.close()
        out[f"env/{simulator}"] = _hash([observations, rewards])
    return out


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", type=Path, help="write the digests to this JSON file")
    parser.add_argument("--against", type=Path, help="compare with digests written earlier; exit 1 on a difference")
    args = parser.parse_args(argv)
    now = digests()
    if args.out:
        args.out.write_text(json.dumps(now, indent=1, sort_keys=True) + "\n")
        print(f"wrote {len(now)} digests to {args.out}")
    if args.against:
        before = json.loads(args.against.read_text())
        differ = [key for key in sorted(set(before) | set(now)) if before.get(key) != now.get(key)]
        for key in differ:
            print(f"differs: {key}: {before.get(key)} -> {now.get(key)}")
        print(f"{len(now) - len(differ)} of {len(set(before) | set(now))} digests equal")
        return 1 if differ else 0
    return 0


if __name__ == "__main__":
    sys.exit(main())
