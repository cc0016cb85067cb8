"""The physics scene: a scenario's fleet in MuJoCo, driven by the same Prevent-Jack controller.

It runs on the three clocks of `pj_core.clocks.Clocks`, as on a real vehicle:

    physics      every `timestep` (10 ms by default)  a physics step; the command shaper ramps v and φ toward
                                                      the controller's reference (acceleration, steering rate)
    sensing      50 Hz                                ground truth sampled: rear axles (midpoints of the wheel
                                                      centres, sites v{i}/axle1) and segment headings
    control      20 Hz (Δt of the controller)         the controller decides from the latest 50 Hz sample

What it steps is a `PhysicsBackend` (`pj_mujoco.sim.backend`): the whole fleet in one model (`FleetBackend`),
or one model per vehicle on `mujoco.batch` (`SplitBackend`, PhysicsParams.split_vehicles).

The run is judged by the twin's `RunMonitor` on the true state at every control step, so both simulators
produce the same summary and trace. Headings are unwrapped over time (MuJoCo gives them in (−π, π]) so
that the physics trace has continuous headings like the twin's.

Every physics step the brake controller (`pj_mujoco.sim.brakes`) sets the service-brake pedal from the excess
of each tractor's rim speed over its shaped speed command: the drive servo brakes first, the service brakes
take what it cannot (a ramp the drive follows never touches them).

Before it builds anything the scene checks that the controller asks for no more than the vehicles can do
(`check_consistency`): grid.phi_max within the steering range, grid.v_max within the top speed and
jackknife.limit within every hitch and turntable stop. A violation is a one-line ValueError naming the field,
unless it is one of the `EXEMPTIONS`, each with its reason (`PhysicsScene.exemptions` lists those that applied).

A model that blows up (NaN in the state, or a MuJoCo warning such as a bad solver state) stops the run with
`PhysicsDiverged`, which names the step and what went wrong and carries the result computed so far.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import mujoco
import numpy as np

from pj_core.actuation import CommandShaper
from pj_core.clocks import Clocks
from pj_core.params import ControllerParams, JackknifeParams
from pj_core.protocol import Controller, ControllerSpec, build_controller, context_of, drive
from pj_core.run import FleetState, RunMonitor, RunParams, RunResult
from pj_core.scenario import Scenario
from pj_core.vehicle import wrap_angle
from pj_mujoco.model.limits import fleet_limits
from pj_mujoco.model.vehicle_spec import DEFAULT_PRESET, VehicleSpec, joint_stops, kinematic_lengths, preset
from pj_mujoco.params import PhysicsParams
from pj_mujoco.sim.backend import FleetBackend, PhysicsBackend
from pj_mujoco.sim.brakes import saturation_excess
from pj_mujoco.sim.split import SplitBackend


class PhysicsDiverged(RuntimeError):
    """The MuJoCo model blew up; `partial` holds the run up to the last good control step."""

    def __init__(self, message: str, partial: RunResult):
        super().__init__(message)
        self.partial = partial


def vehicle_specs(scenario: Scenario, default: str = DEFAULT_PRESET) -> list[VehicleSpec]:
    """The physical vehicle of each HAV: its `preset`, checked against the HAV's kinematic lengths."""
    specs = []
    for i, hav in enumerate(scenario.havs):
        spec = preset(hav.preset or default)
        lengths = kinematic_lengths(spec)
        if len(lengths) != len(hav.geometry.lengths) or not np.allclose(lengths, hav.geometry.lengths, atol=1e-9):
            raise ValueError(
                f"havs[{i}] ({hav.name or i}): lengths {list(hav.geometry.lengths)} do not match the "
                f"kinematic lengths {list(lengths)} of vehicle preset {hav.preset or default!r}")
        specs.append(spec)
    return specs


@dataclass(frozen=True)
class Exemption:
    """A controller setting above a vehicle limit that the physics scene accepts, and why.

    check    the field it exempts from its check ("jackknife.limit", "grid.phi_max", "grid.v_max")
    applies  whether it applies to these controller parameters
    reason   the stated reason (`PhysicsScene.exemptions` carries it)
    """

    check: str
    applies: Callable[[ControllerParams], bool]
    reason: str


EXEMPTIONS = (
    Exemption(
        "jackknife.limit",
        lambda params: params.jackknife == JackknifeParams(),
        "the paper's jackknife check (JackknifeParams() unchanged: a one-step kinematic check with δ^max = π/2) "
        "is kinematic: above the carts' joint stops the model's stops bind first, and the comparison measures "
        "that as a finding; a preset that sets its own jackknife parameters must stay within the stops"),
)
"""The exemptions from `check_consistency`. Today's only one keeps the paper's baseline (and every shipped preset
that leaves its jackknife check alone: baggage-tractor, paper-eq7, tuned) runnable in physics, unchanged."""


def check_consistency(params: ControllerParams, specs: Sequence[VehicleSpec]) -> tuple[str, ...]:
    """Refuse (one-line ValueError naming the field) a controller that asks for more than a vehicle can do:

        grid.phi_max     > TractorSpec.steering_range  φ_max above the steering range
        grid.v_max       > ActuatorLimits.top_speed    v_max above the top speed
        jackknife.limit  > a hitch or turntable stop   δ^max above a joint stop (CartSpec.*_limit)

    unless an `EXEMPTIONS` entry applies; returns the reasons of the exemptions that did.
    """
    applied: list[str] = []

    def refuse(check: str, value: float, limit: float, what: str, i: int, unit: str) -> None:
        for exemption in EXEMPTIONS:
            if exemption.check == check and exemption.applies(params):
                if exemption.reason not in applied:
                    applied.append(exemption.reason)
                return
        shown = f" ({math.degrees(value):.1f}° > {math.degrees(limit):.1f}°)" if unit == "rad" else ""
        raise ValueError(f"ControllerParams.{check} = {value!r} {unit} is above vehicle {i}'s {what} {limit!r} "
                         f"{unit}{shown}; the physics scene needs at most that")

    tolerance = 1e-12  # a float read back from a preset file
    for i, spec in enumerate(specs):
        if params.grid.phi_max > spec.tractor.steering_range + tolerance:
            refuse("grid.phi_max", params.grid.phi_max, spec.tractor.steering_range, "steering range", i, "rad")
        if params.grid.v_max > spec.actuators.top_speed + tolerance:
            refuse("grid.v_max", params.grid.v_max, spec.actuators.top_speed, "top speed", i, "m/s")
        for name, stop in joint_stops(spec):
            if params.jackknife.limit > stop + tolerance:
                refuse("jackknife.limit", params.jackknife.limit, stop, f"{name} stop", i, "rad")
    return tuple(applied)


class PhysicsScene:
    """One scenario in MuJoCo: the fleet, the sensors, the controller and the judge.

    scenario: HAVs with `preset` names of physical vehicles (plane world); params: the controller's
    parameters (the same as the twin's); run: judging and the step cap; physics: timestep and limits.
    A controller beyond the vehicles' limits is refused before anything is built (`check_consistency`);
    `exemptions` holds the reasons of the exemptions that let it pass. controller: None = PreventJack with
    `params`, or any controller of `pj_core.protocol` (a `ControllerSpec`), given each vehicle's limits too.
    """

    def __init__(self, scenario: Scenario, params: ControllerParams | None = None, run: RunParams | None = None,
                 physics: PhysicsParams | None = None, specs: Sequence[VehicleSpec] | None = None,
                 controller: ControllerSpec | type | Controller | None = None):
        if scenario.world.is_torus:
            raise ValueError(f"scenario {scenario.name!r}: the physics scene needs a plane world, not a torus")
        self.scenario = scenario
        self.params = params or ControllerParams()
        self.run_params = run or RunParams()
        self.physics = physics or PhysicsParams()
        self.specs = list(specs) if specs is not None else vehicle_specs(scenario)
        self.exemptions = check_consistency(self.params, self.specs)
        self.clocks = Clocks(self.params.dt, self.physics.timestep, self.physics.sample_rate)
        goals = [hav.goals[0] for hav in scenario.havs]
        starts = [hav.start for hav in scenario.havs]
        # The brake controller's constants per vehicle; a vehicle without service brakes ignores its pedal.
        self.brake_saturation = np.array([saturation_excess(spec) for spec in self.specs])
        self.brake_span = np.array([spec.brakes.full_pedal_excess if spec.brakes else 1.0 for spec in self.specs])
        brakes = {"timestep": self.physics.timestep, "brake_saturation": self.brake_saturation,
                  "brake_span": self.brake_span, "name": scenario.name or "scene"}
        self.backend: PhysicsBackend = (SplitBackend(self.specs, starts, goals, threads=self.physics.threads, **brakes)
                                        if self.physics.split_vehicles else
                                        FleetBackend(self.specs, starts, goals, **brakes))
        # The physical controller assumes each vehicle's own braking and steering (pj_mujoco.model.limits).
        presets = [hav.preset or DEFAULT_PRESET for hav in scenario.havs]
        self.controller = build_controller(controller, context_of(
            [hav.geometry for hav in scenario.havs], scenario.world, self.params,
            fleet_limits(presets, self.params, self.physics)))

    @property
    def model(self) -> mujoco.MjModel:
        """The fleet's MjModel (a video or viewer films it); the split backend has one per vehicle instead."""
        return self._fleet_backend().model

    @property
    def data(self) -> mujoco.MjData:
        """The fleet's MjData (the fleet backend's; see `model`)."""
        return self._fleet_backend().data

    def _fleet_backend(self) -> FleetBackend:
        if not isinstance(self.backend, FleetBackend):
            raise ValueError("the split physics model (PhysicsParams.split_vehicles) has one MuJoCo model per "
                             "vehicle, not one of the fleet: film or view the fleet model (split_vehicles=False)")
        return self.backend

    def _shaper(self) -> CommandShaper:
        """The fleet's command shaper; PhysicsParams' acceleration, deceleration and steering rate override the
        presets'."""
        return CommandShaper([spec.actuators for spec in self.specs], self.params.grid.phi_max,
                             acceleration=self.physics.acceleration or None,
                             deceleration=self.physics.deceleration or None,
                             steering_rate=self.physics.steering_rate or None)

    def _place(self, state: FleetState, reading: tuple[np.ndarray, np.ndarray]) -> None:
        """Write a backend's reading (rear axles (H, 2), segment yaws (S,)) into `state`, headings unwrapped
        against the previous reading (MuJoCo gives them in (−π, π])."""
        state.rear_axle, yaws = reading
        slots = self.backend.segment_slots
        previous = state.headings[slots]
        state.headings[slots] = previous + wrap_angle(yaws - previous)

    def run(self, record_trace: bool = True, context_hav: int | None = None, on_step=None) -> RunResult:
        """Simulate until success, deadlock or the step cap; raises PhysicsDiverged if the model blows up."""
        monitor = RunMonitor(self.scenario, self.params, self.run_params, record_trace, context_hav)
        self.controller.reset()
        return drive(self.steps(monitor, on_step), self.controller, self.params.grid, monitor.wants_maps)

    def steps(self, monitor: RunMonitor, on_step=None):
        """The run as a generator (as `pj_core.twin.Twin.steps`): yields each control step's observation, receives
        the decision, returns the RunResult; raises PhysicsDiverged if the model blows up."""
        truth, sensed, shaper = self._start()
        timestep, physics_steps = self.physics.timestep, 0
        self.timing = {"physics_s": 0.0, "controller_s": 0.0}
        for step in range(self.run_params.max_steps):
            started = time.perf_counter()
            decision = yield monitor.observe(sensed)
            self.timing["controller_s"] += time.perf_counter() - started
            if on_step is not None:
                on_step(step, decision)
            monitor.record(step, truth, decision, self.controller)
            before = truth.rear_axle
            started = time.perf_counter()
            physics_steps = self._control_step(decision.speed, decision.steering, shaper, sensed, physics_steps)
            self.timing["physics_s"] += time.perf_counter() - started
            problem = self.backend.problem()
            if problem is not None:
                partial = monitor.result(truth, self.controller, extra={"simulator": "physics",
                                                                        "error": problem})
                raise PhysicsDiverged(f"physics diverged in control step {step} (t = {step * self.params.dt:.2f} s):"
                                      f" {problem}", partial)
            self._place(truth, self.backend.read())
            driven = np.hypot(*(truth.rear_axle - before).T)
            if monitor.judge(step + 1, truth, decision, driven) is not None:
                break
        extra = {"simulator": "physics", "timestep": timestep, **self.timing}
        return monitor.result(truth, self.controller, extra=extra)

    def _start(self) -> tuple[FleetState, FleetState, CommandShaper]:
        """Reset the physics to the scenario's start; (truth, sensed, shaper) for a run."""
        self.backend.reset()
        truth, sensed = FleetState(self.scenario), FleetState(self.scenario)
        self._place(truth, self.backend.read())
        self._place(sensed, self.backend.read())
        return truth, sensed, self._shaper()

    def _control_step(self, speed, steering, shaper: CommandShaper, sensed: FleetState, physics_steps: int) -> int:
        """Hold the decision (v_ref, φ_ref) (H,) for one control step of `substeps` physics steps: the shaper
        ramps the commands every physics step, the backend steps them with the brake controller on the pedal,
        `sensed` takes the 50 Hz samples. Returns the physics step count after it."""
        clocks = self.clocks
        speeds, steerings = shaper.ramp(speed, steering, clocks.physics_step, clocks.substeps)
        for reading in self.backend.advance(speeds, steerings, clocks.samples(physics_steps)):
            self._place(sensed, reading)
        return physics_steps + clocks.substeps

    def replay(self, speeds, steerings) -> np.ndarray:
        """Open loop: drive the fleet through K recorded decisions (K, H) (v_ref, φ_ref), each held one control
        step as in `run`; returns the true rear axles (K+1, H, 2) [m] at the start and after every step.

        Raises PhysicsDiverged (with an empty partial run) if the model blows up."""
        truth, sensed, shaper = self._start()
        rear_axles, physics_steps = [truth.rear_axle.copy()], 0
        for step, (speed, steering) in enumerate(zip(np.asarray(speeds), np.asarray(steerings), strict=True)):
            physics_steps = self._control_step(speed, steering, shaper, sensed, physics_steps)
            problem = self.backend.problem()
            if problem is not None:
                monitor = RunMonitor(self.scenario, self.params, self.run_params, False, None)
                raise PhysicsDiverged(f"replay diverged in control step {step}: {problem}",
                                      monitor.result(truth, self.controller, extra={"simulator": "physics"}))
            self._place(truth, self.backend.read())
            rear_axles.append(truth.rear_axle.copy())
        return np.array(rear_axles)
