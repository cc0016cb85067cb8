"""The actuated twin: the paper's kinematics driven through the physics' actuator model and clocks.

The same fleet, controller and judge as the ideal twin (`pj_core.twin`), with the three clocks of the
physics scene (`pj_mujoco.sim.scene`):

    substep   every `substep` (the physics timestep, 10 ms)  the command shaper ramps v_cmd, φ_cmd toward the
                                                             decision (`CommandShaper`, the scene's own), the
                                                             servo lags move the actual v, φ toward them
                                                             (`ServoLag`), and eq. 1-2 integrate one substep
                                                             with the actual v, φ held (`kinematics.step`)
    sensing   `sample_rate` (50 Hz)                          the state is sampled for the controller
    control   Δt of the controller (20 Hz)                   PreventJack decides from the latest sample

The actual v, φ over a substep are the lag's values at its end, as MuJoCo's semi-implicit step moves the
bodies with the velocity it has just computed. The run is judged by `pj_core.run.RunMonitor` on the true
state, with the distance each HAV really drove (Σ v·substep), like the twin and the scene; the trace has
the twin's columns (`v`, `phi` are the decision, not the actual values), summary["simulator"] = "actuated".

The actuator models of the physical vehicles, and the physics clocks, come from pj_mujoco
(`pj_mujoco.harness.actuated.actuated_twin` builds this twin for a scenario); with instant `ActuatorModel()`s and
substep = Δt, sample_rate = 1/Δt it drives the ideal twin's kinematics (tests/test_actuated_twin.py).
"""

from __future__ import annotations

import time
from collections.abc import Sequence

import numpy as np

from pj_core import kernel_seam, kinematics
from pj_core.actuation import ActuatorModel, CommandShaper, ServoLag
from pj_core.clocks import Clocks
from pj_core.params import ControllerParams, VehicleLimits
from pj_core.protocol import Controller, ControllerSpec, build_controller, context_of, drive
from pj_core.run import FleetState, RunMonitor, RunParams, RunResult
from pj_core.scenario import Scenario


class _Actuators:
    """The fleet's shaper and its two servo lags, in their start state (at rest, wheels straight)."""

    def __init__(self, models: Sequence[ActuatorModel], phi_max, substep: float):
        self.shaper = CommandShaper(models, phi_max)
        self.speed = ServoLag([m.speed_lag for m in models], [m.speed_delay for m in models], substep,
                              gain=[m.speed_gain for m in models])
        self.steering = ServoLag([m.steering_lag for m in models], [m.steering_delay for m in models], substep,
                                 gain=[m.steering_gain for m in models])
        self.rise = np.array([m.drive_acceleration for m in models]) * substep  # largest change of v per substep
        self.fall = np.array([m.brake_deceleration for m in models]) * substep

    def step(self, v_ref, phi_ref, substep: float):
        """(v, φ) actual at the end of one substep with the decision (v_ref, φ_ref) held: (H,) each."""
        v_cmd, phi_cmd = self.shaper.step(v_ref, phi_ref, substep)
        before = self.speed.value.copy()
        speed = self.speed.step(v_cmd)
        # The servo cannot move the train faster than the drive force pushes it or the brakes stop it.
        self.speed.value = np.clip(speed, before - self.fall, before + self.rise)
        return self.speed.value, self.steering.step(phi_cmd)


class ActuatedTwin:
    """Runs one scenario in the actuated twin.

    scenario, params, run: as for `pj_core.twin.Twin`. actuators: one `ActuatorModel` per HAV (or one for
    all). substep [s]: the physics timestep, dividing Δt; sample_rate [Hz]: the sensing rate, its period a
    whole number of substeps (the physics' PhysicsParams.timestep and sample_rate; `pj_core.clocks.Clocks` checks
    them). limits: each HAV's
    `VehicleLimits` for the physical controller (None: the preset's defaults; see `PreventJack`). controller:
    None = PreventJack, or any controller of `pj_core.protocol` (a `ControllerSpec`), given `limits` too.
    """

    def __init__(self, scenario: Scenario, params: ControllerParams | None = None, run: RunParams | None = None, *,
                 actuators: ActuatorModel | Sequence[ActuatorModel], substep: float, sample_rate: float,
                 limits: Sequence[VehicleLimits] | None = None,
                 controller: ControllerSpec | type | Controller | None = None):
        self.scenario = scenario
        self.params = params or ControllerParams()
        self.run_params = run or RunParams()
        n = len(scenario.havs)
        models = [actuators] * n if isinstance(actuators, ActuatorModel) else list(actuators)
        if len(models) != n:
            raise ValueError(f"ActuatedTwin.actuators must hold one ActuatorModel per HAV ({n}); got {len(models)}")
        self.actuators = models
        self.clocks = Clocks(self.params.dt, substep, sample_rate)
        self.substep, self.substeps, self.sample_every = substep, self.clocks.substeps, self.clocks.sample_every
        self.controller = build_controller(controller, context_of([h.geometry for h in scenario.havs],
                                                                  scenario.world, self.params, limits))
        self.kernels = kernel_seam.kernels()
        """The compiled kernels that step eq. 1-2 per substep (the same arithmetic, in place), None = numpy."""

    def _actuator_state(self) -> _Actuators:
        return _Actuators(self.actuators, self.params.grid.phi_max, self.substep)

    def _control_step(self, actuators: _Actuators, truth: FleetState, v_ref, phi_ref, substeps_done: int,
                      sensed: FleetState | None = None) -> np.ndarray:
        """Move `truth` through one control step of substeps with the decision held; returns (H,) distance [m].

        sensed, when given, is overwritten with the truth every `sample_every` substeps (counted from the
        start of the run, `substeps_done` before this step), as the scene's 50 Hz sampling does.
        """
        driven = np.zeros(len(truth.rear_axle))
        for k in range(self.substeps):
            speed, steering = actuators.step(v_ref, phi_ref, self.substep)
            if self.kernels is not None:
                self.kernels.step(truth.rear_axle, truth.headings, truth.lengths, speed, steering, self.substep)
            else:
                truth.rear_axle, truth.headings = kinematics.step(truth.rear_axle, truth.headings, truth.lengths,
                                                                  speed, steering, self.substep)
            driven += speed * self.substep
            if sensed is not None and (substeps_done + k + 1) % self.sample_every == 0:
                sensed.rear_axle, sensed.headings = truth.rear_axle.copy(), truth.headings.copy()
        return driven

    def run(self, on_step=None, record_trace: bool = True, context_hav: int | None = None) -> RunResult:
        """Simulate until success, deadlock or the step cap (the arguments as for `Twin.run`)."""
        monitor = RunMonitor(self.scenario, self.params, self.run_params, record_trace, context_hav)
        self.controller.reset()
        return drive(self.steps(monitor, on_step), self.controller, self.params.grid, monitor.wants_maps)

    def steps(self, monitor: RunMonitor, on_step=None):
        """The run as a generator (as `Twin.steps`): yields each control step's observation, receives the decision,
        returns the RunResult."""
        truth, sensed = FleetState(self.scenario), FleetState(self.scenario)
        actuators = self._actuator_state()
        timing = {"actuated_s": 0.0, "controller_s": 0.0}
        for step in range(self.run_params.max_steps):
            started = time.perf_counter()
            decision = yield monitor.observe(sensed)
            timing["controller_s"] += time.perf_counter() - started
            if on_step is not None:
                on_step(step, decision)
            monitor.record(step, truth, decision, self.controller)
            started = time.perf_counter()
            driven = self._control_step(actuators, truth, decision.speed, decision.steering, step * self.substeps,
                                        sensed)
            timing["actuated_s"] += time.perf_counter() - started
            if monitor.judge(step + 1, truth, decision, driven) is not None:
                break
        extra = {"simulator": "actuated", "substep": self.substep, **timing}
        return monitor.result(truth, self.controller, extra=extra)

    def replay(self, speeds, steerings) -> tuple[np.ndarray, np.ndarray]:
        """Drive the fleet open loop through K recorded decisions, no controller and no judge.

        speeds, steerings: (K, H) decisions v_ref [m/s], φ_ref [rad] of K control steps.
        returns (rear_axle (K+1, H, 2) [m], headings (K+1, H, N+1) [rad]): the state before each step and
        after the last (padded slots of shorter HAVs hold integrated values that mean nothing).
        """
        speeds, steerings = np.asarray(speeds, dtype=float), np.asarray(steerings, dtype=float)
        truth = FleetState(self.scenario)
        actuators = self._actuator_state()
        rear_axles, headings = [truth.rear_axle.copy()], [truth.headings.copy()]
        for step in range(len(speeds)):
            self._control_step(actuators, truth, speeds[step], steerings[step], step * self.substeps)
            rear_axles.append(truth.rear_axle.copy())
            headings.append(truth.headings.copy())
        return np.array(rear_axles), np.array(headings)
