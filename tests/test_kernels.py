"""The compiled kernels (pj_kernels, numba) against the numpy reference they replace.

The numpy path is the reference: on pinned scenarios a compiled run must end the same way, take the same
decisions (every field of every step's `Decision`, bit for bit) and drive the same positions (within
1e-9 m; the kernels do the reference's arithmetic in its order, so in practice they are equal). Each
run picks its path with PJ_KERNELS; the suite also runs as a whole with PJ_KERNELS=numpy
(`make test-numpy`), and without numba installed every kernel user falls back to numpy. The suite installs
the kernels into pj_core's seam (tests/conftest.py); pj_core alone never imports them (test_architecture.py).
"""

import math

import numpy as np
import pytest

from pj_core import kernel_seam
from pj_core.controller import Decision, PreventJack
from pj_core.divergence import discrete_frechet
from pj_core.dubins import plan
from pj_core.params import ControllerParams, load_preset
from pj_core.run import RunParams
from pj_core.scenario import HAVTask, Scenario
from pj_core.scenario_random import random_scenario
from pj_core.twin import Twin
from pj_core.vehicle import HAVGeometry
from pj_core.world import World
from pj_kernels import compiled, kernels, plugin

needs_numba = pytest.mark.skipif(plugin.numba is None, reason="numba is not installed: only the numpy path runs")

POSITION_TOLERANCE = 1e-9
"""[m] The issue's bound on compiled against numpy positions."""

DECISION_FIELDS = ("speed", "steering", "blocked", "moving_blocked", "replanned", "rechecked_failed",
                   "cross_track_error", "heading_error", "goal_steering", "evading")


def head_on() -> Scenario:
    """Two HAVs driving at each other on the plane: collision prevention, evasion and the re-check."""
    geometry = HAVGeometry((4.0, 5.0, 5.0))
    return Scenario(world=World(), havs=(HAVTask(geometry, (0.0, 0.0, 0.0), ((80.0, 0.5, 0.0),)),
                                         HAVTask(geometry, (80.0, 0.0, math.pi), ((0.0, -0.5, math.pi),))))


def sharp_turn() -> Scenario:
    """One HAV with many short trailers asked to turn back: jackknife prevention near the limit."""
    geometry = HAVGeometry((3.0,) + (2.0,) * 8)
    return Scenario(world=World(), havs=(HAVTask(geometry, (0.0, 0.0, 0.0), ((-5.0, 10.0, math.pi),)),))


PINNED = {
    "torus, 4 HAVs": (lambda: random_scenario(4, 0.12, seed=3), None, 500),
    "torus, 8 HAVs": (lambda: random_scenario(8, 0.12, seed=7), None, 300),
    "torus, 10 HAVs at 20 %": (lambda: random_scenario(10, 0.2, seed=2), None, 800),
    "plane, head on": (head_on, None, 600),
    "plane, sharp turn": (sharp_turn, None, 600),
    "torus, 3 HAVs, tuned preset": (lambda: random_scenario(3, 0.12, seed=5), "tuned", 400),
    "torus, 3 HAVs, paper-eq7 preset": (lambda: random_scenario(3, 0.12, seed=2), "paper-eq7", 400),
}


def run_on(path: str, monkeypatch, make_scenario, preset, steps, context_hav=None):
    """One twin run on `path` (PJ_KERNELS), with every step's decision."""
    monkeypatch.setenv(kernel_seam.ENVIRONMENT, path)
    params = load_preset(preset) if preset else ControllerParams()
    twin = Twin(make_scenario(), params, RunParams(max_steps=steps))
    decisions: list[Decision] = []
    result = twin.run(on_step=lambda step, decision: decisions.append(decision), context_hav=context_hav)
    return twin, result, decisions


def assert_same_runs(reference, candidate):
    (_, expected, expected_decisions), (_, result, decisions) = reference, candidate
    assert result.outcome == expected.outcome
    assert result.summary["steps"] == expected.summary["steps"]
    assert result.events == expected.events
    assert len(decisions) == len(expected_decisions)
    for step, (want, got) in enumerate(zip(expected_decisions, decisions, strict=True)):
        for name in DECISION_FIELDS:
            assert np.array_equal(getattr(want, name), getattr(got, name)), f"step {step}: Decision.{name} differs"
    for column in ("x", "y"):
        assert np.max(np.abs(result.trace[column] - expected.trace[column])) <= POSITION_TOLERANCE
    for column in [c for c in expected.trace if c.startswith("theta_")]:
        np.testing.assert_array_equal(result.trace[column], expected.trace[column])
    for want, got in zip(expected.paths, result.paths, strict=True):
        assert want["step"] == got["step"] and want["hav"] == got["hav"]
        np.testing.assert_array_equal(want["xy"], got["xy"])


@needs_numba
@pytest.mark.parametrize("name", list(PINNED))
def test_a_compiled_run_takes_the_numpy_runs_decisions_and_drives_its_positions(name, monkeypatch):
    make_scenario, preset, steps = PINNED[name]
    reference = run_on("numpy", monkeypatch, make_scenario, preset, steps)
    candidate = run_on("compiled", monkeypatch, make_scenario, preset, steps)
    assert candidate[0].controller.compiled is not None and reference[0].controller.compiled is None
    assert_same_runs(reference, candidate)


@needs_numba
def test_the_pinned_scenarios_exercise_replans_rechecks_blocking_and_the_second_goal(monkeypatch):
    # The comparison above only means something if the runs go through every branch of the kernels.
    summaries = [run_on("compiled", monkeypatch, *PINNED[name])[1].summary for name in PINNED]
    assert sum(s["replans"] for s in summaries) > 3 * len(PINNED)
    assert sum(s["recheck_fallbacks"] for s in summaries) > 0
    assert sum(s["blocked_events"] for s in summaries) > 0
    assert any(hav["reached"] >= 1 for s in summaries for hav in s["havs"])


@needs_numba
def test_a_run_that_keeps_context_maps_matches_the_numpy_run(monkeypatch):
    # with_maps=True takes the numpy step on a compiled-capable controller
    make_scenario = PINNED["torus, 4 HAVs"][0]
    reference = run_on("numpy", monkeypatch, make_scenario, None, 200, context_hav=1)
    candidate = run_on("compiled", monkeypatch, make_scenario, None, 200, context_hav=1)
    assert_same_runs(reference, candidate)
    np.testing.assert_array_equal(candidate[1].context_maps["filtered"], reference[1].context_maps["filtered"])


@needs_numba
def test_a_run_that_alternates_compiled_and_numpy_steps_is_the_numpy_run(monkeypatch):
    # The followers' search state goes from the compiled arrays to the PathFollower objects and back.
    make_scenario, _, steps = PINNED["torus, 8 HAVs"]
    reference = run_on("numpy", monkeypatch, make_scenario, None, steps)
    monkeypatch.setenv(kernel_seam.ENVIRONMENT, "compiled")
    twin = Twin(make_scenario(), run=RunParams(max_steps=steps))
    decide, count = twin.controller.decide, []

    def alternating(obs, with_maps=False):
        count.append(1)
        return decide(obs, with_maps=len(count) % 3 == 0)

    twin.controller.decide = alternating
    decisions: list[Decision] = []
    result = twin.run(on_step=lambda step, decision: decisions.append(decision))
    assert_same_runs(reference, (twin, result, decisions))


@needs_numba
def test_the_physical_controller_runs_the_numpy_step(monkeypatch):
    monkeypatch.setenv(kernel_seam.ENVIRONMENT, "compiled")
    controller = PreventJack([HAVGeometry((4.0, 5.0))], load_preset("physical"))
    assert controller.compiled is None
    assert PreventJack([HAVGeometry((4.0, 5.0))]).compiled is not None


def test_pj_kernels_numpy_turns_every_kernel_off(monkeypatch):
    monkeypatch.setenv(kernel_seam.ENVIRONMENT, "numpy")
    twin = Twin(random_scenario(2, 0.12, seed=1), run=RunParams(max_steps=20))
    assert kernel_seam.kernels() is None and twin.controller.compiled is None and twin.kernels is None
    assert twin.run().summary["steps"] == 20


def test_pj_core_alone_runs_numpy_and_compiled_without_kernels_is_a_one_line_error(monkeypatch):
    monkeypatch.setattr(kernel_seam, "_installed", None)  # as a script that never calls pj_kernels.install()
    monkeypatch.setenv(kernel_seam.ENVIRONMENT, "auto")
    twin = Twin(random_scenario(2, 0.12, seed=1), run=RunParams(max_steps=20))
    assert twin.controller.compiled is None and twin.kernels is None
    assert twin.run().summary["steps"] == 20
    monkeypatch.setenv(kernel_seam.ENVIRONMENT, "compiled")
    with pytest.raises(ValueError, match=r"PJ_KERNELS=compiled, but no compiled kernels are installed: call "
                                         r"pj_kernels.install\(\) first"):
        Twin(random_scenario(1, 0.12, seed=1))


def test_without_numba_install_leaves_the_numpy_path(monkeypatch):
    monkeypatch.setattr(kernel_seam, "_installed", None)
    monkeypatch.setattr(plugin, "numba", None)
    assert plugin.install() is False and kernel_seam.kernels() is None


@needs_numba
def test_install_puts_the_plugin_into_pj_cores_seam(monkeypatch):
    monkeypatch.setenv(kernel_seam.ENVIRONMENT, "auto")  # `make test-numpy` runs the suite under PJ_KERNELS=numpy
    monkeypatch.setattr(kernel_seam, "_installed", None)
    assert plugin.install() is True and kernel_seam.kernels() is plugin
    assert plugin.install() is True and kernel_seam.kernels() is plugin  # again: the same


def test_a_bad_pj_kernels_value_is_a_one_line_error(monkeypatch):
    monkeypatch.setenv(kernel_seam.ENVIRONMENT, "fast")
    with pytest.raises(ValueError, match=r"PJ_KERNELS must be one of \('auto', 'compiled', 'numpy'\); got 'fast'"):
        Twin(random_scenario(1, 0.12, seed=1))


@needs_numba
def test_the_kernels_mimic_numpys_complex_absolute_and_pairwise_sum():
    assert compiled.cabs_variant() >= 0
    rng = np.random.default_rng(4)
    for n in (1, 7, 8, 9, 20, 127, 128, 129, 300, 1000):
        values = rng.standard_normal(n) * 10.0 ** rng.uniform(-3, 3, n)
        assert kernels._pairwise(values, 0, n) == values.sum()


@needs_numba
def test_compiled_path_samples_are_the_numpy_samples(monkeypatch):
    for start, goal in (((0.0, 0.0, 0.0), (30.0, 5.0, 1.0)), ((1.0, 2.0, 3.0), (1.5, 2.5, -3.0)),
                        ((0.0, 0.0, 0.0), (0.0, 0.0, 0.0)), ((5.0, -3.0, 0.2), (-40.0, 12.0, 2.5))):
        path = plan(start, goal, 7.3)
        monkeypatch.setenv(kernel_seam.ENVIRONMENT, "numpy")
        reference = path.sample(0.1)
        monkeypatch.setenv(kernel_seam.ENVIRONMENT, "compiled")
        np.testing.assert_array_equal(path.sample(0.1), reference)


@needs_numba
def test_the_compiled_planner_gives_the_numpy_planners_paths(monkeypatch):
    # Random poses, near-coincident and identical ones; Python's math.hypot (not the C library's) included.
    rng = np.random.default_rng(8)
    for trial in range(400):
        start = (*rng.uniform(-200, 200, 2), rng.uniform(-7, 7))
        near = (start[0] + rng.normal() * 10 ** rng.uniform(-3, 2), start[1] + rng.normal(), rng.uniform(-7, 7))
        far = (*rng.uniform(-200, 200, 2), rng.uniform(-7, 7))
        goal = start if trial % 40 == 0 else near if trial % 3 == 0 else far
        radius = rng.uniform(2, 40)
        monkeypatch.setenv(kernel_seam.ENVIRONMENT, "numpy")
        reference = plan(start, goal, radius)
        monkeypatch.setenv(kernel_seam.ENVIRONMENT, "compiled")
        assert plan(start, goal, radius) == reference
    for _ in range(2000):
        x, y = rng.standard_normal(2) * 10.0 ** rng.uniform(-8, 8, 2)
        assert kernels._python_hypot(x, y) == math.hypot(x, y)



@needs_numba
def test_the_compiled_frechet_distance_is_the_numpy_one(monkeypatch):
    # Random walks of unequal lengths, one point against many, equal paths, and far-apart ones.
    rng = np.random.default_rng(11)
    cases = [(np.cumsum(rng.normal(size=(m, 2)), axis=0), np.cumsum(rng.normal(size=(n, 2)), axis=0))
             for m, n in ((1, 1), (1, 40), (40, 1), (57, 203), (300, 299), (500, 80))]
    same = np.cumsum(rng.normal(size=(100, 2)), axis=0)
    cases += [(same, same.copy()), (same, same + 1e6), (np.column_stack([same, same[:, :1]]), same)]
    for a, b in cases:
        monkeypatch.setenv(kernel_seam.ENVIRONMENT, "numpy")
        reference = discrete_frechet(a, b)
        monkeypatch.setenv(kernel_seam.ENVIRONMENT, "compiled")
        assert discrete_frechet(a, b) == reference
    a, b = cases[3]
    b = b.copy()
    b[5, 0] = np.nan  # not finite: the numpy reference runs, NaN in, NaN out
    assert math.isnan(discrete_frechet(a, b))


@needs_numba
@pytest.mark.parametrize("preset", ["baggage-tractor", "physical"])
def test_the_actuated_twin_on_the_compiled_step_is_its_numpy_run(monkeypatch, preset):
    # Its substeps (eq. 1-2 at the physics timestep) go through kernels.step; both controllers, 300 steps.
    from pj_core.actuated_twin import ActuatedTwin
    from pj_core.actuation import ActuatorModel

    scenario = random_scenario(3, 0.12, seed=4, world="plane")
    params = load_preset(preset)
    runs = {}
    for path in ("numpy", "compiled"):
        monkeypatch.setenv(kernel_seam.ENVIRONMENT, path)
        twin = ActuatedTwin(scenario, params, RunParams(max_steps=300), actuators=ActuatorModel(), substep=0.01,
                            sample_rate=50.0)
        assert (twin.kernels is None) == (path == "numpy")
        runs[path] = twin.run()
    assert runs["compiled"].outcome == runs["numpy"].outcome
    for column in runs["numpy"].trace:
        np.testing.assert_array_equal(runs["compiled"].trace[column], runs["numpy"].trace[column], err_msg=column)


@needs_numba
def test_the_compiled_articulation_prediction_is_the_numpy_one(monkeypatch):
    # The physical controller's braking-rollout jackknife check on random trains, actions and steering ramps,
    # some joints near or past the 75° limit.
    from pj_core.behaviors.jackknife import predicted_jackknife_danger

    rng = np.random.default_rng(12)
    dangers: list[float] = []
    for trial in range(30):
        k, n_joints, actions = int(rng.integers(1, 4)), int(rng.integers(1, 6)), int(rng.integers(1, 30))
        lengths = np.column_stack([rng.uniform(1.5, 4, k), rng.uniform(1, 5, (k, n_joints))])
        headings = np.cumsum(rng.normal(0, 0.6 if trial % 3 else 1.2, (k, n_joints + 1)), axis=1)
        valid = rng.random((k, n_joints)) < 0.9
        speed = rng.choice([0.0, 1.0, 2.0, 3.0, 4.0], (k, actions))
        steering = rng.uniform(-0.7, 0.7, (k, actions))
        current = rng.uniform(-0.7, 0.7, k)
        limits = (rng.uniform(1, 2.5, k), rng.uniform(0.1, 0.5, k), rng.uniform(0.3, 0.8, k),
                  np.full(k, math.radians(75)))
        results = {}
        for path in ("numpy", "compiled"):
            monkeypatch.setenv(kernel_seam.ENVIRONMENT, path)
            results[path] = predicted_jackknife_danger(headings, lengths, valid, speed, steering, current, limits, 9)
        np.testing.assert_array_equal(results["compiled"], results["numpy"])
        dangers.extend(results["numpy"].ravel().tolist())
    assert 0.05 < np.mean(dangers) < 0.95  # both verdicts occur: the comparison means something


@needs_numba
def test_the_compiled_command_ramp_is_the_shapers_step_loop(monkeypatch):
    # CommandShaper.ramp (the split physics model's control sequence) against `steps` calls of `step`, on random
    # fleets: some vehicles with a steering-acceleration limit, some without, references beyond the limits.
    from pj_core.actuation import ActuatorModel, CommandShaper

    rng = np.random.default_rng(5)
    limited_seen = unlimited_seen = 0
    for _ in range(20):
        n = int(rng.integers(1, 8))
        limits = [ActuatorModel(top_speed=float(rng.uniform(2, 6)), acceleration=float(rng.uniform(0.3, 2)),
                                deceleration=float(rng.choice([rng.uniform(0.5, 4), math.inf])),
                                steering_rate=float(rng.uniform(0.2, 1.5)),
                                steering_acceleration=float(rng.choice([rng.uniform(0.5, 8), math.inf])))
                  for _ in range(n)]
        limited_seen += sum(math.isfinite(lim.steering_acceleration) for lim in limits)
        unlimited_seen += sum(not math.isfinite(lim.steering_acceleration) for lim in limits)
        shapers = {}
        for path in ("numpy", "compiled"):
            monkeypatch.setenv(kernel_seam.ENVIRONMENT, path)
            shaper = CommandShaper(limits, phi_max=rng.uniform(0.5, 0.8, n) if n % 2 else 0.7)
            rows = []
            references = np.random.default_rng(n)
            for _ in range(30):  # control steps, each a new reference held for 5 physics steps
                v_ref, phi_ref = references.uniform(-1, 7, n), references.uniform(-1, 1, n)
                rows.append(np.concatenate(shaper.ramp(v_ref, phi_ref, 0.01, 5)))
            shapers[path] = (np.array(rows), shaper)
        np.testing.assert_array_equal(shapers["compiled"][0], shapers["numpy"][0])
        for state in ("speed", "phi", "phi_rate"):
            np.testing.assert_array_equal(getattr(shapers["compiled"][1], state), getattr(shapers["numpy"][1], state))
    assert limited_seen and unlimited_seen


def _field_paths(cls, prefix=""):
    import dataclasses

    paths = []
    for item in dataclasses.fields(cls):
        default = item.default if item.default is not dataclasses.MISSING else (
            item.default_factory() if item.default_factory is not dataclasses.MISSING else None)
        if dataclasses.is_dataclass(default):
            paths += _field_paths(type(default), f"{prefix}{item.name}.")
        else:
            paths.append(prefix + item.name)
    return paths


def test_every_parameter_of_the_papers_controller_is_read_by_the_compiled_step():
    """A behavior's new parameter must reach the kernels (by field path) or be read through the controller:
    otherwise the compiled step would silently ignore it."""
    from pj_core.params import ControllerParams
    from pj_kernels import compiled, kernels

    paper = {path for path in _field_paths(ControllerParams) if path != "physical"}
    known = set(kernels.CONFIG_PARAMETERS) | set(compiled.READ_THROUGH_THE_CONTROLLER)
    assert paper == known, f"not read by the compiled step: {sorted(paper - known)}; unknown: {sorted(known - paper)}"
    assert len(kernels.CONFIG) == kernels.CONFIG_SIZE == len(set(kernels.CONFIG))
