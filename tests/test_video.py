"""`pj compare --video`: a physics run filmed with MuJoCo's offscreen renderer (pj_app/video.py).

The film is made in a child process (MuJoCo picks its GL backend when it is imported, and this process has
imported it already without one); without OSMesa or a display the film test is skipped with the reason.
"""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pandas as pd
import pytest

from pj_app import video


def test_video_params_refuse_bad_values_naming_the_field():
    with pytest.raises(ValueError, match="VideoParams.fps"):
        video.VideoParams(fps=0.0)
    with pytest.raises(ValueError, match="VideoParams.tile_width"):
        video.VideoParams(tile_width=641)
    with pytest.raises(ValueError, match="whole number of control steps"):
        video.VideoParams(fps=3.0).every(0.05)
    assert video.VideoParams(fps=10.0, speed=2.0).every(0.05) == 4


def test_the_cameras_are_the_fleet_camera_and_each_chosen_vehicles_tracking_camera():
    names = ["tug-a", "tug-b", "tug-c"]
    assert video.camera_names("all", names) == ["fleet", "v0/track", "v1/track", "v2/track"]
    assert video.camera_names("overview, 2, tug-a", names) == ["overview", "v2/track", "v0/track"]
    with pytest.raises(ValueError, match="--video-cameras .* got 'tug-z'"):
        video.camera_names("tug-z", names)


def test_the_mosaic_is_as_square_as_it_gets():
    assert [video.grid(n) for n in (1, 2, 4, 5, 11)] == [(1, 1), (2, 1), (2, 2), (3, 2), (4, 3)]


FILM = """
import sys
from pj_app.video import use_offscreen_gl
use_offscreen_gl()  # the plain run imports mujoco: choose its GL backend first
from pj_app.cli import main
out, film = sys.argv[1], sys.argv[2]
common = ["compare", "--scenario", "three-havs", "--simulators", "twin,physics", "--max-steps", "30",
          "--no-recording", "--no-progress"]
status = main(common + ["--out", out + "/plain"])
if status == 0:
    status = main(common + ["--out", out + "/filmed", "--video", film, "--video-tile", "96x64",
                            "--video-cameras", "fleet,tug-b", "--video-fps", "20"])
sys.exit(status)
"""


def test_a_filmed_physics_run_is_the_same_run_and_its_video_shows_it(tmp_path):
    imageio_ffmpeg = pytest.importorskip("imageio_ffmpeg")
    film = tmp_path / "physics.mp4"
    done = subprocess.run([sys.executable, "-c", FILM, str(tmp_path), str(film)], capture_output=True, text=True,
                          timeout=600)
    if done.returncode == 2 and "cannot render offscreen" in done.stderr:
        pytest.skip(done.stderr.strip().splitlines()[-1])
    assert done.returncode == 0, done.stderr
    plain = pd.read_parquet(tmp_path / "plain" / "physics_trace.parquet")
    filmed = pd.read_parquet(tmp_path / "filmed" / "physics_trace.parquet")
    pd.testing.assert_frame_equal(plain, filmed, check_exact=True)  # rendering changed nothing in the physics

    reader = imageio_ffmpeg.read_frames(str(film))
    meta = next(reader)
    frames = [np.frombuffer(f, dtype=np.uint8).reshape(meta["size"][1], meta["size"][0], 3) for f in reader]
    assert meta["size"] == (2 * 96, 64)  # two tiles side by side: the fleet camera and tug-b's
    assert len(frames) == 30 + 1  # one per control step at 20 fps, and the state the run ended in
    first, last = frames[0].astype(int), frames[-1].astype(int)
    assert first.std() > 5  # a picture, not a blank
    assert np.abs(last - first).mean() > 0.5  # the vehicles moved
