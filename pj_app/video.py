"""A video of a physics run: MuJoCo's offscreen `mujoco.Renderer`, written as H.264 MP4 by imageio-ffmpeg.

    pj compare --scenario three-havs --out out/three-havs --video out/three-havs/physics.mp4

Each frame is a mosaic of tiles, left to right and top to bottom: `fleet` (a free camera that frames
every vehicle in each frame), then the tracking camera `v{i}/track` of every chosen vehicle in HAV order
(it follows the train's centre of mass, `pj_mujoco.model.mjcf.add_tracking_camera`); `overview`, the scene's
fixed camera on the starts and goals, can be chosen too. While filming, the physics run's real-time factor
counts the rendering. The video is taken from the
physics scene while it runs, after each control step's decision and before its physics steps, every
`VideoParams.speed / (fps · Δt)` control steps, plus the state the run ended in. Rendering reads the
state and writes nothing into it: the run is the same with and without a video (tests/test_video.py).

Without a display (Linux, no DISPLAY / WAYLAND_DISPLAY) MuJoCo renders through OSMesa (MUJOCO_GL=osmesa,
Debian's libosmesa6), which must be chosen before mujoco is imported: `use_offscreen_gl` does that.
"""

from __future__ import annotations

import math
import os
import sys
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from pj_core.checks import require

OVERVIEW = "overview"
"""The scene's fixed camera (`pj_mujoco.model.mjcf`): it frames the starts and the goals."""

FLEET = "fleet"
"""A free camera that frames every vehicle in each frame (`PhysicsVideo.aim_at_fleet`): the overview that
follows the fleet, closer than the fixed one when the goals lie far apart."""

FLEET_ELEVATION = -55.0
"""The fleet camera looks down 55° [°], from the scene's −y side (azimuth 90°: image right = world +x)."""

FLEET_MARGIN = 6.0
"""Room around the vehicles in the fleet camera's picture [m]."""


@dataclass(frozen=True)
class VideoParams:
    """How a physics run is filmed.

    fps          [1/s]  frames per second of the video
    speed        [-]    simulated seconds per second of video (1 = real time); speed / (fps·Δt) must be a
                        whole number of control steps
    tile_width   [px]   one camera's picture; the mosaic is a grid of them (even, for H.264's 4:2:0)
    tile_height  [px]
    quality      [-]    imageio-ffmpeg's quality, 0 (smallest file) .. 10 (best)
    """

    fps: float = 10.0
    speed: float = 1.0
    tile_width: int = 640
    tile_height: int = 480
    quality: float = 7.0

    def __post_init__(self) -> None:
        owner = "VideoParams"
        require(math.isfinite(self.fps) and 0 < self.fps <= 60, owner, "fps", self.fps, "in (0, 60] frames/s")
        require(math.isfinite(self.speed) and 0 < self.speed <= 100, owner, "speed", self.speed,
                "in (0, 100] simulated seconds per video second")
        for name in ("tile_width", "tile_height"):
            value = getattr(self, name)
            require(isinstance(value, int) and 16 <= value <= 1920 and value % 2 == 0, owner, name, value,
                    "an even number of pixels in [16, 1920]")
        require(0 <= self.quality <= 10, owner, "quality", self.quality, "in [0, 10]")

    def every(self, dt: float) -> int:
        """Control steps between two frames; ValueError unless speed / (fps·Δt) is a whole number."""
        steps = self.speed / (self.fps * dt)
        if abs(steps - round(steps)) > 1e-9 or round(steps) < 1:
            raise ValueError(f"VideoParams: speed / (fps · Δt) = {self.speed:g} / ({self.fps:g} · {dt:g} s) = "
                             f"{steps:g} must be a whole number of control steps (≥ 1); e.g. fps {1 / dt:g}, "
                             f"{1 / (2 * dt):g} or {1 / (4 * dt):g} at speed 1")
        return round(steps)


def has_display() -> bool:
    return sys.platform != "linux" or bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


def use_offscreen_gl() -> None:
    """Choose OSMesa for MuJoCo's renderer where there is no display (before mujoco is imported)."""
    if not has_display() and "mujoco" not in sys.modules:
        os.environ.setdefault("MUJOCO_GL", "osmesa")


def check_offscreen() -> None:
    """Render one tiny frame, or fail with one line saying what is missing (before any run starts)."""
    import mujoco

    try:
        model = mujoco.MjModel.from_xml_string("<mujoco><worldbody><geom size='1'/></worldbody></mujoco>")
        with mujoco.Renderer(model, 16, 16) as renderer:
            renderer.update_scene(mujoco.MjData(model))
            renderer.render()
    except Exception as error:  # any GL failure: one line, not a traceback
        first_line = (str(error).strip().splitlines() or [type(error).__name__])[0]
        raise ValueError(f"--video: cannot render offscreen (MUJOCO_GL={os.environ.get('MUJOCO_GL', '')!r}; on "
                         f"Debian `apt-get install libosmesa6` and MUJOCO_GL=osmesa): {first_line}") from None


def camera_names(selection: str, hav_names: Sequence[str]) -> list[str]:
    """The cameras of `--video-cameras`: "all" (the fleet camera and every vehicle's), or a comma-separated list
    of "fleet", "overview", HAV indices and HAV names; ValueError naming the option for anything else."""
    from pj_mujoco.model.mjcf import VehicleNames

    if selection.strip() == "all":
        return [FLEET] + [VehicleNames(i).camera for i in range(len(hav_names))]
    cameras = []
    for item in (part.strip() for part in selection.split(",")):
        if item in (FLEET, OVERVIEW):
            cameras.append(item)
        elif item.isdigit() and int(item) < len(hav_names):
            cameras.append(VehicleNames(int(item)).camera)
        elif item in hav_names:
            cameras.append(VehicleNames(list(hav_names).index(item)).camera)
        else:
            raise ValueError(f"--video-cameras must be 'all' or a list of fleet, overview, HAV indices "
                             f"0..{len(hav_names) - 1} and HAV names {list(hav_names)}; got {item!r}")
    if not cameras:
        raise ValueError("--video-cameras names no camera")
    return cameras


def grid(n_tiles: int) -> tuple[int, int]:
    """(columns, rows) of the mosaic: as square as it gets, wider than tall."""
    columns = math.ceil(math.sqrt(n_tiles))
    return columns, math.ceil(n_tiles / columns)


class PhysicsVideo:
    """Films one physics scene: `attach(scene)` before it runs, `on_step(k)` after each decision, `close()`.

    path: the .mp4 to write; cameras: camera names of the scene's model (`camera_names`).
    """

    def __init__(self, path: Path, cameras: Sequence[str], params: VideoParams | None = None):
        self.path, self.cameras, self.params = Path(path), list(cameras), params or VideoParams()
        self.frames = 0
        self._scene = self._renderer = self._writer = None

    def attach(self, scene) -> None:
        """Open the renderer on `scene.model` and the writer; ValueError for a camera the model lacks."""
        import imageio_ffmpeg
        import mujoco

        model = scene.model
        missing = [c for c in self.cameras
                   if c != FLEET and mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_CAMERA, c) < 0]
        if missing:
            raise ValueError(f"--video-cameras: the scene has no camera {missing[0]!r}")
        p = self.params
        self.every = p.every(scene.params.dt)
        # The offscreen buffer must hold one tile.
        model.vis.global_.offwidth = max(model.vis.global_.offwidth, p.tile_width)
        model.vis.global_.offheight = max(model.vis.global_.offheight, p.tile_height)
        self._scene = scene
        self._renderer = mujoco.Renderer(model, p.tile_height, p.tile_width)
        self._fleet = mujoco.MjvCamera()
        self._fleet.type = mujoco.mjtCamera.mjCAMERA_FREE
        self._fleet.azimuth, self._fleet.elevation = 90.0, FLEET_ELEVATION
        self.columns, self.rows = grid(len(self.cameras))
        self._mosaic = np.zeros((self.rows * p.tile_height, self.columns * p.tile_width, 3), dtype=np.uint8)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self._writer = imageio_ffmpeg.write_frames(
            str(self.path), (self._mosaic.shape[1], self._mosaic.shape[0]), fps=p.fps, codec="libx264",
            pix_fmt_out="yuv420p", quality=p.quality, macro_block_size=1, output_params=["-loglevel", "error"])
        self._writer.send(None)  # start the ffmpeg process

    def on_step(self, step: int) -> None:
        if step % self.every == 0:
            self.frame()

    def aim_at_fleet(self) -> None:
        """Point the fleet camera at the middle of every vehicle body, from a distance at which the bodies' xy
        box with FLEET_MARGIN around it fits the tile's vertical field of view (and its width the horizontal)."""
        model, data = self._scene.model, self._scene.data
        xy = data.xpos[1:, :2]  # every body but the world: the vehicles
        low, high = xy.min(axis=0) - FLEET_MARGIN, xy.max(axis=0) + FLEET_MARGIN
        aspect = self.params.tile_width / self.params.tile_height
        half = max((high[1] - low[1]) / 2, (high[0] - low[0]) / 2 / aspect)
        self._fleet.lookat[:] = ((low[0] + high[0]) / 2, (low[1] + high[1]) / 2, 0.0)
        self._fleet.distance = half / math.tan(math.radians(model.vis.global_.fovy / 2))

    def render(self) -> np.ndarray:
        """The mosaic of the scene's state now, (rows·h, columns·w, 3) uint8."""
        p = self.params
        for i, camera in enumerate(self.cameras):
            row, column = divmod(i, self.columns)
            if camera == FLEET:
                self.aim_at_fleet()
            self._renderer.update_scene(self._scene.data, camera=self._fleet if camera == FLEET else camera)
            self._mosaic[row * p.tile_height:(row + 1) * p.tile_height,
                         column * p.tile_width:(column + 1) * p.tile_width] = self._renderer.render()
        return self._mosaic

    def frame(self) -> None:
        self._writer.send(np.ascontiguousarray(self.render()).tobytes())
        self.frames += 1

    def close(self) -> None:
        """The last state as the last frame, then finish the file."""
        if self._writer is None:
            return
        try:
            self.frame()
        finally:
            self._writer.close()
            self._renderer.close()
            self._writer = None
