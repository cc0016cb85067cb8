"""Scenarios: random generation after paper 5.1, validation, and the JSON file form."""

from __future__ import annotations

import json
import math
import re

import numpy as np
import pytest
from scipy import stats

from pj_app.scenarios import SCENARIO_DIR
from pj_core.scenario import HAVTask, Scenario
from pj_core.scenario_io import read_scenario, scenario_from_dict, scenario_to_dict, write_scenario
from pj_core.scenario_random import PlacementError, random_hav_geometry, random_scenario, torus_size
from pj_core.vehicle import MAX_TRAILERS, HAVGeometry, chains_intersect
from pj_core.world import World

N_GEOMETRIES = 20_000
"""Sample size of the distribution tests; with p > 0.001 a correct sampler fails 1 seed in 1,000."""

P_MIN = 1e-3
"""Significance level of the distribution tests."""

CROSSING = SCENARIO_DIR / "crossing-two.json"


@pytest.fixture(scope="module")
def geometries() -> list[HAVGeometry]:
    rng = np.random.default_rng(20_251_231)
    return [random_hav_geometry(rng) for _ in range(N_GEOMETRIES)]


def pairwise_min_image_distances(world: World, positions: np.ndarray) -> np.ndarray:
    """(H, H) distances, computed here coordinate by coordinate, not through World.distance."""
    d = np.abs(positions[:, None, :] - positions[None, :, :])
    if world.is_torus:
        d = np.minimum(d, world.size - d)
    return np.hypot(d[..., 0], d[..., 1])


def assert_footprints_apart(scenario: Scenario, positions: np.ndarray) -> None:
    distance = pairwise_min_image_distances(scenario.world, positions)
    allowed = scenario.radii[:, None] + scenario.radii[None, :]
    i, h = np.triu_indices(scenario.n_havs, k=1)
    assert np.all(distance[i, h] > allowed[i, h])


def two_hav_dict(**hav_changes) -> dict:
    """A valid two-HAV scenario in file form; hav_changes replace keys of havs[1] (None deletes)."""
    second = {
        "name": "b",
        "lengths": [3.0, 2.0, 5.0],
        "start": {"x": 0.0, "y": 40.0, "heading_deg": -90.0},
        "goals": [{"x": 40.0, "y": 0.0, "heading_deg": 0.0}, {"x": 0.0, "y": 40.0, "heading_deg": 90.0}],
    }
    for key, value in hav_changes.items():
        if value is None:
            del second[key]
        else:
            second[key] = value
    return {
        "name": "two",
        "world": {"kind": "plane", "size": None},
        "havs": [
            {
                "name": "a",
                "lengths": [3.0, 2.0, 5.0],
                "start": {"x": 0.0, "y": 0.0, "heading_deg": 90.0},
                "goals": [{"x": 0.0, "y": 40.0, "heading_deg": 90.0}, {"x": 40.0, "y": 0.0, "heading_deg": 0.0}],
                "preset": "baggage-2cart",
            },
            second,
        ],
    }


# --- random scenarios -----------------------------------------------------------------------------


def test_the_same_seed_gives_the_same_scenario_bit_for_bit():
    first = random_scenario(7, 0.15, seed=42)
    again = random_scenario(7, 0.15, seed=42)
    assert first == again
    assert first.starts.tobytes() == again.starts.tobytes()
    assert first.goals.tobytes() == again.goals.tobytes()
    assert first.lengths_padded().tobytes() == again.lengths_padded().tobytes()


def test_a_different_seed_gives_a_different_scenario():
    first = random_scenario(7, 0.15, seed=42)
    other = random_scenario(7, 0.15, seed=43)
    assert first != other
    assert not np.array_equal(first.starts, other.starts)


@pytest.mark.parametrize("seed", range(5))
def test_dense_torus_starts_and_every_goal_set_keep_footprints_apart_by_minimum_image(seed):
    scenario = random_scenario(10, 0.25, world="torus", seed=seed)
    assert scenario.world.is_torus and scenario.n_havs == 10 and scenario.n_goals == 2
    assert_footprints_apart(scenario, scenario.starts[:, :2])
    for k in range(scenario.n_goals):
        assert_footprints_apart(scenario, scenario.goals[:, k, :2])


def test_poses_are_drawn_in_the_square_with_headings_in_minus_pi_to_pi():
    for world in ("torus", "plane"):
        scenario = random_scenario(20, 0.2, world=world, seed=1, n_goals=3)
        poses = np.concatenate([scenario.starts[:, None, :], scenario.goals], axis=1).reshape(-1, 3)
        assert np.all((poses[:, :2] >= 0) & (poses[:, :2] < scenario.world.size))
        assert np.all((poses[:, 2] >= -math.pi) & (poses[:, 2] < math.pi))
        assert scenario.n_goals == 3


def test_plane_scenarios_keep_footprints_apart_by_plain_distance():
    scenario = random_scenario(10, 0.25, world="plane", seed=3)
    assert scenario.world == World("plane", size=scenario.world.size)
    assert_footprints_apart(scenario, scenario.starts[:, :2])
    for k in range(scenario.n_goals):
        assert_footprints_apart(scenario, scenario.goals[:, k, :2])


def test_the_torus_edge_squared_is_the_total_footprint_area_over_the_density():
    assert torus_size([1.0, 2.0], 0.5) == pytest.approx(math.sqrt(5 * math.pi / 0.5))
    scenario = random_scenario(5, 0.1, seed=9)
    area = np.sum(np.pi * scenario.radii**2)
    assert scenario.world.size**2 == pytest.approx(area / 0.1, rel=1e-12)


def test_an_impossible_density_raises_a_clear_error_instead_of_looping():
    with pytest.raises(PlacementError, match=r"cannot place 30 HAVs at density 0.95: no non-overlapping starts for 30 "
                                             r"footprints .*lower the density"):
        random_scenario(30, 0.95, seed=0, max_tries=200, max_restarts=2)


@pytest.mark.parametrize(
    ("arguments", "message"),
    [
        ({"density": 1.5}, r"density must be in \(0, 1\); got 1.5"),
        ({"density": 0.0}, r"density must be in \(0, 1\); got 0.0"),
        ({"n_havs": 0}, r"n_havs must be an integer ≥ 1; got 0"),
        ({"n_havs": 2.5}, r"n_havs must be an integer ≥ 1; got 2.5"),
        ({"world": "sphere"}, r"world must be 'plane' or 'torus'; got 'sphere'"),
        ({"n_goals": 0}, r"n_goals must be an integer ≥ 1; got 0"),
        ({"seed": -1}, r"seed must be an integer in \[0, 2\*\*63 − 1\]; got -1"),
    ],
)
def test_bad_arguments_to_random_scenario_name_the_argument(arguments, message):
    with pytest.raises(ValueError, match=message):
        random_scenario(**{"n_havs": 3, "density": 0.1, **arguments})


# --- the distributions of paper 5.1 ------------------------------------------------------------------


def test_trailer_counts_follow_the_rounded_rayleigh_restricted_to_one_to_ten(geometries):
    counts = np.array([g.n_trailers for g in geometries])
    assert counts.min() >= 1 and counts.max() <= MAX_TRAILERS
    k = np.arange(1, MAX_TRAILERS + 1)
    rayleigh = stats.rayleigh(scale=3.0)
    probability = rayleigh.cdf(k + 0.5) - rayleigh.cdf(k - 0.5)
    probability /= probability.sum()
    observed = np.bincount(counts, minlength=MAX_TRAILERS + 1)[1:]
    assert stats.chisquare(observed, probability * len(counts)).pvalue > P_MIN


def test_truck_wheelbases_follow_the_gaussian_mixture_truncated_to_2_to_12_m(geometries):
    truck = np.array([g.lengths[0] for g in geometries])
    assert np.all((truck >= 2.0) & (truck < 12.0))

    def mixture_cdf(x):
        return 0.5 * stats.norm.cdf(x, 4.0, 0.6) + 0.5 * stats.norm.cdf(x, 10.7, 1.2)

    def truncated_cdf(x):
        return (mixture_cdf(x) - mixture_cdf(2.0)) / (mixture_cdf(12.0) - mixture_cdf(2.0))

    assert stats.kstest(truck, truncated_cdf).pvalue > P_MIN


def test_trailer_wheelbases_are_uniform_between_2_and_12_m(geometries):
    trailers = np.concatenate([g.lengths[1:] for g in geometries])
    assert np.all((trailers >= 2.0) & (trailers < 12.0))
    assert stats.kstest(trailers, stats.uniform(loc=2.0, scale=10.0).cdf).pvalue > P_MIN


# --- validation when built ------------------------------------------------------------------------


def test_padded_lengths_and_the_trailer_mask_mark_the_real_joints():
    scenario = read_scenario(CROSSING)
    padded = scenario.lengths_padded(fill=1.0)
    mask = scenario.trailer_mask()
    assert padded.shape == (2, MAX_TRAILERS + 1) and mask.shape == (2, MAX_TRAILERS)
    assert scenario.max_trailers == 8
    np.testing.assert_array_equal(padded[0, :5], [1.8, 1.3, 2.4, 1.3, 2.4])
    np.testing.assert_array_equal(padded[0, 5:], 1.0)
    np.testing.assert_array_equal(mask.sum(axis=1), [4, 8])
    assert scenario.lengths_padded(n_trailers=scenario.max_trailers).shape == (2, 9)
    with pytest.raises(ValueError, match="n_trailers must be an integer ≥ the scenario's max_trailers = 8"):
        scenario.trailer_mask(n_trailers=4)


def hav(start, goals=((50.0, 50.0, 0.0),), lengths=(3.0, 2.0, 5.0), name=""):
    return HAVTask(HAVGeometry(lengths), start, goals, name=name)


def test_a_nan_pose_names_the_hav_and_the_field():
    havs = [hav((0, 0, 0), ((0, 100, 0),)), hav((30, 0, 0), ((30, 100, 0),)), hav((60, math.nan, 0))]
    with pytest.raises(ValueError, match=re.escape("havs[2].start[1] is NaN")):
        Scenario(World(), havs)


def test_overlapping_starts_name_both_havs_and_the_distance_against_the_minimum():
    havs = [hav((0, 0, 0), ((0, 100, 0),), name="a"), hav((10, 0, 0), ((50, 100, 0),), name="b")]
    message = r"havs\[0\] \('a'\) and havs\[1\] \('b'\) overlap at their starts: .*10\.000 m apart.*14\.000 m"
    with pytest.raises(ValueError, match=message):
        Scenario(World(), havs)


def test_starts_that_overlap_only_across_the_torus_seam_are_refused():
    havs = [hav((1, 50, 0), ((50, 10, 0),)), hav((99, 50, 0), ((50, 90, 0),))]
    Scenario(World("plane", size=100.0), havs)
    with pytest.raises(ValueError, match=r"overlap at their starts: rear axles 2\.000 m apart"):
        Scenario(World("torus", size=100.0), havs)


def test_overlapping_goals_of_the_same_index_are_refused_and_of_different_indices_are_not():
    first = hav((0, 0, 0), ((50, 0, 0), (0, 50, 0)))
    second = hav((0, 50, 0), ((0, 0, 0), (50, 0, 0)))
    Scenario(World(), [first, second])  # goals[0] of one is the start of the other: allowed
    clash = hav((0, 50, 0), ((0, 0, 0), (1, 50, 0)))
    with pytest.raises(ValueError, match=r"overlap at goals\[1\]"):
        Scenario(World(), [first, clash])


def test_a_scenario_needs_havs_with_the_same_number_of_goals():
    with pytest.raises(ValueError, match="needs at least one HAV"):
        Scenario(World(), [])
    with pytest.raises(ValueError, match=r"havs\[1\] has 2 goals but havs\[0\] has 1"):
        Scenario(World(), [hav((0, 0, 0)), hav((50, 0, 0), ((0, 50, 0), (0, 90, 0)))])
    with pytest.raises(ValueError, match=r"havs\[0\]\.goals is empty"):
        Scenario(World(), [hav((0, 0, 0), ())])


# --- files ----------------------------------------------------------------------------------------


def test_a_random_scenario_survives_a_file_round_trip(tmp_path):
    scenario = random_scenario(6, 0.2, world="torus", seed=5)
    path = tmp_path / "random.json"
    write_scenario(scenario, path)
    loaded = read_scenario(path)
    assert (loaded.name, loaded.seed, loaded.world) == (scenario.name, scenario.seed, scenario.world)
    assert [h.geometry for h in loaded.havs] == [h.geometry for h in scenario.havs]
    np.testing.assert_array_equal(loaded.starts[:, :2], scenario.starts[:, :2])
    np.testing.assert_array_equal(loaded.goals[..., :2], scenario.goals[..., :2])
    # Headings pass through degrees: equal to a few ulp, not always bit for bit.
    np.testing.assert_allclose(loaded.starts[:, 2], scenario.starts[:, 2], rtol=0, atol=1e-14)
    np.testing.assert_allclose(loaded.goals[..., 2], scenario.goals[..., 2], rtol=0, atol=1e-14)


def test_files_hold_headings_in_degrees_and_scenarios_hold_radians(tmp_path):
    path = tmp_path / "two.json"
    path.write_text(json.dumps(two_hav_dict()))
    scenario = read_scenario(path)
    assert scenario.havs[0].start == (0.0, 0.0, math.pi / 2)
    assert scenario.havs[0].preset == "baggage-2cart" and scenario.havs[1].preset is None
    assert scenario_from_dict(scenario_to_dict(scenario)) == scenario
    assert scenario_to_dict(scenario)["havs"][0]["start"]["heading_deg"] == 90.0


def test_the_example_crossing_scenario_has_two_havs_whose_first_legs_cross():
    scenario = read_scenario(CROSSING)
    assert scenario.name == "crossing-two" and not scenario.world.is_torus
    assert [h.preset for h in scenario.havs] == ["baggage-2cart", "baggage-4cart"]
    legs = [np.array([h.start[:2], h.goals[0][:2]]) for h in scenario.havs]
    assert chains_intersect(legs[0], legs[1])


def test_a_preset_without_lengths_is_resolved_by_the_given_resolver(tmp_path):
    data = two_hav_dict(lengths=None, preset="baggage-2cart")
    path = tmp_path / "preset.json"
    path.write_text(json.dumps(data))
    scenario = read_scenario(path, resolve_preset={"baggage-2cart": (1.8, 1.3, 2.4, 1.3, 2.4)}.__getitem__)
    assert scenario.havs[1].geometry.lengths == (1.8, 1.3, 2.4, 1.3, 2.4)
    with pytest.raises(ValueError, match=r"preset\.json: havs\[1\]: gives preset 'baggage-2cart' but no 'lengths'"):
        read_scenario(path)
    with pytest.raises(ValueError, match=r"havs\[1\]\.preset 'baggage-2cart' could not be resolved"):
        read_scenario(path, resolve_preset={}.__getitem__)


def nan_in_start_y(text: str) -> str:
    return text.replace('"y": 40.0, "heading_deg": -90.0', '"y": NaN, "heading_deg": -90.0', 1)


BAD_FILES = {
    "unknown hav key": (two_hav_dict(lenghts=[3.0, 2.0]), r"havs\[1\]: unknown key 'lenghts'; allowed: \["),
    "unknown top key": ({**two_hav_dict(), "wrold": {}}, r"scenario: unknown key 'wrold'"),
    "unknown pose key": (
        two_hav_dict(start={"x": 0, "y": 40, "heading": 0}),
        r"havs\[1\]\.start: unknown key 'heading'",
    ),
    "missing start": (two_hav_dict(start=None), r"havs\[1\]: missing required key 'start'"),
    "missing lengths": (two_hav_dict(lengths=None), r"havs\[1\]: missing required key 'lengths'"),
    "missing heading": (
        two_hav_dict(start={"x": 0, "y": 40}),
        r"havs\[1\]\.start: missing required key 'heading_deg'",
    ),
    "missing world": ({"havs": two_hav_dict()["havs"]}, r"scenario: missing required key 'world'"),
    "zero length": (two_hav_dict(lengths=[3.0, 0.0]),
                    r"havs\[1\]\.lengths: .*lengths\[1\] must be a length in \[0.01, 50\] m"),
    "negative length": (two_hav_dict(lengths=[-3.0, 2.0]), r"havs\[1\]\.lengths: .*lengths\[0\] must be"),
    "no trailer": (two_hav_dict(lengths=[3.0]), r"havs\[1\]\.lengths: .*at least one trailer"),
    "eleven trailers": (two_hav_dict(lengths=[3.0] + [1.0] * 11), r"havs\[1\]\.lengths: .*11 trailers"),
    "string length": (two_hav_dict(lengths=[3.0, "2"]), r"havs\[1\]\.lengths\[1\] must be a number"),
    "NaN literal": (nan_in_start_y, r"havs\[1\]\.start\.y is the JSON literal NaN"),
    "NaN in a length": (
        lambda text: text.replace("5.0]", "Infinity]", 1),
        r"havs\[0\]\.lengths\[2\] is the JSON literal Infinity",
    ),
    "overlapping starts": (
        two_hav_dict(start={"x": 5, "y": 0, "heading_deg": 0}),
        r"havs\[0\] \('a'\) and havs\[1\] \('b'\) overlap at their starts",
    ),
    "overlapping goals": (
        two_hav_dict(goals=[{"x": 1, "y": 40, "heading_deg": 0}, {"x": 0, "y": 40, "heading_deg": 90}]),
        r"overlap at goals\[0\]",
    ),
    "no goals": (two_hav_dict(goals=[]), r"havs\[1\]\.goals must be a non-empty list"),
    "fewer goals": (two_hav_dict(goals=[{"x": 40, "y": 0, "heading_deg": 0}]), r"havs\[1\] has 1 goals"),
    "bad world": (
        {**two_hav_dict(), "world": {"kind": "sphere", "size": None}},
        r"world\.kind must be 'plane' or 'torus'; got 'sphere'",
    ),
    "torus without size": (
        {**two_hav_dict(), "world": {"kind": "torus", "size": None}},
        r"world: World\.size is required",
    ),
    "not JSON": (lambda text: text[:-3], r"invalid JSON at line 1"),
}


@pytest.mark.parametrize("case", BAD_FILES, ids=list(BAD_FILES))
def test_every_bad_file_gives_a_one_line_value_error_with_the_path_and_the_field(tmp_path, case):
    content, message = BAD_FILES[case]
    text = content(json.dumps(two_hav_dict())) if callable(content) else json.dumps(content)
    path = tmp_path / "bad.json"
    path.write_text(text)
    with pytest.raises(ValueError, match=re.escape(str(path)) + ": .*" + message) as error:
        read_scenario(path)
    assert "\n" not in str(error.value)


def test_a_missing_file_is_a_value_error_naming_the_path(tmp_path):
    with pytest.raises(ValueError, match=r"missing\.json: cannot read scenario file"):
        read_scenario(tmp_path / "missing.json")
