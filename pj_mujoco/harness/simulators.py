"""The simulators, by name: the one registry the comparison, the studies, the goldens and the environments use.

    twin      the ideal kinematic twin (the paper's simulation: speed and steering act at once), `pj_core.twin`
    actuated  the actuated twin: the same kinematics driven through the vehicles' identified actuators, on the
              physics' clocks (`pj_core.actuated_twin`, built by `pj_mujoco.harness.actuated`)
    physics   MuJoCo (`pj_mujoco.sim.scene.PhysicsScene`)

Every simulator is built from the same arguments (`build`) and runs the same way: `run(context_hav=…,
on_step=…)` to the end, or `steps(monitor)` stepped from outside (the environments); each owns `scenario`,
`params`, `run_params` and `controller`. The compared pairs (A, B), B measured against A:

    twin_actuated     what the actuator limits do (the paper's acceleration finding)
    actuated_physics  the error of the kinematic model itself (slip, hitch dynamics, contacts)
    twin_physics      what a user of the paper's kinematic results gets in reality

Adding a simulator is one `Simulator` entry here (a factory with these arguments) and, if it should be compared,
its pairs in `PAIRS`. The factories import what they build on first use, so that reading the names (the `pj`
command's options) imports no MuJoCo.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from typing import Any


def _twin(scenario, params, run, physics, controller, specs):
    from pj_core.twin import Twin

    return Twin(scenario, params, run, controller=controller)


def _actuated(scenario, params, run, physics, controller, specs):
    from pj_mujoco.harness.actuated import actuated_twin

    return actuated_twin(scenario, params, run, physics, controller=controller)


def _physics(scenario, params, run, physics, controller, specs):
    from pj_mujoco.sim.scene import PhysicsScene

    return PhysicsScene(scenario, params, run, physics, specs=specs, controller=controller)


@dataclass(frozen=True)
class Simulator:
    """One simulator of the registry.

    name         how it is named everywhere (options, table columns, file names)
    description  one line for help texts
    factory      (scenario, params, run, physics, controller, specs) -> the simulator, ready to run
    physical     it runs MuJoCo (a plane world, vehicle presets, PhysicsParams apply)
    """

    name: str
    description: str
    factory: Callable[..., Any]
    physical: bool = False


SIMULATORS = {simulator.name: simulator for simulator in (
    Simulator("twin", "the ideal kinematic twin (the paper's simulation)", _twin),
    Simulator("actuated", "the kinematic twin through the vehicles' identified actuators", _actuated),
    Simulator("physics", "MuJoCo", _physics, physical=True),
)}
"""Every simulator by name, in the order tables list them."""

NAMES = tuple(SIMULATORS)
"""The simulators' names: twin, actuated, physics."""

PAIRS = (("twin", "physics"), ("actuated", "physics"), ("twin", "actuated"))
"""The compared pairs (A, B); measures are B relative to A."""


def pair_name(a: str, b: str) -> str:
    """"twin_physics": a pair as it is named in every table (the per-pair rows and the study columns)."""
    return f"{a}_{b}"


PAIR_NAMES = tuple(pair_name(a, b) for a, b in PAIRS)


def simulator(name: str) -> Simulator:
    """The simulator called `name`; ValueError naming the known ones."""
    if name not in SIMULATORS:
        raise ValueError(f"unknown simulator {name!r}; known: {', '.join(NAMES)}")
    return SIMULATORS[name]


def check_names(names: Iterable[str], option: str = "simulators", *, at_least: int = 1) -> tuple[str, ...]:
    """`names` as a tuple, each known and none repeated, at least `at_least` of them; ValueError naming `option`
    and the known simulators otherwise."""
    names = tuple(names)
    unknown = [name for name in names if name not in SIMULATORS]
    if unknown or len(set(names)) != len(names) or len(names) < at_least:
        need = f"at least {at_least} different names" if at_least > 1 else "different names"
        raise ValueError(f"{option} must list {need} of {', '.join(NAMES)}; got {', '.join(names) or 'none'}")
    return names


def build(name: str, scenario, params, run, physics, *, controller=None, specs: Sequence | None = None):
    """The simulator `name` for `scenario`, ready to run (`Simulator.factory`)."""
    return simulator(name).factory(scenario, params, run, physics, controller, specs)
