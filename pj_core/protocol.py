"""The controller protocol: what any controller of the testbed receives and returns (ours).

Every simulator (the ideal twin `pj_core.twin`, the actuated twin `pj_core.actuated_twin`, the physics scene
`pj_mujoco.sim.scene`) drives a fleet with one `Controller` and judges the run with `pj_core.run.RunMonitor`.
`PreventJack` (`pj_core.controller`) is the default; `pj_core.reference.PathFollowing` is a second, deliberately
simple one. A controller of your own is any class with

    __init__(context: ControlContext, **params)   built once per run set; params from a JSON object
    reset() -> None                               forget everything (a new run starts)
    decide(observation: Observation) -> Command   one control step for the whole fleet

The contract of one control step (every Δt = `ControlContext.dt`):

    receives  `Observation` (pj_core.controller): per HAV its rear axle (x1, y1) [m], segment headings Θ0..ΘN
              [rad], its current goal pose and goal index, and whether it still drives (`active`); the
              others' rear axles are in the same arrays, their footprint radii d_h [m] in
              `ControlContext.geometries[h].collision_radius`
    returns   `Command`: speed v0 [m/s] in [0, v^max] and steering φ [rad] in [−φ^max, φ^max], one of each
              per HAV (shape (H,), finite); optionally diagnostics (below). A HAV that is not active stands:
              the simulator executes (0, 0) for it whatever the controller says.

The simulator checks every command before it executes it (`checked_decision`): a wrong shape, a NaN or a value
outside the limits is a one-line `ControllerError` naming the controller and the control step. A controller
is named on the command line by its import path (`--controller package.module:Class`, its keyword arguments
from `--controller-params FILE.json`); `load_controller` imports it and checks the arguments against its
signature before any run starts.

Diagnostics a `Command` may carry, read by the run judge and the comparison measures (absent = the default):

    moving_blocked  (H,) bool   every moving action is blocked: the judge's deadlock rule (default False:
                                such a run never ends in deadlock, only in success or at the step cap)
    goal_steering   (H,) [rad]  the steering the controller's goal tracking wants (trace column phi_goal; NaN)
    evading         (H,) bool   an evasive decision (trace column evading; the comparison's split step; False)
    replanned       (H,) bool   a new path was planned this step (the judge's replan events and the recording's
                                planned paths, with `followers`; False)
    diagnostics     name -> anything else; passed on to `on_step` callbacks (`CommandDecision.diagnostics`)

Optional attributes the judge reads when a controller has them: `followers` (per HAV the object with the
current path, `.samples` (M, ≥ 2) [m], for the recording's planned paths) and `initial_path_lengths` (per HAV
goal index -> length [m] of the first path planned to it, for the path deviation).
"""

from __future__ import annotations

import importlib
import inspect
from collections.abc import Generator, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, Protocol, runtime_checkable

import numpy as np

from pj_core import kernel_seam
from pj_core.controller import Decision, Observation, PreventJack
from pj_core.params import ControllerParams, GridParams, VehicleLimits
from pj_core.vehicle import HAVGeometry
from pj_core.world import World

LIMIT_TOLERANCE = 1e-9
"""[m/s, rad] How far a command may lie outside [0, v^max] × [−φ^max, φ^max] (float round-off) and still pass."""


class ControllerError(ValueError):
    """A controller that does not import, does not build, or returns a command the simulators cannot execute."""


@dataclass(frozen=True)
class ControlContext:
    """What a controller is built from: the fleet, the world and the simulator's control parameters.

    geometries  (H,) HAVGeometry           wheelbases l0..lN and footprint radius d_i of each HAV
    world       World                      plane or torus (use `world.displacement` for offsets)
    params      ControllerParams           the run's parameters: dt (Δt [s]), grid.v_max (v^max [m/s]) and
                                           grid.phi_max (φ^max [rad]) bound the commands; goal the path
                                           follower's gains (a controller may ignore the rest)
    limits      (H,) VehicleLimits | None  each vehicle's braking and steering limits where the simulator knows
                                           them (the physics scene and its actuated twin), else None
    """

    geometries: tuple[HAVGeometry, ...]
    world: World
    params: ControllerParams = field(default_factory=ControllerParams)
    limits: tuple[VehicleLimits, ...] | None = None

    @property
    def dt(self) -> float:
        """Δt [s], the control step."""
        return self.params.dt

    @property
    def v_max(self) -> float:
        """v^max [m/s], the largest speed command."""
        return self.params.grid.v_max

    @property
    def phi_max(self) -> float:
        """φ^max [rad], the largest steering command (either side)."""
        return self.params.grid.phi_max


@dataclass(frozen=True)
class Command:
    """A controller's output for one control step (arrays over the H HAVs); see the module docstring.

    speed          (H,) v0 [m/s]
    steering       (H,) φ [rad], > 0 turns left
    moving_blocked, goal_steering, evading, replanned  optional diagnostics read by the judge (None = default)
    diagnostics    anything else, passed on to `on_step` callbacks
    """

    speed: Any
    steering: Any
    moving_blocked: Any = None
    goal_steering: Any = None
    evading: Any = None
    replanned: Any = None
    diagnostics: Mapping[str, Any] = field(default_factory=dict)


@runtime_checkable
class Controller(Protocol):
    """Any controller: `reset` before a run, `decide` once per control step (see the module docstring)."""

    def reset(self) -> None: ...

    def decide(self, observation: Observation) -> Command | Decision: ...


# --- naming a controller by its import path -------------------------------------------------------------------


@dataclass(frozen=True)
class ControllerSpec:
    """A controller named by import path, with its keyword arguments (plain data: it pickles to a worker).

    path    "package.module:Class"
    params  keyword arguments for Class(context, **params), a JSON object
    """

    path: str
    params: Mapping[str, Any] = field(default_factory=dict)

    def resolve(self) -> type:
        """The class the path names; ControllerError (one line) when it does not import or is not a controller."""
        if not isinstance(self.path, str) or self.path.count(":") != 1 or not all(self.path.split(":")):
            raise ControllerError(f"controller {self.path!r} must be an import path 'package.module:Class'")
        module_name, attribute = self.path.split(":")
        try:
            module = importlib.import_module(module_name)
        except Exception as error:  # any failure inside the module is the user's: one line
            first = (str(error).strip().splitlines() or [""])[0]
            raise ControllerError(f"controller {self.path!r}: module {module_name!r} does not import "
                                  f"({type(error).__name__}: {first})") from None
        target = module
        for part in attribute.split("."):
            if not hasattr(target, part):
                raise ControllerError(f"controller {self.path!r}: module {module_name!r} has no {attribute!r}")
            target = getattr(target, part)
        if not (inspect.isclass(target) and callable(getattr(target, "decide", None))
                and callable(getattr(target, "reset", None))):
            raise ControllerError(f"controller {self.path!r} is not a class with decide(observation) and reset()")
        return target

    def check(self) -> type:
        """Import the class and bind `params` to its signature (ControllerError naming the argument) before any
        work; returns the class."""
        if not isinstance(self.params, Mapping) or not all(isinstance(key, str) for key in self.params):
            raise ControllerError(f"controller {self.path!r}: its parameters must be a JSON object with string keys;"
                                  f" got {type(self.params).__name__}")
        cls = self.resolve()
        if cls is PreventJack:
            raise ControllerError(f"controller {self.path!r}: PreventJack is the default; leave out --controller and "
                                  "name its parameters with --params")
        try:
            inspect.signature(cls).bind(None, **self.params)
        except TypeError as error:
            raise ControllerError(f"controller {self.path!r} does not take these parameters: {error}") from None
        return cls

    def build(self, context: ControlContext) -> Controller:
        """Class(context, **params); an exception while building is a ControllerError naming the controller."""
        cls = self.check()
        try:
            return cls(context, **self.params)
        except Exception as error:
            first = (str(error).strip().splitlines() or [""])[0]
            raise ControllerError(f"controller {self.path!r} failed to build: {type(error).__name__}: {first}") \
                from None

    def to_dict(self) -> dict[str, Any]:
        return {"path": self.path, "params": dict(self.params)}

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> ControllerSpec:
        return cls(data["path"], dict(data.get("params", {})))


def load_controller(path: str, params_file: str | None = None) -> ControllerSpec:
    """The controller `--controller PATH --controller-params FILE.json` name, checked (imported, its arguments
    bound to its signature) before any work: one-line ControllerError (a ValueError) otherwise."""
    import json
    from pathlib import Path

    params: Any = {}
    if params_file is not None:
        file = Path(params_file)
        if not file.is_file():
            raise ControllerError(f"--controller-params {params_file!r}: no such file")
        try:
            params = json.loads(file.read_text(encoding="utf-8"))
        except (UnicodeDecodeError, json.JSONDecodeError) as error:
            raise ControllerError(f"--controller-params {params_file!r} is not valid JSON: {error}") from None
        if not isinstance(params, dict):
            raise ControllerError(f"--controller-params {params_file!r} must hold a JSON object; "
                                  f"got {type(params).__name__}")
    spec = ControllerSpec(path, params)
    spec.check()
    return spec


def build_controller(controller: ControllerSpec | type | Controller | None, context: ControlContext) -> Controller:
    """The controller a simulator runs: PreventJack with the context's parameters and limits (None, the default),
    a `ControllerSpec` or a class built for the context (`Class(context)`), or a controller object as it is."""
    if controller is None:
        return PreventJack(context.geometries, context.params, context.world, context.limits)
    if isinstance(controller, ControllerSpec):
        return controller.build(context)
    if inspect.isclass(controller):
        path = f"{controller.__module__}:{controller.__qualname__}"
        if not (callable(getattr(controller, "decide", None)) and callable(getattr(controller, "reset", None))):
            raise ControllerError(f"controller {path!r} is not a class with decide(observation) and reset()")
        try:
            return controller(context)
        except Exception as error:
            first = (str(error).strip().splitlines() or [""])[0]
            raise ControllerError(f"controller {path!r} failed to build: {type(error).__name__}: {first}") from None
    if not isinstance(controller, Controller):
        raise ControllerError(f"controller must be a ControllerSpec, a class or an object with decide() and "
                              f"reset(); got {type(controller).__name__}")
    return controller


def controller_name(controller: Any) -> str:
    """How error messages name a controller: its class's import path."""
    cls = type(controller)
    return f"{cls.__module__}:{cls.__qualname__}"


# --- one checked control step ---------------------------------------------------------------------------------


def _checked_array(controller, step: int, name: str, value, n: int) -> np.ndarray:
    array = np.asarray(value, dtype=float) if value is not None else None
    if array is None or array.shape != (n,):
        shape = None if array is None else array.shape
        raise ControllerError(f"controller {controller_name(controller)} at step {step}: {name} has shape {shape}, "
                              f"expected ({n},), one value per HAV")
    bad = np.flatnonzero(~np.isfinite(array))
    if len(bad):
        raise ControllerError(f"controller {controller_name(controller)} at step {step}: {name}[{bad[0]}] is "
                              f"{array[bad[0]]}; a command must be finite")
    return array


def _checked_flags(controller, step: int, name: str, value, n: int, fill) -> np.ndarray:
    if value is None:
        return np.full(n, fill)
    array = np.asarray(value)
    if array.shape != (n,):
        raise ControllerError(f"controller {controller_name(controller)} at step {step}: {name} has shape "
                              f"{array.shape}, expected ({n},)")
    return array.astype(type(fill))


@dataclass
class CommandDecision(Decision):
    """A `Command` as the judge reads it: a `Decision` with the judge's defaults, and the command's diagnostics."""

    diagnostics: Mapping[str, Any] = field(default_factory=dict)


def checked_decision(controller, observation: Observation, step: int, limits: GridParams,
                     with_maps: bool = False) -> Decision:
    """Ask `controller` for control step `step` and check its command; returns it as a `Decision` for the judge.

    limits: the simulator's grid (v^max, φ^max). PreventJack's own `Decision` passes through unchanged (with its
    context maps when `with_maps`); a `Command` becomes a `CommandDecision` with the judge's defaults for what it
    leaves out, and (0, 0) for the HAVs that are not active. ControllerError (one line, naming the controller and
    the step): a result without speed and steering, a shape other than (H,), a NaN or inf, a speed outside
    [0, v^max] or a steering outside ±φ^max (`LIMIT_TOLERANCE`).
    """
    if isinstance(controller, PreventJack):
        decision = controller.decide(observation, with_maps=with_maps)
    else:
        decision = controller.decide(observation)
    n = len(observation.active)
    kernels = kernel_seam.kernels()
    if (type(decision) is Decision and kernels is not None
            and kernels.commands_within(decision.speed, decision.steering, n, limits.v_max + LIMIT_TOLERANCE,
                                        limits.phi_max + LIMIT_TOLERANCE, LIMIT_TOLERANCE)):
        return decision  # the checks below in one compiled pass; any failure is named by them
    if not (hasattr(decision, "speed") and hasattr(decision, "steering")):
        raise ControllerError(f"controller {controller_name(controller)} at step {step}: returned "
                              f"{type(decision).__name__}, expected a Command with speed and steering")
    speed = _checked_array(controller, step, "speed", decision.speed, n)
    steering = _checked_array(controller, step, "steering", decision.steering, n)
    outside = np.flatnonzero((speed < -LIMIT_TOLERANCE) | (speed > limits.v_max + LIMIT_TOLERANCE))
    if len(outside):
        raise ControllerError(f"controller {controller_name(controller)} at step {step}: speed[{outside[0]}] = "
                              f"{float(speed[outside[0]])!r} m/s is outside [0, {limits.v_max:g}] m/s")
    outside = np.flatnonzero(np.abs(steering) > limits.phi_max + LIMIT_TOLERANCE)
    if len(outside):
        raise ControllerError(f"controller {controller_name(controller)} at step {step}: steering[{outside[0]}] = "
                              f"{float(steering[outside[0]])!r} rad is outside ±{limits.phi_max:g} rad")
    if isinstance(decision, Decision):
        return decision  # PreventJack's: it already stands the HAVs that are not active
    return command_decision(decision, observation.active, controller, step)


def command_decision(command: Command, active: np.ndarray, controller=None, step: int = 0) -> CommandDecision:
    """A checked `Command` as the judge's Decision: (0, 0) for the HAVs that are not active, the judge's defaults
    for the diagnostics it leaves out (a diagnostic of the wrong shape: ControllerError naming `controller`)."""
    n = len(active)
    speed = np.asarray(command.speed, dtype=float)
    steering = np.asarray(command.steering, dtype=float)
    moving_blocked = _checked_flags(controller, step, "moving_blocked", command.moving_blocked, n, False)
    goal_steering = (np.full(n, np.nan) if command.goal_steering is None
                     else np.asarray(command.goal_steering, dtype=float))
    if goal_steering.shape != (n,):
        raise ControllerError(f"controller {controller_name(controller)} at step {step}: goal_steering has shape "
                              f"{goal_steering.shape}, expected ({n},)")
    return CommandDecision(
        speed=np.where(active, speed, 0.0), steering=np.where(active, steering, 0.0),
        blocked=np.zeros((n, 0, 0), dtype=bool), moving_blocked=moving_blocked & active,
        replanned=_checked_flags(controller, step, "replanned", command.replanned, n, False) & active,
        rechecked_failed=np.zeros(n, dtype=bool),
        cross_track_error=np.full(n, np.nan), heading_error=np.full(n, np.nan), goal_steering=goal_steering,
        evading=_checked_flags(controller, step, "evading", command.evading, n, False),
        diagnostics=dict(getattr(command, "diagnostics", None) or {}),
    )


def drive(steps: Generator[Observation, Decision, Any], controller, limits: GridParams, with_maps: bool = False):
    """Run a simulator's step generator to its end with `controller`, checking every command; returns what the
    generator returns (the RunResult).

    steps yields the observation of each control step and receives the Decision taken from it
    (`Twin.steps`, `ActuatedTwin.steps`, `PhysicsScene.steps`).
    """
    step = 0
    try:
        observation = next(steps)
        while True:
            observation = steps.send(checked_decision(controller, observation, step, limits, with_maps))
            step += 1
    except StopIteration as stop:
        return stop.value


def context_of(geometries: Sequence[HAVGeometry], world: World, params: ControllerParams,
               limits: Sequence[VehicleLimits] | None = None) -> ControlContext:
    return ControlContext(tuple(geometries), world, params, None if limits is None else tuple(limits))
