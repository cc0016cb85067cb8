"""The recording in Rerun's real web viewer: served on loopback, screenshot in headless Chromium, views not empty.

Runs tools/viewer_check.py where Chromium is installed (Debian: `apt-get install -y chromium`) and skips
with a message otherwise. A view counts as drawn when its region of the screenshot varies (grey-level std)
and holds pixels in the simulator's colour (the vehicles, footprints and signal lines), not only a frame or
a plot grid.
"""

from __future__ import annotations

import importlib.util
from pathlib import Path

import pytest

from pj_app import recording as rl
from pj_app import scenarios
from pj_core.params import load_preset
from pj_core.run import RunParams
from pj_core.twin import Twin

ROOT = Path(__file__).parents[1]

REGIONS = {
    "scene": (0.03, 0.10, 0.57, 0.46),
    "follow": (0.62, 0.10, 0.97, 0.46),
    "plots": (0.02, 0.56, 0.78, 0.92),
}
"""Where the default blueprint puts its views in a 1600 x 1000 window (fractions x0, y0, x1, y1): the scene
tabs (top left), the follow view (top right), the HAV's plots (bottom left); panels collapsed."""


def viewer_check():
    spec = importlib.util.spec_from_file_location("viewer_check", ROOT / "tools" / "viewer_check.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="module")
def tools():
    module = viewer_check()
    if module.find_chromium() is None:
        pytest.skip("no Chromium to open the web viewer in (apt-get install -y chromium)")
    if module.find_rerun() is None:
        pytest.skip("no rerun CLI to serve the recording")
    pytest.importorskip("PIL", reason="Pillow reads the screenshots")
    return module


def test_the_default_layout_shows_vehicles_the_follow_view_and_the_signals(tools, tmp_path):
    scenario = scenarios.find("three-havs")
    params = load_preset("baggage-tractor")
    result = Twin(scenario, params, RunParams(max_steps=300)).run(context_hav=0)
    rrd = rl.write_twin_recording(tmp_path / "twin.rrd", scenario, result, follow=0)
    twin_colour = rl.SIM_COLOURS["twin"]
    colours = [twin_colour, rl._shade(twin_colour, 0.45)]

    def drawn(png):
        return all(passed for passed, _ in tools.check(png, list(REGIONS.values()), colours=colours))

    png = tools.capture(rrd, tmp_path / "viewer.png", 1600, 1000, min_wait=10.0, timeout=300.0, ready=drawn)
    results = tools.check(png, list(REGIONS.values()), colours=colours)
    for (passed, line), name in zip(results, REGIONS, strict=True):
        assert passed, f"{name} view looks empty: {line} (screenshot {tmp_path / 'viewer.png'})"


def test_stopping_the_viewer_server_stops_its_whole_process_group():
    # `rerun` on PATH is a Python launcher whose child is the server: stopping the launcher alone left servers
    # running (four of them, at a core's worth of CPU, after one day of screenshots). A shell with a child stands in.
    import os
    import subprocess

    launcher = subprocess.Popen(["sh", "-c", "sleep 60 & wait"], start_new_session=True)
    viewer_check().stop_group(launcher, wait=5.0)
    assert launcher.returncode is not None
    with pytest.raises(ProcessLookupError):
        os.killpg(launcher.pid, 0)  # nobody left in the group
