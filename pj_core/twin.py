"""The kinematic twin: a scenario driven by Prevent-Jack with the paper's kinematics.

At each 20 Hz step every HAV that has not arrived observes the fleet, the controller decides, and the
fleet moves by one exact step of eq. 1-2 (`pj_core.kinematics.step`): speed and steering act at once,
as in the paper's kinematic simulation. The run is judged by `pj_core.run.RunMonitor`, the same judge
the physics scene uses.
"""

from __future__ import annotations

from pj_core import kernel_seam, kinematics
from pj_core.params import ControllerParams
from pj_core.protocol import Controller, ControllerSpec, build_controller, context_of, drive
from pj_core.run import FleetState, RunMonitor, RunParams, RunResult
from pj_core.scenario import Scenario


class Twin:
    """Runs one scenario in the kinematic twin.

    scenario: HAVs, starts, goals, world; params: controller parameters; run: judging and the step cap;
    controller: None = PreventJack with `params`, or any controller of `pj_core.protocol` (a `ControllerSpec`).
    """

    def __init__(self, scenario: Scenario, params: ControllerParams | None = None, run: RunParams | None = None,
                 controller: ControllerSpec | type | Controller | None = None):
        self.scenario = scenario
        self.params = params or ControllerParams()
        self.run_params = run or RunParams()
        self.controller = build_controller(controller, context_of([h.geometry for h in scenario.havs],
                                                                  scenario.world, self.params))
        self.kernels = kernel_seam.kernels()
        """The compiled kernels that step eq. 1-2 (the same arithmetic, in place), None = numpy (PJ_KERNELS)."""

    def run(self, on_step=None, record_trace: bool = True, context_hav: int | None = None) -> RunResult:
        """Simulate until success, deadlock or the step cap.

        on_step(k, decision) is called after each decision; record_trace=False skips the trace (studies);
        context_hav keeps the merged context maps (C_F and B) of every step: that HAV's and the whole fleet's
        (RunResult.context_maps).
        """
        monitor = RunMonitor(self.scenario, self.params, self.run_params, record_trace, context_hav)
        self.controller.reset()
        return drive(self.steps(monitor, on_step), self.controller, self.params.grid, monitor.wants_maps)

    def steps(self, monitor: RunMonitor, on_step=None):
        """The run as a generator: yields the observation of each control step, receives the decision taken from
        it (`pj_core.protocol.drive`, the environments in pj_envs) and returns the RunResult."""
        state = FleetState(self.scenario)
        dt = self.params.dt
        for step in range(self.run_params.max_steps):
            decision = yield monitor.observe(state)
            if on_step is not None:
                on_step(step, decision)
            monitor.record(step, state, decision, self.controller)
            if self.kernels is not None:
                self.kernels.step(state.rear_axle, state.headings, state.lengths, decision.speed, decision.steering, dt)
            else:
                state.rear_axle, state.headings = kinematics.step(state.rear_axle, state.headings, state.lengths,
                                                                  decision.speed, decision.steering, dt)
            if monitor.judge(step + 1, state, decision, decision.speed * dt) is not None:
                break
        return monitor.result(state, self.controller)
