"""The physics scene: a scenario's fleet in MuJoCo, driven by the same Prevent-Jack controller (SPEC 6).

Three clocks, as on a real vehicle:

    physics      every `timestep` (10 ms by default)  mj_step; the command shaper ramps v and φ toward the
                                                      controller's reference (acceleration, steering rate)
    sensing      50 Hz                                ground truth sampled: rear axles (midpoints of the wheel
                                                      centres, sites v{i}/axle1) and segment headings
    control      20 Hz (Δt of the controller)         PreventJack decides from the latest 50 Hz sample

The run is judged by the twin's `RunMonitor` on the true state at every control step, so both simulators
produce the same summary and trace. Headings are unwrapped over time (MuJoCo gives them in (−π, π]) so
that the physics trace has continuous headings like the twin's.

Every physics step the brake controller (`braking.brake_pedal`) sets the service-brake pedal from the excess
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
from pj_core.params import ControllerParams, JackknifeParams
from pj_core.protocol import Controller, ControllerSpec, build_controller, context_of, drive
from pj_core.run import FleetState, RunMonitor, RunParams, RunResult
from pj_core.scenario import Scenario
from pj_core.vehicle import wrap_angle
from pj_mujoco.model.limits import fleet_limits
from pj_mujoco.model.mjcf import fleet_spec
from pj_mujoco.model.vehicle_spec import DEFAULT_PRESET, VehicleSpec, joint_stops, kinematic_lengths, preset
from pj_mujoco.params import PhysicsParams
from pj_mujoco.sim.brakes import brake_pedal, saturation_excess
from pj_mujoco.sim.split import SplitFleet
from pj_mujoco.sim.state import FleetIndex, fleet_handles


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
        dt, timestep = self.params.dt, self.physics.timestep
        self.substeps = round(dt / timestep)
        self.sample_every = round(1.0 / (self.physics.sample_rate * timestep))
        if abs(self.substeps * timestep - dt) > 1e-9 or self.sample_every < 1:
            raise ValueError(f"PhysicsParams.timestep {timestep!r} s must divide the control step {dt} s and "
                             f"the sampling period {1 / self.physics.sample_rate} s")
        goals = [hav.goals[0] for hav in scenario.havs]
        starts = [hav.start for hav in scenario.havs]
        # The brake controller's constants per vehicle; a vehicle without service brakes ignores its pedal.
        self.brake_saturation = np.array([saturation_excess(spec) for spec in self.specs])
        self.brake_span = np.array([spec.brakes.full_pedal_excess if spec.brakes else 1.0 for spec in self.specs])
        self.split: SplitFleet | None = None
        if self.physics.split_vehicles:
            # One model per vehicle (pj_mujoco.sim.split); no fleet model is built.
            self.split = SplitFleet(self.specs, starts, goals, timestep=timestep, threads=self.physics.threads,
                                    brake_saturation=self.brake_saturation, brake_span=self.brake_span,
                                    name=scenario.name or "scene")
            self.spec = self.model = self.data = self.handles = self.index = None
            self.segment_slots = self.split.segment_slots
        else:
            self.spec = fleet_spec(self.specs, starts, goals, timestep=timestep, name=scenario.name or "scene")
            self.model = self.spec.compile()
            self.data = mujoco.MjData(self.model)
            self.handles = fleet_handles(self.model)
            self.index = FleetIndex.of(self.handles)
            self.segment_slots = self.index.segment_slots
        # The physical controller assumes each vehicle's own braking and steering (pj_mujoco.model.limits).
        presets = [hav.preset or DEFAULT_PRESET for hav in scenario.havs]
        self.controller = build_controller(controller, context_of(
            [hav.geometry for hav in scenario.havs], scenario.world, self.params,
            fleet_limits(presets, self.params, self.physics)))

    def _shaper(self) -> CommandShaper:
        """The fleet's command shaper; PhysicsParams' acceleration, deceleration and steering rate override the
        presets'."""
        return CommandShaper([spec.actuators for spec in self.specs], self.params.grid.phi_max,
                             acceleration=self.physics.acceleration or None,
                             deceleration=self.physics.deceleration or None,
                             steering_rate=self.physics.steering_rate or None)

    def _sense(self, state: FleetState) -> None:
        """Overwrite `state` with the ground truth now; headings unwrapped against the previous reading.

        mj_step leaves xmat and site_xpos at the kinematics of the step's start, one timestep behind qpos:
        mj_kinematics brings them to now (without it the articulation lags the hinge angles by ~0.3° in a turn).
        """
        if self.split is not None:
            self._place(state, self.split.rear_axles(), self.split.yaws())
            return
        mujoco.mj_kinematics(self.model, self.data)
        self._place(state, self.index.rear_axles(self.data), self.index.yaws(self.data))

    def _place(self, state: FleetState, rear_axles: np.ndarray, yaws: np.ndarray) -> None:
        """Write a reading (rear axles (H, 2), segment yaws (S,)) into `state`, headings unwrapped."""
        state.rear_axle = rear_axles
        slots = self.segment_slots
        previous = state.headings[slots]
        state.headings[slots] = previous + wrap_angle(yaws - previous)

    def _check(self, step: int) -> str | None:
        """What went wrong in the physics, if anything (NaN state or a MuJoCo warning)."""
        if self.split is not None:
            return self.split.problem()
        data = self.data
        if not (np.isfinite(data.qpos).all() and np.isfinite(data.qvel).all()):
            return "NaN or inf in the MuJoCo state (qpos/qvel)"
        fired = np.flatnonzero(data.warning.number)
        if len(fired):
            warning = data.warning[int(fired[0])]
            return f"MuJoCo warning {mujoco.mjtWarning(int(fired[0])).name} (info {warning.lastinfo})"
        return None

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
            problem = self._check(step)
            if problem is not None:
                partial = monitor.result(truth, self.controller, extra={"simulator": "physics",
                                                                        "error": problem})
                raise PhysicsDiverged(f"physics diverged in control step {step} (t = {step * self.params.dt:.2f} s):"
                                      f" {problem}", partial)
            self._sense(truth)
            driven = np.hypot(*(truth.rear_axle - before).T)
            if monitor.judge(step + 1, truth, decision, driven) is not None:
                break
        extra = {"simulator": "physics", "timestep": timestep, **self.timing}
        return monitor.result(truth, self.controller, extra=extra)

    def _start(self) -> tuple[FleetState, FleetState, CommandShaper]:
        """Reset the physics to the scenario's start; (truth, sensed, shaper) for a run."""
        if self.split is not None:
            self.split.reset()
        else:
            mujoco.mj_resetData(self.model, self.data)
            mujoco.mj_forward(self.model, self.data)
        truth, sensed = FleetState(self.scenario), FleetState(self.scenario)
        self._sense(truth)
        self._sense(sensed)
        return truth, sensed, self._shaper()

    def _control_step(self, speed, steering, shaper: CommandShaper, sensed: FleetState, physics_steps: int) -> int:
        """Hold the decision (v_ref, φ_ref) (H,) for one control step of `substeps` physics steps: the shaper
        ramps the commands every physics step, the brake controller sets the pedal, `sensed` takes the 50 Hz
        samples. Returns the physics step count after it."""
        timestep = self.physics.timestep
        if self.split is not None:
            speeds, steerings = shaper.ramp(speed, steering, timestep, self.substeps)
            samples = [j for j in range(1, self.substeps + 1) if (physics_steps + j) % self.sample_every == 0]
            readings = self.split.advance(speeds, steerings, samples)
            for rear_axles, yaws in readings:
                self._place(sensed, rear_axles, yaws)
            return physics_steps + self.substeps
        model, data = self.model, self.data
        for _ in range(self.substeps):
            shaped_speed, shaped_steering = shaper.step(speed, steering, timestep)
            pedal = brake_pedal(self.index.rim_speeds(data), shaped_speed, self.brake_saturation, self.brake_span)
            self.index.write(data, shaped_speed, shaped_steering, pedal)
            mujoco.mj_step(model, data)
            physics_steps += 1
            if physics_steps % self.sample_every == 0:
                self._sense(sensed)
        return physics_steps

    def replay(self, speeds, steerings) -> np.ndarray:
        """Open loop: drive the fleet through K recorded decisions (K, H) (v_ref, φ_ref), each held one control
        step as in `run`; returns the true rear axles (K+1, H, 2) [m] at the start and after every step.

        Raises PhysicsDiverged (with an empty partial run) if the model blows up."""
        truth, sensed, shaper = self._start()
        rear_axles, physics_steps = [truth.rear_axle.copy()], 0
        for step, (speed, steering) in enumerate(zip(np.asarray(speeds), np.asarray(steerings), strict=True)):
            physics_steps = self._control_step(speed, steering, shaper, sensed, physics_steps)
            problem = self._check(step)
            if problem is not None:
                monitor = RunMonitor(self.scenario, self.params, self.run_params, False, None)
                raise PhysicsDiverged(f"replay diverged in control step {step}: {problem}",
                                      monitor.result(truth, self.controller, extra={"simulator": "physics"}))
            self._sense(truth)
            rear_axles.append(truth.rear_axle.copy())
        return np.array(rear_axles)
