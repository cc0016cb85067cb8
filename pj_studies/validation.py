"""The validation study: where the kinematic twin can be trusted, over many random physics runs.

Closed-loop runs are chaotic (a 1e-12 m change of one start pose moves a physics trace by metres after ~600
steps), so whether the paper's kinematic results carry over to real vehicles is judged statistically: many
random scenarios, each run in the three simulators of `pj_mujoco.harness.compare` with the same controller preset,

    twin      the ideal kinematic twin (the paper's simulation)
    actuated  the actuated twin (the same kinematics through the vehicles' identified actuators)
    physics   MuJoCo

    validate  N_H × ρ × controller preset cells, `runs` random fleets each (`pj_mujoco.harness.fleets`: baggage
              tractors with 1-4 carts, starts and two goal sets placed as in paper 5.1, a plane)
    validity  the same over one physical parameter at a time (`VALIDITY_PARAMETERS`): the physics vehicle
              (friction, hitch offset, payload, wheel collision shape), the physics loop (timestep,
              acceleration limit) or the controller (speed limit) changes; the twins keep the nominal
              vehicle presets, as a user of the kinematic results would

Seeds: run k of a cell uses seed `seed_base + k`, so every controller preset and every parameter value meets
the same scenarios (paired). One row per run (`SCHEMA`):

    identity      run_id, study, cell, n_havs, density, seed, max_steps, preset (controller preset),
                  parameter, value, value_label (validity only), vehicle_presets, hav_preset
    outcome       the physics outcome (the store's column): success | deadlock | livelock | diverged (the
                  MuJoCo model blew up) | error (the task raised)
    per simulator outcome_{twin,actuated,physics}; steps_*; {sim}_jackknife_events, {sim}_footprint_events,
                  {sim}_chain_events; {sim}_wall_time_s; {sim}_reached (goals per HAV);
                  {sim}_max_lateral_acceleration (max commanded v² tan|φ| / l0 [m/s²])
    per pair      {pair}_{measure}_median / _max over the run's HAVs for the bias-free measures of
                  `pj_mujoco.harness.compare` (mean/max error before the split, equal-arc Fréchet before the split
                  and whole, directed Hausdorff, arrival delay); {pair}_first_split_step; {pair}_outcome_agree;
                  {pair}_events_agree (every HAV has the same kinds of safety events with the same others);
                  per HAV {pair}_frechet_hav, {pair}_hausdorff_hav, {pair}_max_error_before_split_hav
    pairs         twin_physics, actuated_physics, twin_actuated
    the ceiling   with a perturbation ε > 0 (`--perturbation`, ValidationStudy.perturbation) every simulator runs the
                  scenario once more with HAV 0's start moved by ε in a direction drawn from the seed
                  (`pj_core.scenario.perturb_start`, rng (seed, PERTURBATION_STREAM)): outcome_{sim}_perturbed,
                  steps_{sim}_perturbed, {sim}_perturbed_{event}_events, and the pair measures of each simulator
                  against itself from the moved start ({sim}_perturbed_{measure}_median, ..._outcome_agree, ...):
                  how often a simulator agrees with itself when a start moves by about another's model error,
                  the ceiling any twin's agreement with physics is read against. Null with ε = 0.
"""

from __future__ import annotations

import dataclasses
import math
import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pyarrow as pa

import pj_kernels
from pj_core.events import SAFETY_EVENTS, Outcome
from pj_core.scenario import perturb_start
from pj_mujoco.harness import simulators as registry
from pj_mujoco.model.vehicle_spec import WHEEL_SHAPES
from pj_studies.runs import error_row, format_density, make_run_id
from pj_studies.store import OUTCOMES
from pj_studies.studies import _check_runs, check_densities, check_sizes, format_value

STUDIES = ("validate", "validity")
"""The study names this module designs."""

SIMULATORS = registry.NAMES
PAIRS = registry.PAIR_NAMES
"""The compared pairs (A_B: B measured against A), `pj_mujoco.harness.simulators.PAIRS`."""

MEASURES = ("mean_error_before_split", "max_error_before_split", "frechet_before_split", "frechet", "hausdorff",
            "arrival_delay")
"""The per-pair measures of `pj_mujoco.harness.compare` summarised per run (median and max over HAVs) [m; s for
the delay]."""

HAV_MEASURES = ("frechet", "hausdorff", "max_error_before_split")
"""The per-pair measures also kept per HAV (the distributions of the report)."""

EVENTS = tuple(kind.value for kind in SAFETY_EVENTS)
"""Safety events counted per simulator: jackknife, footprint overlap (eq. 5), polygonal-chain intersection (eq. 6)."""

VALIDATION_OUTCOMES = (*OUTCOMES, Outcome.DIVERGED.value)
"""What a validation row's `outcome` (the physics run's) may be: the study outcomes and "diverged" (PhysicsDiverged)."""

CEILING_PAIRS = tuple(f"{sim}_perturbed" for sim in SIMULATORS)
"""Each simulator against itself from a moved start (the chaos ceiling): twin_perturbed, actuated_perturbed,
physics_perturbed."""

PERTURBATION_STREAM = 1
"""The second word of the perturbation's rng seed (seed, 1): its direction is drawn apart from the scenario."""

PERTURBED_HAV = 0
"""Whose start moves: one HAV is enough to start the chaos and the cheapest (HAV 0)."""

MAX_VALIDATION_HAVS = 10
"""Largest N_H of a validation study: the physics runs all HAVs in one MuJoCo model (10 HAVs ~ 10x real time)."""

MAX_PERTURBATION = 1.0
"""[m] Largest chaos-ceiling perturbation: beyond a metre the moved start is another scenario, not a model error."""


def _schema() -> pa.Schema:
    string, integer, real = pa.string(), pa.int64(), pa.float64()
    fields = [("run_id", string), ("study", string), ("cell", string), ("n_havs", integer), ("density", real),
              ("parameter", string), ("value", real), ("value_label", string), ("seed", integer),
              ("max_steps", integer), ("preset", string), ("vehicle_presets", pa.list_(string)),
              ("hav_preset", pa.list_(string)), ("outcome", string), ("error", string), ("traceback", string),
              ("wall_time_s", real), ("physics_error", string), ("physics_real_time_factor", real)]
    for sim in SIMULATORS:
        fields += [(f"outcome_{sim}", string), (f"steps_{sim}", integer)]
        fields += [(f"{sim}_{event}_events", integer) for event in EVENTS]
        fields += [(f"{sim}_wall_time_s", real), (f"{sim}_reached", pa.list_(integer)),
                   (f"{sim}_max_lateral_acceleration", real)]
    for pair in PAIRS:
        fields += _pair_fields(pair)
    fields += [("perturbation", real)]
    for sim in SIMULATORS:
        fields += [(f"outcome_{sim}_perturbed", string), (f"steps_{sim}_perturbed", integer)]
        fields += [(f"{sim}_perturbed_{event}_events", integer) for event in EVENTS]
    for pair in CEILING_PAIRS:
        fields += _pair_fields(pair)
    return pa.schema(fields)


def _pair_fields(pair: str) -> list[tuple[str, pa.DataType]]:
    real, flag = pa.float64(), pa.bool_()
    fields = [(f"{pair}_{measure}_{stat}", real) for measure in MEASURES for stat in ("median", "max")]
    fields += [(f"{pair}_first_split_step", pa.int64()), (f"{pair}_outcome_agree", flag),
               (f"{pair}_events_agree", flag)]
    return fields + [(f"{pair}_{measure}_hav", pa.list_(real)) for measure in HAV_MEASURES]


SCHEMA = _schema()
"""Every part of a validation study has exactly this schema (error rows hold nulls)."""

ADDED_COLUMNS = frozenset(name for name in SCHEMA.names if "perturb" in name)
"""Columns added after studies were made: a part written before them still loads, with them null."""


# --- the physical parameters of the validity map ----------------------------------------------------------------


@dataclass(frozen=True)
class ValidityParameter:
    """One physical parameter of the validity map.

    name      the option value (`--parameter`)
    symbol    its symbol and unit, for tables and figure axes
    where     "vehicle" (the physics vehicle's spec), "physics" (`PhysicsParams`) or "controller"
              (`ControllerParams`: every simulator)
    low, high the physical bounds of a value (inclusive)
    values    the default values of the map (the nominal one among them)
    nominal   the value of the shipped presets
    labels    for a categorical parameter, the names its integer values stand for
    """

    name: str
    symbol: str
    where: str
    low: float
    high: float
    values: tuple[float, ...]
    nominal: float
    labels: tuple[str, ...] = ()

    def check(self, value: float, option: str = "--values") -> float:
        ok = isinstance(value, int | float) and not isinstance(value, bool) and not math.isnan(value) \
            and self.low <= value <= self.high
        if self.labels:
            ok = ok and float(value).is_integer()
        if not ok:
            allowed = (f"one of {', '.join(self.labels)}" if self.labels else
                       f"in [{self.low:g}, {self.high:g}] ({self.symbol})")
            raise ValueError(f"{option}: {self.name} must be {allowed}; got {value!r}")
        return float(value)

    def label(self, value: float) -> str:
        return self.labels[int(value)] if self.labels else format_value(value)

    def parse(self, text: str) -> float:
        """A value as given on the command line (a label for a categorical parameter)."""
        if self.labels:
            if text not in self.labels:
                raise ValueError(f"--values: {self.name} must be one of {', '.join(self.labels)}; got {text!r}")
            return float(self.labels.index(text))
        try:
            return float(text)
        except ValueError:
            raise ValueError(f"--values: {self.name} takes numbers ({self.symbol}); got {text!r}") from None


VALIDITY_PARAMETERS = {p.name: p for p in (
    ValidityParameter("friction", "μ [-]", "vehicle", 0.05, 1.5, (0.2, 0.3, 0.4, 0.6, 0.8, 1.0), 0.8),
    ValidityParameter("hitch_offset", "a [m]", "vehicle", 0.0, 1.0, (0.0, 0.1, 0.25, 0.5, 0.75), 0.0),
    ValidityParameter("payload", "m_payload [kg] per cart", "vehicle", 0.0, 3000.0, (0.0, 250.0, 500.0, 1000.0, 2000.0),
                      0.0),
    ValidityParameter("speed_limit", "v^max [m/s]", "controller", 0.5, 4.0, (1.0, 1.5, 2.0, 3.0, 4.0), 4.0),
    ValidityParameter("acceleration", "a_max [m/s²]", "physics", 0.1, math.inf, (0.25, 0.5, 1.0, 2.0, 4.0), 1.0),
    ValidityParameter("timestep", "Δt_phys [s]", "physics", 0.0005, 0.01, (0.001, 0.002, 0.0025, 0.005, 0.01), 0.01),
    ValidityParameter("wheel_shape", "wheel collision shape", "vehicle", 0, len(WHEEL_SHAPES) - 1, (0.0, 1.0, 2.0),
                      0.0, labels=WHEEL_SHAPES),
)}
"""The validity map's parameters. Bounds: μ from ice (0.05) to racing rubber (1.5); hitch offsets up to 1 m
(the tractor's wheelbase is 1.8 m); payloads up to 3 t a cart (AHM 970 carts carry about 2 t); the speed limit
up to the tractors' top speed (4 m/s, the physics scene refuses more); any acceleration above 0.1 m/s² (inf =
none); timesteps that divide both the 20 ms sampling period and the 50 ms control step, up to the 10 ms
beyond which the open-loop responses drift (docs/physics_model.md)."""


def check_timestep(value: float) -> None:
    """A physics timestep that fits the default clocks (`pj_core.clocks.Clocks`); ValueError naming --values."""
    from pj_core.clocks import Clocks
    from pj_core.params import ControllerParams
    from pj_mujoco.params import PhysicsParams

    try:
        Clocks(ControllerParams().dt, value, PhysicsParams().sample_rate)
    except ValueError as error:
        raise ValueError(f"--values: timestep {value:g} s: {error}") from None


def check_validity_value(parameter: str, value: float) -> float:
    """`value` of `parameter`, checked against its physical bounds (one-line ValueError naming both)."""
    if parameter not in VALIDITY_PARAMETERS:
        raise ValueError(f"unknown validity parameter {parameter!r}; known: {', '.join(VALIDITY_PARAMETERS)}")
    value = VALIDITY_PARAMETERS[parameter].check(value)
    if parameter == "timestep":
        check_timestep(value)
    return value


def vehicle_variant(spec, parameter: str | None, value: float | None):
    """The physics vehicle `spec` with the validity parameter applied (unchanged for other parameters)."""
    if parameter == "friction":
        return dataclasses.replace(spec, friction=dataclasses.replace(spec.friction, sliding=float(value)))
    if parameter == "hitch_offset":
        return spec.with_hitch_offset(float(value))
    if parameter == "payload":
        return dataclasses.replace(spec, carts=tuple(dataclasses.replace(c, payload_mass=float(value))
                                                     for c in spec.carts))
    if parameter == "wheel_shape":
        return dataclasses.replace(spec, wheel_shape=WHEEL_SHAPES[int(value)])
    return spec


def physics_settings(parameter: str | None, value: float | None) -> dict[str, Any]:
    """The `PhysicsParams` fields the validity parameter sets (none for the others)."""
    if parameter in ("timestep", "acceleration"):
        return {parameter: float(value)}
    return {}


def controller_variant(params: dict[str, Any], parameter: str | None, value: float | None) -> dict[str, Any]:
    """The controller parameters with the validity parameter applied (the speed limit v^max)."""
    if parameter != "speed_limit":
        return params
    from pj_core.params import ControllerParams

    return ControllerParams.from_dict(params).replace("grid.v_max", float(value)).to_dict()


# --- one run ---------------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class ValidationTask:
    """One validation run: a random fleet (seed), a controller preset, the three simulators.

    params: the `ControllerParams.to_dict()` of the controller preset named `preset`; parameter / value: the
    validity map's physical parameter (None in the validate study).
    """

    study: str
    cell: str
    n_havs: int
    density: float
    seed: int
    max_steps: int
    params: dict[str, Any] = field(hash=False, compare=False)
    preset: str = "baggage-tractor"
    vehicle_presets: tuple[str, ...] = ()
    parameter: str | None = None
    value: float | None = None
    n_goals: int = 2
    perturbation: float = 0.0

    @property
    def run_id(self) -> str:
        return make_run_id(self.study, self.cell, self.seed)


def _finite_median_max(values) -> tuple[float | None, float | None]:
    finite = sorted(float(v) for v in values if v is not None and math.isfinite(v))
    if not finite:
        return None, None
    k = len(finite)
    median = finite[k // 2] if k % 2 else 0.5 * (finite[k // 2 - 1] + finite[k // 2])
    return median, finite[-1]


def _none_if_nan(value) -> float | None:
    return None if value is None or not math.isfinite(float(value)) else float(value)


def execute_validation(task: ValidationTask) -> dict[str, Any]:
    """Run `task` in the ideal twin, the actuated twin and MuJoCo and return its row; an exception becomes an
    "error" row (a physics model that blows up is not an exception: outcome "diverged")."""
    pj_kernels.install()  # a pool or Dask worker runs the compiled kernels as the `pj` command does
    started = time.perf_counter()
    try:
        from pj_core.params import ControllerParams
        from pj_core.run import RunParams
        from pj_mujoco.harness import compare
        from pj_mujoco.harness.fleets import random_fleet_scenario
        from pj_mujoco.model.vehicle_spec import preset
        from pj_mujoco.params import PhysicsParams

        scenario = random_fleet_scenario(task.n_havs, task.density, task.seed, task.vehicle_presets, task.n_goals)
        params = ControllerParams.from_dict(controller_variant(task.params, task.parameter, task.value))
        physics = PhysicsParams(**physics_settings(task.parameter, task.value))
        specs = [vehicle_variant(preset(hav.preset), task.parameter, task.value) for hav in scenario.havs]
        run = RunParams(max_steps=task.max_steps)
        result = compare.compare(scenario, params, run, physics, context_hav=None, specs=specs)
        ceiling = None
        if task.perturbation > 0:
            moved = perturb_start(scenario, task.perturbation, np.random.default_rng([task.seed, PERTURBATION_STREAM]),
                                  PERTURBED_HAV)
            ceiling = compare.compare(moved, params, run, physics, context_hav=None, specs=specs)
    except Exception as error:  # a failing run is data, not a reason to stop the study
        return {**error_row(task, error, time.perf_counter() - started), **_identity(task)}
    row = comparison_row(task, result, time.perf_counter() - started)
    if ceiling is not None:
        row |= ceiling_columns(result, ceiling, compare.SplitRule.of(params.grid))
        row["wall_time_s"] = float(time.perf_counter() - started)
    return row


def _identity(task: ValidationTask) -> dict[str, Any]:
    label = None
    if task.parameter is not None:
        label = VALIDITY_PARAMETERS[task.parameter].label(task.value)
    return {"run_id": task.run_id, "study": task.study, "cell": task.cell, "n_havs": task.n_havs,
            "density": float(task.density), "parameter": task.parameter,
            "value": None if task.value is None else float(task.value), "value_label": label, "seed": task.seed,
            "max_steps": task.max_steps, "preset": task.preset, "vehicle_presets": list(task.vehicle_presets),
            "perturbation": float(task.perturbation)}


def max_lateral_acceleration(trace: dict[str, Any], scenario) -> float | None:
    """max over steps and HAVs of the commanded a_lat = v_ref² tan|φ_ref| / l0 [m/s²]: the no-slip model's lateral
    acceleration of the tractor's rear axle at the decision's references (the trace's v and φ; in the actuated twin
    and the physics the shaped speed trails a rising reference). None without a trace."""
    import numpy as np

    if not trace:
        return None
    l0 = np.array([hav.geometry.lengths[0] for hav in scenario.havs])[trace["hav"]]
    demand = trace["v"] ** 2 * np.tan(np.abs(trace["phi"])) / l0
    demand = demand[np.isfinite(demand)]
    return float(demand.max()) if len(demand) else None


def comparison_row(task: ValidationTask, result, wall_time_s: float) -> dict[str, Any]:
    """The row of a finished validation run, from its `pj_mujoco.harness.compare.Comparison`."""
    outcomes = {name: result.outcome(name).value for name in SIMULATORS}
    row: dict[str, Any] = {**_identity(task), "outcome": outcomes["physics"], "error": None, "traceback": None,
                           "wall_time_s": float(wall_time_s), "physics_error": result.errors.get("physics"),
                           "hav_preset": [hav.preset for hav in result.scenario.havs]}
    row["physics_real_time_factor"] = _none_if_nan(result.physics.summary.get("real_time_factor"))
    for name in SIMULATORS:
        summary = result.runs[name].summary
        row[f"outcome_{name}"] = outcomes[name]
        row[f"steps_{name}"] = int(summary["steps"])
        for kind in SAFETY_EVENTS:
            row[f"{name}_{kind}_events"] = int(summary[kind.summary_key])
        row[f"{name}_wall_time_s"] = float(summary["wall_time_s"])
        row[f"{name}_reached"] = [int(h["reached"]) for h in summary["havs"]]
        row[f"{name}_max_lateral_acceleration"] = max_lateral_acceleration(result.runs[name].trace, result.scenario)
    per_pair = result.per_pair
    for pair in PAIRS:
        a, b = registry.PAIRS[PAIRS.index(pair)]
        row |= _pair_columns(pair, per_pair[per_pair["pair"] == pair], outcomes[a] == outcomes[b])
    return row


def _pair_columns(pair: str, group, outcome_agree: bool) -> dict[str, Any]:
    """A pair's columns of a row from its per-HAV rows (`per_pair`'s) and whether the two outcomes agree."""
    row: dict[str, Any] = {}
    for measure in MEASURES:
        column = measure + ("_s" if measure == "arrival_delay" else "_m")
        row[f"{pair}_{measure}_median"], row[f"{pair}_{measure}_max"] = _finite_median_max(group[column])
    split = [int(s) for s in group["split_step"] if s >= 0]
    row[f"{pair}_first_split_step"] = min(split) if split else -1
    row[f"{pair}_outcome_agree"] = bool(outcome_agree)
    row[f"{pair}_events_agree"] = bool(group["events_agree"].all())
    for measure in HAV_MEASURES:
        row[f"{pair}_{measure}_hav"] = [_none_if_nan(v) for v in group[f"{measure}_m"]]
    return row


def ceiling_columns(result, ceiling, rule) -> dict[str, Any]:
    """The chaos ceiling's columns: each simulator's run from the moved start (`ceiling`, a Comparison) and its pair
    measures against the same simulator's run in `result`."""
    from pj_mujoco.harness import compare

    row: dict[str, Any] = {}
    for sim in SIMULATORS:
        summary, outcome = ceiling.runs[sim].summary, ceiling.outcome(sim).value
        row[f"outcome_{sim}_perturbed"], row[f"steps_{sim}_perturbed"] = outcome, int(summary["steps"])
        for kind in SAFETY_EVENTS:
            row[f"{sim}_perturbed_{kind}_events"] = int(summary[kind.summary_key])
        names = (sim, f"{sim}_perturbed")
        group = compare.measure_two_runs(result.scenario, result.runs[sim], ceiling.runs[sim], names,
                                         result.runs[sim].summary["dt"], (result.outcome(sim), outcome), rule)
        row |= _pair_columns(f"{sim}_perturbed", group, result.outcome(sim).value == outcome)
    return row


# --- the designs -------------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class ValidationStudy:
    """The defaults of `pj study validate` and `pj study validity`.

    sizes               N_H values
    densities           ρ values (the square the starts and goals are drawn in, paper 5.1)
    runs                random fleets per cell
    max_steps           step cap of every simulator (livelock beyond) [control steps]
    controller_presets  controller presets, each on the same fleets: baggage-tractor (the paper's baseline
                        with a one-wheelbase lookahead, what `pj compare` runs: the literal baseline puts a
                        1.8 m tractor into a steering limit cycle) and physical (ours, opt-in)
    vehicle_presets     the vehicles a fleet is drawn from
    perturbation   ε [m] how far HAV 0's start moves for the chaos ceiling (module docstring): 1 cm, about the
                        actuated twin's own model error before the split (docs/validation.md); 0 = no ceiling
    """

    sizes: tuple[int, ...] = (1, 2, 3)
    densities: tuple[float, ...] = (0.12,)
    runs: int = 50
    max_steps: int = 3000
    controller_presets: tuple[str, ...] = ("baggage-tractor", "physical")
    vehicle_presets: tuple[str, ...] = ("baggage-1cart", "baggage-2cart", "baggage-3cart", "baggage-4cart")
    validity_sizes: tuple[int, ...] = (1,)
    validity_runs: int = 20
    perturbation: float = 0.01


VALIDATION = ValidationStudy()


@dataclass(frozen=True)
class ValidationDesign:
    """N_H × ρ × controller preset (× one physical parameter's values, study "validity") cells, `runs` each.

    params: controller preset name -> its `ControllerParams.to_dict()` (resolved once, when the study is made, and
    stored in the manifest: a preset file edited later does not change a study that is resumed).
    """

    study: str
    sizes: tuple[int, ...]
    densities: tuple[float, ...]
    runs: int
    max_steps: int
    params: dict[str, dict[str, Any]]
    vehicle_presets: tuple[str, ...] = VALIDATION.vehicle_presets
    parameter: str | None = None
    values: tuple[float, ...] = ()
    seed_base: int = 0
    n_goals: int = 2
    world: str = "plane"
    perturbation: float = 0.0

    schema = SCHEMA
    added_columns = ADDED_COLUMNS
    outcomes = VALIDATION_OUTCOMES
    execute = staticmethod(execute_validation)

    def __post_init__(self) -> None:
        from pj_mujoco.model.vehicle_spec import preset

        if self.study not in STUDIES:
            raise ValueError(f"unknown validation study {self.study!r}; known: {', '.join(STUDIES)}")
        if self.world != "plane":
            raise ValueError(f"--world {self.world}: a validation study runs physics, which needs a plane world "
                             "(the physics scene has no torus)")
        check_sizes(self.sizes)
        if max(self.sizes) > MAX_VALIDATION_HAVS:
            raise ValueError(f"--sizes: a validation study takes N_H <= {MAX_VALIDATION_HAVS}; got {max(self.sizes)}")
        check_densities(self.densities)
        if not self.params:
            raise ValueError("--params is empty; name at least one controller preset, e.g. --params physical")
        for name in self.params:
            if not name or "/" in name or any(c.isspace() for c in name):
                raise ValueError(f"--params: {name!r} cannot name a cell (no '/', no spaces); give a preset name")
        if not self.vehicle_presets:
            raise ValueError("--vehicles is empty; name at least one vehicle preset, e.g. baggage-2cart")
        for name in self.vehicle_presets:
            preset(name)
        if self.study == "validity":
            if self.parameter is None:
                raise ValueError("--parameter is missing; give one of " + ", ".join(VALIDITY_PARAMETERS))
            if not self.values:
                raise ValueError(f"--values is empty; give values of {self.parameter}")
            for value in self.values:
                check_validity_value(self.parameter, value)
            if len(set(self.values)) != len(self.values):
                raise ValueError(f"--values lists a value twice: {self.values}")
        elif self.parameter is not None or self.values:
            raise ValueError("--parameter and --values belong to `pj study validity`")
        if not (isinstance(self.perturbation, int | float) and not isinstance(self.perturbation, bool)
                and 0 <= self.perturbation <= MAX_PERTURBATION):
            raise ValueError(f"--perturbation must be a distance in [0, {MAX_PERTURBATION:g}] m (0: no ceiling); "
                             f"got {self.perturbation!r}")
        n_cells = len(self.sizes) * len(self.densities) * len(self.params) * max(1, len(self.values))
        _check_runs(n_cells, self.runs, self.seed_base, self.max_steps)
        self._check_controllers()

    def _check_controllers(self) -> None:
        """Each controller preset builds, and asks for no more than the vehicles can do (before any run)."""
        from pj_core.params import ControllerParams
        from pj_mujoco.model.vehicle_spec import preset
        from pj_mujoco.sim.scene import check_consistency

        specs = [preset(name) for name in self.vehicle_presets]
        for name, data in self.params.items():
            values = self.values if self.parameter == "speed_limit" else (None,)
            for value in values:
                params = ControllerParams.from_dict(controller_variant(data, self.parameter, value))
                try:
                    check_consistency(params, specs)
                except ValueError as error:
                    raise ValueError(f"--params {name}: {error}") from None

    def identity(self) -> dict[str, Any]:
        """What makes two invocations the same study (everything but `runs`)."""
        data = dataclasses.asdict(self)
        data.pop("runs")
        data.pop("study")
        if not data["perturbation"]:
            data.pop("perturbation")  # as studies made before the ceiling recorded it
        return data

    def cells(self) -> list[tuple[int, float, str, float | None]]:
        values = self.values or (None,)
        return [(n, d, name, v) for v in values for n in self.sizes for d in self.densities for name in self.params]

    def cell_name(self, n: int, density: float, name: str, value: float | None) -> str:
        cell = f"n{n}-rho{format_density(density)}-{name}"
        if value is None:
            return cell
        return f"{self.parameter}={VALIDITY_PARAMETERS[self.parameter].label(value)}-{cell}"

    def tasks(self) -> list[ValidationTask]:
        """Seed by seed through all cells, so that a study stopped partway has about as many runs in every cell
        (the same scenarios for every controller preset and value)."""
        return [ValidationTask(self.study, self.cell_name(n, d, name, v), n, d, self.seed_base + k, self.max_steps,
                               self.params[name], preset=name, vehicle_presets=tuple(self.vehicle_presets),
                               parameter=self.parameter, value=v, n_goals=self.n_goals,
                               perturbation=self.perturbation)
                for k in range(self.runs) for n, d, name, v in self.cells()]


def validation_design(study: str = "validate", *, sizes=VALIDATION.sizes, densities=VALIDATION.densities,
                      runs: int = VALIDATION.runs, max_steps: int = VALIDATION.max_steps,
                      controller_presets=VALIDATION.controller_presets, vehicle_presets=VALIDATION.vehicle_presets,
                      parameter: str | None = None, values=(), seed_base: int = 0,
                      world: str = "plane", perturbation: float = VALIDATION.perturbation) -> ValidationDesign:
    """A validation design with its controller presets resolved (`pj_core.params.load_preset`)."""
    from pj_core.params import load_preset

    controller_presets = tuple(controller_presets)
    if len(set(controller_presets)) != len(controller_presets):
        raise ValueError(f"--params lists a preset twice: {', '.join(controller_presets)}")
    params = {name: load_preset(name).to_dict() for name in controller_presets}
    return ValidationDesign(study, tuple(sizes), tuple(float(d) for d in densities), runs, max_steps, params,
                            tuple(vehicle_presets), parameter, tuple(float(v) for v in values), seed_base,
                            world=world, perturbation=float(perturbation))


def design_from_manifest(manifest: dict[str, Any]) -> ValidationDesign:
    """The design a validation study folder's study.json describes."""
    data = dict(manifest.get("design", {}))
    for key in ("sizes", "densities", "vehicle_presets", "values"):
        data[key] = tuple(data.get(key, ()))
    return ValidationDesign(study=manifest["study"], runs=manifest["runs"], **data)
