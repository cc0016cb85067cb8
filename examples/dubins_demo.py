"""A figure to show that the Dubins planner and the path follower work (paper 4.1).

Left: the six Dubins words between one start and goal pose (shortest one in bold). Right: a truck
(l0 = 3 m, exact bicycle kinematics, v = 4 m/s, Δt = 0.05 s) that starts 0.5 m left of its planned path
and follows it with pure pursuit + Stanley, eq. 9-11, with the paper's heading reference and with the
chord reference; below, the signed cross-track error e_P over time.

    .venv/bin/python examples/dubins_demo.py [output.png]      (default docs/figures/dubins_words.png)
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from pj_core.dubins import WORDS, plan, plan_all  # noqa: E402
from pj_core.kinematics import truck_arc
from pj_core.params import GoalParams, GridParams  # noqa: E402
from pj_core.path_follow import PathFollower  # noqa: E402
from pj_core.vehicle import HAVGeometry  # noqa: E402

DEFAULT_OUTPUT = Path(__file__).resolve().parents[1] / "docs" / "figures" / "dubins_words.png"


def draw_pose(ax, pose, color, label=None) -> None:
    x, y, heading = pose
    ax.arrow(x, y, 2.0 * math.cos(heading), 2.0 * math.sin(heading), width=0.25, color=color,
             length_includes_head=True, label=label)


def truck_step(pose, speed, steering, l0, dt):
    """One exact bicycle step (eq. 1, v and φ held): the rear axle's arc, `pj_core.kinematics.truck_arc`."""
    x, y, heading = pose
    position, heading = truck_arc((x, y), heading, math.tan(steering) / l0, speed * dt)
    return (float(position[0]), float(position[1]), float(heading))


def follow(path, pose, l0, heading_reference, dt=0.05):
    """Drive `path` at v_max until its end; returns the driven (K, 3) poses and the (K,) e_P trace."""
    grid = GridParams()
    tracker = PathFollower(path, l0, GoalParams(heading_reference=heading_reference), grid.v_max, grid.phi_max)
    poses, errors = [pose], []
    for _ in range(int(2 * path.length / (grid.v_max * dt)) + 200):
        result = tracker.update(pose[:2], pose[2])
        errors.append(result.cross_track_error)
        if result.remaining == 0.0:
            break
        pose = truck_step(pose, grid.v_max, result.steering, l0, dt)
        poses.append(pose)
    return np.array(poses), np.array(errors)


def main(output: Path = DEFAULT_OUTPUT) -> Path:
    fig = plt.figure(figsize=(16, 8), layout="constrained")
    grid = fig.add_gridspec(2, 4, width_ratios=(1, 1, 1, 1.5))

    start, goal, radius = (0.0, 0.0, 0.4), (12.0, 8.0, -2.5), 5.0
    paths = plan_all(start, goal, radius)
    best = plan(start, goal, radius).word
    for k, word in enumerate(WORDS):
        ax = fig.add_subplot(grid[k // 3, k % 3])
        path = paths[word]
        samples = path.sample(0.05)
        ax.plot(samples[:, 0], samples[:, 1], color="tab:blue", linewidth=3 if word == best else 1.5)
        for pose in path.segment_starts[1:3]:
            ax.plot(pose[0], pose[1], "o", color="tab:blue", markersize=4)
        draw_pose(ax, start, "tab:green")
        draw_pose(ax, goal, "tab:red")
        title = f"{word}: {path.length:.1f} m" + (" (shortest)" if word == best else "")
        ax.set_title(title, fontweight="bold" if word == best else "normal")
        ax.set_aspect("equal")
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
        ax.grid(alpha=0.3)

    geometry = HAVGeometry((3.0, 4.0, 5.0))
    nominal = (0.0, 0.0, 0.3)
    target = (-15.0, 20.0, -math.pi / 2)
    path = plan(nominal, target, geometry.min_turning_radius)
    off = (nominal[0] - 0.5 * math.sin(nominal[2]), nominal[1] + 0.5 * math.cos(nominal[2]), nominal[2])
    ax_path = fig.add_subplot(grid[0, 3])
    ax_error = fig.add_subplot(grid[1, 3])
    samples = path.sample(0.05)
    ax_path.plot(samples[:, 0], samples[:, 1], color="0.6", linewidth=4, label=f"planned {path.word}")
    for reference, color in (("lookahead", "tab:orange"), ("chord", "tab:purple")):
        poses, errors = follow(path, off, geometry.truck_wheelbase, reference)
        name = {"lookahead": "paper e_H = Θ_P − Θ0", "chord": "chord e_H = Θ(s_C + l_C/2) − Θ0"}[reference]
        ax_path.plot(poses[:, 0], poses[:, 1], color=color, linewidth=1.2, label=name)
        ax_error.plot(0.05 * np.arange(len(errors)), errors, color=color, label=name)
    draw_pose(ax_path, nominal, "tab:green")
    draw_pose(ax_path, target, "tab:red")
    ax_path.set_title(f"l0 = 3 m truck, R_min = {geometry.min_turning_radius:.2f} m, starts 0.5 m left")
    ax_path.set_aspect("equal")
    ax_path.set_xlabel("x [m]")
    ax_path.set_ylabel("y [m]")
    ax_path.grid(alpha=0.3)
    ax_path.legend(loc="center left", fontsize=8)
    ax_error.axhline(GoalParams().replan_deviation, color="tab:red", linestyle="--", label="±e_P^max (replan)")
    ax_error.axhline(-GoalParams().replan_deviation, color="tab:red", linestyle="--")
    ax_error.axhline(0.0, color="0.5", linewidth=0.8)
    ax_error.set_xlabel("time [s]")
    ax_error.set_ylabel("cross-track error e_P [m] (> 0: left of the path)")
    ax_error.grid(alpha=0.3)
    ax_error.legend(fontsize=8)

    output.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(output, dpi=110)
    plt.close(fig)
    return output


if __name__ == "__main__":
    print(main(Path(sys.argv[1]) if len(sys.argv) > 1 else DEFAULT_OUTPUT))
