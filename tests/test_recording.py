"""Rerun recordings: valid .rrd files, the documented entity paths, vehicles to their real widths, footprints,
signals, events and outcomes, context maps of every HAV, the blueprint, live viewing options, torus seams."""

import importlib.util
import re
import shutil
import subprocess
import sys
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pandas as pd
import pytest

from pj_app import recording as rl
from pj_core.events import Event, EventKind, Outcome
from pj_core.run import RunParams
from pj_core.scenario_random import random_scenario
from pj_core.twin import Twin
from pj_core.vehicle import axle_positions
from pj_core.world import World

LENGTHS = [(4.0, 5.0, 5.0), (3.5, 1.5, 4.0, 1.5, 4.0)]
GOALS = [((150.0, 100.0, 0.0),), ((60.0, 40.0, 1.0), (80.0, 20.0, -1.0))]
PLANE = World()


def synthetic_trace(lengths, n_steps, world=PLANE, offset=0.0, dt=0.05):
    """HAVs on circles, in the twin's trace format (theta columns NaN beyond each HAV's trailers)."""
    n = len(lengths)
    step = np.repeat(np.arange(n_steps), n)
    hav = np.tile(np.arange(n), n_steps)
    angle = 0.02 * step + 1.3 * hav
    radius = 30.0 + 10.0 * hav
    xy = world.wrap(np.stack([100 + offset + radius * np.cos(angle), 100 + radius * np.sin(angle)], axis=-1))
    columns = {"step": step, "t": step * dt, "hav": hav, "x": xy[:, 0], "y": xy[:, 1]}
    n_segments = np.array([len(hav_lengths) for hav_lengths in lengths])[hav]
    for j in range(11):
        columns[f"theta_{j}"] = np.where(j < n_segments, angle + np.pi / 2 - 0.1 * j, np.nan)
    columns |= {"v": np.full(len(step), 2.0), "phi": np.zeros(len(step)), "goal": np.zeros(len(step), dtype=np.int64)}
    columns["arrived"] = np.zeros(len(step), dtype=bool)
    return columns


def two_simulator_runs(n_steps=60):
    twin = synthetic_trace(LENGTHS, n_steps)
    physics = pd.DataFrame(synthetic_trace(LENGTHS, n_steps, offset=0.5))
    events = [Event(3, 0, EventKind.REPLAN), Event(9, 1, EventKind.FOOTPRINT, other=0)]
    paths = [{"step": 0, "hav": 0, "xy": np.linspace((100.0, 100.0), (150.0, 100.0), 20)},
             {"step": 30, "hav": 0, "xy": np.linspace((120.0, 100.0), (150.0, 100.0), 20)}]  # fmt: skip
    maps = {"hav": 1, "steps": np.arange(0, n_steps, 2), "speeds": np.linspace(-1.0, 4.0, 6),
            "steerings": np.linspace(-0.5, 0.5, 9), "filtered": np.random.default_rng(0).random((n_steps // 2, 6, 9)),
            "blocked": np.zeros((n_steps // 2, 6, 9), dtype=bool)}  # fmt: skip
    common = {"lengths": LENGTHS, "goals": GOALS, "world": World(), "events": events}
    divergence = pd.DataFrame(
        {"t": twin["t"], "hav": twin["hav"], "position_error_m": 0.5 + 0.0 * twin["t"], "heading_error_deg": twin["t"]}
    )
    runs = [{"sim": "twin", "trace": twin, "paths": paths, "maps": maps, **common},
            {"sim": "physics", "trace": physics, **common}]  # fmt: skip
    return runs, divergence


def rerun_cli() -> str | None:
    candidate = Path(sys.executable).parent / "rerun"
    return str(candidate) if candidate.exists() else shutil.which("rerun")


def components_in(path: Path) -> dict[str, set[str]]:
    """Entity path -> its components ("Archetype:field"), read back with `rerun rrd print` (no catalog server)."""
    out = subprocess.run([rerun_cli(), "rrd", "print", str(path)], capture_output=True, text=True, check=True)
    found: dict[str, set[str]] = {}
    for entity, columns in re.findall(r" - /(\S+) - data columns: \[([^\]]*)\]", out.stdout):
        found.setdefault(entity, set()).update(columns.split())
    layers = ("world", "context", "signals", "divergence", "events")
    return {e: c for e, c in found.items() if e.split("/")[0] in layers}


def entity_paths_in(path: Path) -> set[str]:
    return set(components_in(path))


def viewer_check():
    """tools/viewer_check.py as a module."""
    script = Path(__file__).parents[1] / "tools" / "viewer_check.py"
    spec = importlib.util.spec_from_file_location("viewer_check", script)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def needs_rerun_cli():
    if rerun_cli() is None:
        pytest.skip("no rerun CLI to read the file back with")


def with_outcome(runs, outcome="deadlock"):
    for run in runs:
        run["summary"] = {"outcome": outcome, "steps": int(np.max(run["trace"]["step"]))}
        run["names"] = ["tug-a", "tug-b"]
    return runs


PER_PAIR = pd.DataFrame({"hav": [0, 1], "pair": ["twin_physics"] * 2, "split_step": [12, -1]})


@pytest.fixture(scope="module")
def recording(tmp_path_factory):
    runs, divergence = two_simulator_runs()
    divergence = divergence.rename(columns=lambda c: c if c in ("t", "hav") else f"twin_physics_{c}")
    path = tmp_path_factory.mktemp("rrd") / "recording.rrd"
    return rl.write_recording(path, with_outcome(runs), divergence=divergence, follow=1, per_pair=PER_PAIR)


def test_a_two_simulator_recording_is_a_valid_non_empty_rrd(recording):
    assert recording.stat().st_size > 10_000
    assert recording.read_bytes()[:4] == b"RRF2"
    needs_rerun_cli()
    verified = subprocess.run([rerun_cli(), "rrd", "verify", str(recording)], capture_output=True, text=True)
    assert verified.returncode == 0, verified.stderr


def test_the_recording_holds_the_documented_temporal_entities(recording):
    needs_rerun_cli()
    found = components_in(recording)
    temporal = rl.expected_entity_paths("twin", LENGTHS, planned=[0], context_havs=[1], safety_havs=[0, 1])
    temporal |= rl.expected_entity_paths("physics", LENGTHS, safety_havs=[0, 1])
    temporal |= {f"divergence/v{i}/{m}/twin_physics" for i in (0, 1) for m in ("position_error_m", "heading_error_deg")}
    temporal |= {"divergence/v0/split/twin_physics", "events/comparison"}
    assert temporal <= set(found), sorted(temporal - set(found))
    static = {"world", "world/grid", "world/scale", "world/goals/v0", "world/goals/v1", "context/twin/v1/axes"}
    for sim in ("twin", "physics"):
        static |= {f"world/{sim}/v{i}/segment{j}/wheels" for i, hav in enumerate(LENGTHS) for j in range(len(hav))}
        static |= {f"world/{sim}/v{i}/segment0/heading" for i in (0, 1)}
        static |= {f"world/{sim}/footprints/v{i}/name" for i in (0, 1)}
    assert set(found) == temporal | static, sorted(set(found) ^ (temporal | static))
    assert "divergence/v1/split/twin_physics" not in found  # HAV 1 never split


def test_vehicles_are_frames_with_a_static_outline_and_footprints_change_colour_only(recording):
    needs_rerun_cli()
    found = components_in(recording)
    segment = found["world/physics/v1/segment4"]
    assert {"Transform3D:translation", "Transform3D:quaternion", "LineStrips2D:strips"} <= segment
    assert {"Transform3D:translation", "Transform3D:scale", "LineStrips2D:strips", "LineStrips2D:colors"} \
        <= found["world/twin/footprints/v0"]
    assert "LineStrips2D:strips" in found["world/twin/chains/v1"]
    assert found["signals/v0/speed/twin"] >= {"Scalars:scalars", "SeriesLines:names"}
    assert found["signals/v0/events/twin/safety"] >= {"Scalars:scalars", "SeriesPoints:markers"}


def test_segment_frames_sit_at_each_segments_rear_axle_of_the_axle_chain():
    trace = synthetic_trace(LENGTHS, 5)
    for hav, lengths in enumerate(LENGTHS):
        origin, heading, rows = rl.segment_frames(trace, hav, lengths)
        rear = np.stack([trace["x"][rows], trace["y"][rows]], axis=-1)
        headings = np.stack([trace[f"theta_{j}"][rows] for j in range(len(lengths))], axis=-1)
        axles = axle_positions(rear, headings, lengths)
        assert origin.shape == (5, len(lengths), 2)
        np.testing.assert_allclose(origin, axles[:, 1:])
        np.testing.assert_allclose(heading, headings)
        # The segment's front axle is lengths[j] ahead of its origin along Θ_j.
        ahead = origin + np.asarray(lengths) [None, :, None] * np.stack([np.cos(heading), np.sin(heading)], axis=-1)
        np.testing.assert_allclose(ahead, axles[:, :-1])
        chain, _ = rl.chain_points(trace, hav, lengths)
        np.testing.assert_allclose(chain, axles)


def test_yaw_quaternions_are_in_rerun_xyzw_order():
    q = rl.yaw_quaternions([0.0, np.pi / 2])
    np.testing.assert_allclose(q, [[0, 0, 0, 1], [0, 0, np.sqrt(0.5), np.sqrt(0.5)]], atol=1e-12)


def test_a_baggage_train_is_drawn_to_its_preset_widths_with_thin_drawbars():
    from pj_mujoco.model.vehicle_spec import PRESETS, kinematic_lengths

    spec = PRESETS["baggage-4cart"]
    shapes = rl.vehicle_shapes(kinematic_lengths(spec), "baggage-4cart")
    assert [s.kind for s in shapes] == ["tractor"] + ["drawbar", "cart"] * 4
    tractor = shapes[0]
    assert np.ptp(tractor.outline[:, 1]) == pytest.approx(spec.tractor.body_size[1])
    assert tractor.outline[:, 0].min() == pytest.approx(-spec.tractor.body_rear)
    assert len(tractor.wheels) == 4 and {round(x, 6) for x in tractor.wheels[:, :, 0].mean(axis=1)} == {
        0.0, round(spec.tractor.wheelbase, 6)}
    cart = shapes[2]
    assert np.ptp(cart.outline[:, 1]) == pytest.approx(spec.carts[0].body_size[1])
    assert np.ptp(cart.outline[:, 0]) == pytest.approx(spec.carts[0].body_size[0])
    drawbar = shapes[1]
    assert len(drawbar.outline) == 2 and drawbar.radius < tractor.radius
    assert np.ptp(drawbar.outline[:, 0]) == pytest.approx(spec.carts[0].drawbar_length)


def test_a_paper_hav_or_a_preset_with_other_lengths_gets_generic_boxes():
    shapes = rl.vehicle_shapes(LENGTHS[0])
    assert [s.kind for s in shapes] == ["truck", "trailer", "trailer"]
    assert all(np.ptp(s.outline[:, 1]) == pytest.approx(rl.GENERIC_WIDTH) for s in shapes)
    assert [s.kind for s in rl.vehicle_shapes(LENGTHS[1], "baggage-2cart")][0] == "truck"  # 3.5 m is no tractor


def test_the_ideal_twins_actual_speed_and_steering_equal_its_commands():
    scenario = random_scenario(2, 0.12, seed=1)
    result = Twin(scenario, run=RunParams(max_steps=120)).run()
    for hav in range(2):
        rows, speed, steering = rl.actual_motion(result.trace, hav, scenario.havs[hav].geometry.lengths[0],
                                                 scenario.world)
        command_v, command_phi = result.trace["v"][rows], result.trace["phi"][rows]
        moving = np.isfinite(steering)
        assert moving.sum() > 50
        np.testing.assert_allclose(speed[:-1], command_v[:-1], atol=1e-9)
        np.testing.assert_allclose(steering[moving], command_phi[moving], atol=1e-7)
        assert np.isnan(speed[-1])


def test_footprints_overlap_when_closer_than_the_sum_of_their_radii():
    positions = np.array([[[0.0, 0.0], [25.0, 0.0], [100.0, 0.0]],
                          [[0.0, 0.0], [19.0, 0.0], [100.0, 0.0]]])  # fmt: skip
    overlap = rl.overlap_intervals(positions, [10.0, 10.0, 10.0])
    assert overlap.tolist() == [[False, False, False], [True, True, False]]
    torus = World("torus", 100.0)
    wrapped = np.array([[[1.0, 50.0], [95.0, 50.0]]])  # 6 m apart across the seam
    assert rl.overlap_intervals(wrapped, [4.0, 4.0], torus).tolist() == [[True, True]]


def test_rows_with_a_non_finite_state_are_not_drawn():
    trace = synthetic_trace(LENGTHS, 4)
    trace["theta_1"] = trace["theta_1"].copy()
    trace["theta_1"][2] = np.nan  # step 1, HAV 0
    _, _, rows = rl.segment_frames(trace, 0, LENGTHS[0])
    assert list(trace["step"][rows]) == [0, 2, 3]


def test_the_torus_seam_splits_driven_and_planned_paths():
    torus = World("torus", 100.0)
    xy = np.array([[97.0, 50.0], [99.0, 50.0], [1.0, 50.0], [3.0, 50.0], [3.0, 51.0], [3.0, 99.5], [3.0, 0.5]])
    xy = xy[[0, 1, 2, 3, 5, 6]]  # across x = 0, then across y = 0
    pieces = rl.split_at_seam(xy, torus)
    assert [len(piece) for piece in pieces] == [2, 3, 1]
    np.testing.assert_array_equal(np.concatenate(pieces), xy)
    assert len(rl.split_at_seam(xy, World())) == 1
    strips, keep = rl.driven_increments(xy, torus)
    assert list(keep) == [0, 1, 3, 4]
    assert np.abs(np.diff(strips, axis=1)).max() < 50.0
    strips, keep = rl.driven_increments(xy, World())
    assert list(keep) == list(range(6))


def test_context_maps_become_frames_with_blocked_cells_red_and_fast_speeds_on_top():
    filtered = np.zeros((1, 3, 2))
    filtered[0, 2, 0] = 1.0  # fastest speed, most negative steering
    blocked = np.zeros((1, 3, 2), dtype=bool)
    blocked[0, 0, 1] = True  # slowest speed, most positive steering
    image = rl.context_image(filtered, blocked, speeds=[0.0, 1.0, 2.0], steerings=[-0.5, 0.5])
    assert image.shape == (1, 3, 2, 3) and image.dtype == np.uint8
    assert tuple(image[0, 0, 1]) == (20, 255, 20)  # fast row on top, right turn on the right
    assert tuple(image[0, 2, 0]) == rl.BLOCKED_COLOUR
    # The executed action lands on the same pixel: fastest row 0, right turn column 1.
    np.testing.assert_allclose(rl.action_pixels([2.0, 0.0], [-0.5, 0.5], [0.0, 1.0, 2.0], [-0.5, 0.5]),
                               [[1.5, 0.5], [0.5, 2.5]])


def test_event_levels_and_texts_name_the_havs_and_flag_failures():
    assert rl.event_level(EventKind.CHAIN).value == "ERROR"
    assert rl.event_level(Outcome.DIVERGED).value == "ERROR"
    assert rl.event_level(EventKind.BLOCKED).value == "WARN"
    assert rl.event_level(Outcome.DEADLOCK).value == "WARN"
    assert rl.event_level(EventKind.ARRIVAL).value == "INFO"
    assert Event(1, 2, EventKind.FOOTPRINT, other=5).describe() == "v2 footprint (with v5)"
    names = ["a", "b", "tug-c", "d", "e", "tug-f"]
    assert Event(1, 2, EventKind.FOOTPRINT, other=5).describe(names) == "v2 tug-c footprint (with v5 tug-f)"
    assert Event(1, 0, EventKind.ARRIVAL, goal=1).describe(names) == "v0 a arrival at goal 1"


def test_divergence_columns_split_into_measure_and_pair():
    assert rl.divergence_measure("twin_physics_position_error_m") == ("position_error_m", "twin_physics")
    assert rl.divergence_measure("actuated_physics_heading_error_deg") == ("heading_error_deg", "actuated_physics")
    assert rl.divergence_measure("position_error_m") == ("position_error_m", "")


def test_the_recording_id_is_deterministic_and_follows_the_content():
    runs, _ = two_simulator_runs()
    assert rl.recording_id("prevent-jack", runs) == rl.recording_id("prevent-jack", two_simulator_runs()[0])
    assert rl.recording_id("prevent-jack", runs) != rl.recording_id("prevent-jack", two_simulator_runs(50)[0])


def views_of(container):
    """Every view in a blueprint container, depth first."""
    for item in getattr(container, "contents", []):
        if hasattr(item, "contents") and not hasattr(item, "origin"):
            yield from views_of(item)
        else:
            yield item


def test_the_blueprint_overlays_the_simulators_follows_a_hav_and_groups_the_plots_per_hav():
    sims = ("twin", "actuated", "physics")
    bp = rl.blueprint(sims=sims, havs=3, follow=2, names=["tug-a", "tug-b", "tug-c"])
    views = list(views_of(bp.root_container))
    names = [str(view.name) for view in views]
    assert names[:4] == ["all simulators", "twin", "actuated", "physics"]
    follow = next(view for view in views if str(view.name).startswith("follow"))
    assert str(follow.name) == "follow v2 tug-c (physics)" and str(follow.origin) == "world/physics/footprints/v2"
    for i, name in enumerate(["tug-a", "tug-b", "tug-c"]):
        titles = [n for n in names if n.startswith(f"v{i} {name} ")]
        assert titles == [f"v{i} {name} speed v [m/s]", f"v{i} {name} steering φ [deg]",
                          f"v{i} {name} articulation δ_j [deg]", f"v{i} {name} position error [m]",
                          f"v{i} {name} heading error [deg]"]
    assert sum(n.startswith("context map physics") for n in names) == 3 and names[-1] == "events"


def test_the_blueprint_has_a_follow_and_a_signals_layout_for_the_figures():
    follow = list(views_of(rl.blueprint(sims=("twin", "physics"), havs=2, follow=1, layout="follow").root_container))
    assert [str(v.name) for v in follow] == ["follow v1 (physics)", "events"]
    signals = list(views_of(rl.blueprint(sims=("twin", "physics"), havs=2, follow=1, layout="signals").root_container))
    assert str(signals[0].name) == "v1 speed v [m/s]"
    assert all(str(v.name).startswith(("v1 ", "context")) for v in signals)
    with pytest.raises(ValueError, match="layout"):
        rl.blueprint(layout="zoomed")


def test_the_blueprint_shows_context_maps_only_where_they_were_recorded():
    bp = rl.blueprint(sims=("twin", "physics"), havs=2, follow=1, context_sims=["twin"])
    origins = [str(getattr(view, "origin", "")) for view in views_of(bp.root_container)]
    assert "context/twin/v1" in origins and "context/twin/v0" in origins
    assert not [origin for origin in origins if origin.startswith("context/physics")]


def test_a_real_twin_run_records_every_havs_context_maps_and_its_outcome(tmp_path):
    scenario = random_scenario(3, 0.12, seed=1)
    result = Twin(scenario, run=RunParams(max_steps=80)).run(context_hav=1)
    maps = result.context_maps
    assert maps["fleet_filtered"].shape[:2] == (len(maps["steps"]), 3) and len(maps["steps"]) > 50
    np.testing.assert_array_equal(maps["filtered"], maps["fleet_filtered"][:, 1])
    path = rl.write_twin_recording(tmp_path / "twin.rrd", scenario, result, follow=1)
    assert path.stat().st_size > 10_000
    needs_rerun_cli()
    found = entity_paths_in(path)
    assert {f"context/twin/v{i}/map" for i in range(3)} <= found
    lengths = [h.geometry.lengths for h in scenario.havs]
    planned = {plan["hav"] for plan in result.paths}
    assert rl.expected_entity_paths("twin", lengths, planned=planned, context_havs=range(3)) <= found
    assert "world/bounds" in found  # a torus


def test_a_comparison_goes_to_one_recording_with_every_simulator_and_the_divergence(tmp_path):
    scenario = random_scenario(2, 0.12, seed=1)
    twin = Twin(scenario, run=RunParams(max_steps=60)).run(context_hav=0)
    errors = [0.0, 0.1, 0.0, 0.2]
    divergence = pd.DataFrame({"t": [0.0, 0.05, 0.0, 0.05], "hav": [0, 0, 1, 1],
                               "twin_physics_position_error_m": errors})
    per_pair = pd.DataFrame({"hav": [0, 1], "pair": ["twin_physics"] * 2, "split_step": [1, -1]})
    comparison = SimpleNamespace(scenario=scenario, runs={"twin": twin, "physics": twin}, divergence=divergence,
                                 per_pair=per_pair, errors={"physics": "diverged at step 3"})
    path = rl.write_comparison_recording(tmp_path / "recording.rrd", comparison)
    needs_rerun_cli()
    found = entity_paths_in(path)
    assert {"world/twin/v1/segment0", "world/physics/v1/segment0", "divergence/v1/position_error_m/twin_physics",
            "divergence/v0/split/twin_physics", "events/comparison"} <= found
    assert {"context/twin/v1/map", "context/physics/v0/map", "events/physics"} <= found


def test_the_viewer_options_pick_one_live_sink():
    assert not rl.Viewer().live
    assert rl.Viewer(connect="").live and rl.Viewer(spawn=True).live
    with pytest.raises(ValueError, match="one of spawn, connect and serve"):
        rl.Viewer(spawn=True, serve=True)


def test_connect_streams_to_a_running_server_and_still_writes_the_file(tmp_path):
    needs_rerun_cli()
    tools = viewer_check()
    port = tools.free_port()
    server = subprocess.Popen([rerun_cli(), "--serve-grpc", "--bind", "127.0.0.1", "--port", str(port)],
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        tools.wait_for_port(port, 30)
        runs, _ = two_simulator_runs(20)
        viewer = rl.Viewer(connect=f"rerun+http://127.0.0.1:{port}/proxy")
        path = rl.write_recording(tmp_path / "live.rrd", with_outcome(runs), viewer=viewer)
        assert "world/physics/v1/segment4" in entity_paths_in(path)
        assert server.poll() is None  # the server took the stream and still runs
    finally:
        server.terminate()
        server.wait(10)
