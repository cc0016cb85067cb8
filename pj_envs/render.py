"""What `render()` draws: a top view of the twins (numpy only), MuJoCo's own renderer for the physics scene.

    TopView      (height, width, 3) uint8: white ground, each HAV's axle chain (truck thick, trailers thin) in
                 its colour, its current goal as a cross; the frame holds every start and goal with a margin of
                 the largest footprint radius, x to the right, y up
    PhysicsView  mujoco.Renderer on the scene's camera "overview" (offscreen GL: MUJOCO_GL=egl or osmesa, set
                 before mujoco is imported; on Debian `apt-get install libosmesa6`)
    EpisodeView  the one an environment's current episode needs, rebuilt when the episode changes
"""

from __future__ import annotations

import numpy as np

from pj_core.controller import Observation
from pj_core.scenario import Scenario
from pj_core.vehicle import axle_positions

COLOURS = np.array([[31, 119, 180], [255, 127, 14], [44, 160, 44], [214, 39, 40], [148, 103, 189],
                    [140, 86, 75], [227, 119, 194], [127, 127, 127], [188, 189, 34], [23, 190, 207]], dtype=np.uint8)
"""One colour per HAV, in turn (RGB)."""


class TopView:
    """A raster top view of a scenario's fleet (`draw`), `width` × `height` pixels."""

    def __init__(self, scenario: Scenario, width: int = 480, height: int = 480):
        self.scenario, self.width, self.height = scenario, width, height
        points = np.concatenate([scenario.starts[:, :2], scenario.goals[:, :, :2].reshape(-1, 2)])
        margin = float(scenario.radii.max())
        low, high = points.min(axis=0) - margin, points.max(axis=0) + margin
        self.scale = min((width - 1) / (high[0] - low[0]), (height - 1) / (high[1] - low[1]))  # [px/m]
        centre = (low + high) / 2
        self.origin = centre - np.array([width - 1, height - 1]) / (2 * self.scale)
        self.lengths = [np.asarray(hav.geometry.lengths) for hav in scenario.havs]

    def _pixels(self, xy: np.ndarray) -> np.ndarray:
        """(…, 2) world [m] -> (…, 2) pixel (column, row), row 0 at the top."""
        p = (np.asarray(xy) - self.origin) * self.scale
        return np.stack([p[..., 0], self.height - 1 - p[..., 1]], axis=-1)

    def _line(self, image: np.ndarray, a: np.ndarray, b: np.ndarray, colour, half_width: int) -> None:
        n = int(np.ceil(np.hypot(*(b - a)))) + 1
        t = np.linspace(0.0, 1.0, n)[:, None]
        points = np.rint(a + t * (b - a)).astype(int)
        offsets = np.arange(-half_width, half_width + 1)
        cols = (points[:, 0, None, None] + offsets[None, :, None]).reshape(-1)
        rows = (points[:, 1, None, None] + offsets[None, None, :]).reshape(-1)
        inside = (cols >= 0) & (cols < self.width) & (rows >= 0) & (rows < self.height)
        image[rows[inside], cols[inside]] = colour

    def draw(self, observation: Observation) -> np.ndarray:
        image = np.full((self.height, self.width, 3), 255, dtype=np.uint8)
        world = self.scenario.world
        for i, lengths in enumerate(self.lengths):
            colour = COLOURS[i % len(COLOURS)]
            goal = self._pixels(observation.goals[i, :2])
            for d in (np.array([4.0, 4.0]), np.array([4.0, -4.0])):
                self._line(image, goal - d, goal + d, colour, 0)
            rear = world.wrap(observation.rear_axle[i])
            axles = self._pixels(axle_positions(rear, observation.headings[i, : len(lengths)], lengths))
            for j in range(len(axles) - 1):
                self._line(image, axles[j], axles[j + 1], colour, 2 if j == 0 else 1)
        return image


class PhysicsView:
    """Renders a physics scene's MjData through mujoco.Renderer (kept open until `close`)."""

    def __init__(self, scene, width: int = 480, height: int = 480):
        import mujoco

        self.scene = scene
        self.camera = "overview" if mujoco.mj_name2id(scene.model, mujoco.mjtObj.mjOBJ_CAMERA, "overview") >= 0 else -1
        self.renderer = mujoco.Renderer(scene.model, height, width)

    def draw(self) -> np.ndarray:
        self.renderer.update_scene(self.scene.data, camera=self.camera)
        return self.renderer.render().copy()

    def close(self) -> None:
        self.renderer.close()


class EpisodeView:
    """The frames of an environment's current episode (`pj_envs.train.Episodes`): a `PhysicsView` of its physics
    scene or a `TopView` of its scenario, rebuilt when an episode brings another scene or scenario."""

    def __init__(self, width: int = 480, height: int = 480):
        self.width, self.height = width, height
        self.view: TopView | PhysicsView | None = None

    def draw(self, episodes, observation: Observation) -> np.ndarray:
        if episodes.simulator_name == "physics":
            if not (isinstance(self.view, PhysicsView) and self.view.scene is episodes.simulator):
                self.close()
                self.view = PhysicsView(episodes.simulator, self.width, self.height)
            return self.view.draw()
        if not (isinstance(self.view, TopView) and self.view.scenario is episodes.scenario):
            self.view = TopView(episodes.scenario, self.width, self.height)
        return self.view.draw(observation)

    def close(self) -> None:
        if isinstance(self.view, PhysicsView):
            self.view.close()
        self.view = None
