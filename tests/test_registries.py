"""One word for each thing: the event kinds, the outcomes, the simulators and the clocks, each defined once and
refused by name when unknown."""

import math

import pytest

from pj_app import scenarios
from pj_core.actuated_twin import ActuatedTwin
from pj_core.actuation import ActuatorModel
from pj_core.clocks import MAX_SUBSTEPS, Clocks
from pj_core.events import SAFETY_EVENTS, Event, EventKind, Outcome
from pj_core.params import load_preset
from pj_core.run import RunParams
from pj_mujoco.harness import compare, simulators
from pj_mujoco.params import PhysicsParams


def test_an_unknown_event_kind_is_one_line_naming_the_known_ones():
    with pytest.raises(ValueError, match=r"^unknown event kind 'collision'; known: jackknife, footprint, chain, "
                                         r"arrival, replan, blocked$"):
        EventKind.parse("collision")


def test_an_unknown_outcome_is_one_line_naming_the_known_ones():
    with pytest.raises(ValueError, match=r"^unknown outcome 'error!'; known: success, deadlock, livelock, diverged, "
                                         r"error$"):
        Outcome.parse("error!")


def test_an_event_goes_to_its_json_object_and_back():
    for event in (Event(3, 0, EventKind.ARRIVAL, goal=1), Event(9, 1, EventKind.FOOTPRINT, other=2),
                  Event(4, 2, EventKind.JACKKNIFE)):
        assert Event.from_dict(event.to_dict()) == event
    assert Event(9, 1, EventKind.FOOTPRINT, other=2).to_dict() == {"step": 9, "hav": 1, "kind": "footprint", "other": 2}


def test_a_pair_event_names_the_other_hav_from_either_side():
    event = Event(9, 1, EventKind.CHAIN, other=4)
    assert event.involves(1) and event.involves(4) and not event.involves(2)
    assert event.partner(1) == 4 and event.partner(4) == 1
    assert event.describe(["a", "b", "c", "d", "e"]) == "v1 b chain (with v4 e)"
    assert Event(0, 0, EventKind.ARRIVAL, goal=0).partner(0) is None


def test_the_safety_events_keep_the_summarys_documented_count_names():
    assert [kind.summary_key for kind in SAFETY_EVENTS] == ["jackknife_events", "collision_events",
                                                            "chain_collision_events"]
    assert all(kind.is_safety for kind in SAFETY_EVENTS) and not EventKind.ARRIVAL.is_safety


def test_a_run_books_typed_events_and_counts_them_by_kind():
    result = simulators.build("twin", scenarios.find("crossing-two"), load_preset("baggage-tractor"),
                              RunParams(max_steps=300), PhysicsParams()).run()
    kinds = {event.kind for event in result.events}
    assert EventKind.REPLAN in kinds and all(isinstance(event, Event) for event in result.events)
    for kind in SAFETY_EVENTS:
        assert result.summary[kind.summary_key] == sum(event.kind is kind for event in result.events)


def test_an_unknown_simulator_is_one_line_naming_the_known_ones():
    with pytest.raises(ValueError, match=r"^unknown simulator 'gazebo'; known: twin, actuated, physics$"):
        simulators.simulator("gazebo")
    with pytest.raises(ValueError, match=r"^--simulators must list at least 2 different names of twin, actuated, "
                                         r"physics; got twin$"):
        simulators.check_names(["twin"], "--simulators", at_least=2)


def test_every_simulator_is_built_by_name_with_the_same_arguments():
    scenario = scenarios.find("crossing-two")
    for name in simulators.NAMES:
        built = simulators.build(name, scenario, load_preset("baggage-tractor"), RunParams(max_steps=5),
                                 PhysicsParams())
        assert built.scenario is scenario and built.run_params.max_steps == 5
        assert built.run().summary["steps"] <= 5


def test_the_pairs_are_named_as_the_study_columns_name_them():
    assert simulators.PAIR_NAMES == ("twin_physics", "actuated_physics", "twin_actuated")


def test_clocks_that_fit_give_whole_substeps_and_samples():
    clocks = Clocks(0.05, 0.01, 50.0)
    assert (clocks.substeps, clocks.sample_every) == (5, 2)
    assert clocks.samples(0) == [2, 4] and clocks.samples(5) == [1, 3, 5]
    assert Clocks(0.05, 0.0025, 50.0).substeps == 20


@pytest.mark.parametrize("timestep, what", [(0.025, "sampling period"), (0.03, "control step"),
                                            (0.05 / (MAX_SUBSTEPS + 250), "at most")])
def test_clocks_that_do_not_fit_are_refused_in_one_line(timestep, what):
    with pytest.raises(ValueError, match=rf"^PhysicsParams\.timestep must be .*{what}.*; got "):
        Clocks(0.05, timestep, 50.0)


def test_a_25_ms_timestep_is_refused_the_same_way_by_every_simulator_before_anything_runs():
    """25 ms divides the 50 ms control step but not the 20 ms sampling period: it would sample at 40 Hz."""
    scenario, params = scenarios.find("crossing-two"), load_preset("baggage-tractor")
    physics = PhysicsParams(timestep=0.025)
    expected = (r"^PhysicsParams\.timestep must be a whole fraction of the sampling period 0\.02 s \(50 Hz\); "
                r"got 0\.025$")
    for name in ("actuated", "physics"):
        with pytest.raises(ValueError, match=expected):
            simulators.build(name, scenario, params, RunParams(max_steps=5), physics)
    with pytest.raises(ValueError, match=expected):
        ActuatedTwin(scenario, params, actuators=ActuatorModel(), substep=0.025, sample_rate=50.0)
    with pytest.raises(ValueError, match=expected):
        compare.compare(scenario, params, RunParams(max_steps=5), physics, simulators=("twin", "physics"))
    assert math.isclose(0.05 / 0.025, 2.0)  # (it does divide the control step)
