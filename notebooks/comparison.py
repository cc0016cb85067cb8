# ---
# jupyter:
#   jupytext:
#     formats: py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
#   kernelspec:
#     display_name: Python 3
#     language: python
#     name: python3
# ---

# %% [markdown]
# # Physics vs. kinematics: one scenario in the twin and in MuJoCo
#
# Explores a comparison folder written by `pj compare --scenario three-havs --out DIR`
# (pj_mujoco/harness/compare.py). Set `PJ_COMPARISON_DIR` to the folder; the default is `out/three-havs`.
# Both runs use the same controller and parameters; the twin moves exactly as commanded, the physics
# scene ramps the commands through its actuator limits and lets MuJoCo drive the train.

# %%
# %matplotlib inline
import json
import os
from pathlib import Path

import numpy as np
import pandas as pd
from IPython.display import display
from matplotlib.figure import Figure

from pj_core import divergence
from pj_mujoco.model.vehicle_spec import preset

COMPARISON_DIR = Path(os.environ.get("PJ_COMPARISON_DIR", "out/three-havs"))
pairs = pd.read_parquet(COMPARISON_DIR / "summary.parquet")  # one row per HAV and simulator pair
summary = pairs[pairs["pair"] == "twin_physics"].reset_index(drop=True)  # this notebook: ideal twin vs physics
twin = pd.read_parquet(COMPARISON_DIR / "twin_trace.parquet")
physics = pd.read_parquet(COMPARISON_DIR / "physics_trace.parquet")
run = json.loads((COMPARISON_DIR / "run.json").read_text())
dt = run["twin"]["dt"]
HAVS = list(summary["hav"])
NAMES = dict(zip(summary["hav"], summary["name"], strict=True))
PRESETS = dict(zip(summary["hav"], summary["preset"], strict=True))
print(f"{run['scenario']} comparison: {len(HAVS)} HAVs in {COMPARISON_DIR}; "
      f"twin {run['twin']['outcome']} after {run['twin']['steps']} steps, "
      f"physics {run['run']['physics_outcome']} after {run['physics']['steps']} steps (Δt = {dt} s)")
if run["physics_error"]:
    print(f"physics stopped early: {run['physics_error']}")
{k: run["run"][k] for k in ("acceleration", "steering_rate", "timestep", "physics_real_time_factor")}

# %% [markdown]
# ## Per HAV
#
# Ideal twin against physics. The time-aligned errors compare the positions at equal control steps up to
# the split; Fréchet (at equal arc length) and the directed Hausdorff distance compare the paths regardless
# of when they were driven; the arrival delay is timing alone. `split_step` is the first control step at
# which one run evades and the other does not (−1: never); the `*_before_split_*` columns are measured up to
# it. `summary.parquet` holds the other pairs (actuated twin) too.

# %%
summary.set_index(["hav", "name"]).transpose()

# %% [markdown]
# ## Rear-axle paths
#
# Both runs overlaid, one panel per HAV: the twin dashed, the physics solid; ○ start, □ end. A star marks
# where the runs first take different evasion decisions (on both paths, at that step), a red ✕ each
# physics jackknife or collision event the HAV is part of.

# %%
SAFETY_EVENTS = {"jackknife": "X", "footprint": "X", "chain": "P"}
events = pd.DataFrame(run["physics_events"], columns=["step", "hav", "kind", "other", "goal"])
safety = events[events["kind"].isin(list(SAFETY_EVENTS))]
print(f"{len(events)} physics events besides replans, {len(safety)} of them jackknife or collisions")


def hav_trace(trace: pd.DataFrame, hav: int) -> pd.DataFrame:
    return trace[trace["hav"] == hav].sort_values("step").set_index("step")


def position_at(trace: pd.DataFrame, step: int):
    row = trace.loc[min(step, trace.index.max())]
    return row["x"], row["y"]


fig = Figure(figsize=(5.0 * len(HAVS), 4.6), dpi=110, layout="constrained")
for ax, hav in zip(fig.subplots(1, len(HAVS), squeeze=False)[0], HAVS, strict=True):
    a, b = hav_trace(twin, hav), hav_trace(physics, hav)
    ax.plot(a["x"], a["y"], "--", color="tab:blue", label="twin")
    ax.plot(b["x"], b["y"], "-", color="tab:orange", label="physics")
    for trace, color in ((a, "tab:blue"), (b, "tab:orange")):
        ax.plot(trace["x"].iloc[0], trace["y"].iloc[0], "o", color=color, mfc="none")
        ax.plot(trace["x"].iloc[-1], trace["y"].iloc[-1], "s", color=color, mfc="none")
    split = int(summary.loc[summary["hav"] == hav, "split_step"].iloc[0])
    if split >= 0:
        for trace, color in ((a, "tab:blue"), (b, "tab:orange")):
            ax.plot(*position_at(trace, split), "*", ms=14, color=color, mec="black",
                    label=f"first evasion difference (step {split})" if color == "tab:blue" else None)
    mine = safety[(safety["hav"] == hav) | (safety["other"] == hav)]
    for kind, marker in SAFETY_EVENTS.items():
        steps = mine.loc[mine["kind"] == kind, "step"]
        if len(steps):
            points = np.array([position_at(b, int(step)) for step in steps])
            ax.plot(points[:, 0], points[:, 1], marker, ms=9, color="red", ls="none",
                    label=f"physics {kind} ({len(steps)})")
    ax.set(title=f"HAV {hav} ({NAMES[hav]})", xlabel="x [m]", ylabel="y [m]")
    ax.set_aspect("equal", adjustable="datalim")
    ax.legend(fontsize="small")
display(fig)

# %% [markdown]
# ## Time-aligned position error
#
# ‖p_twin(k) − p_physics(k)‖ at each control step both runs have, with the lag a train trails the twin by
# once at speed (the dotted line, see below) and the first evasion difference (the vertical line).

# %%
aligned = twin.merge(physics, on=["step", "hav"], suffixes=("_twin", "_physics"))
aligned["position_error_m"] = np.hypot(aligned["x_twin"] - aligned["x_physics"],
                                       aligned["y_twin"] - aligned["y_physics"])


def acceleration_limit(hav: int) -> float:
    """The physics run's longitudinal acceleration limit [m/s²]: the run's setting or the vehicle preset's."""
    setting = run["run"]["acceleration"]
    return setting if setting else preset(PRESETS[hav]).actuators.acceleration


lag = pd.DataFrame({"hav": HAVS})
lag["top_command_m_s"] = [hav_trace(twin, hav)["v"].abs().max() for hav in HAVS]
lag["acceleration_m_s2"] = [acceleration_limit(hav) for hav in HAVS]
lag["expected_lag_m"] = lag["top_command_m_s"] ** 2 / (2 * lag["acceleration_m_s2"])
lag = lag.merge(summary[["hav", "max_error_before_split_m", "frechet_before_split_m", "frechet_m", "hausdorff_m"]],
                on="hav")

fig = Figure(figsize=(9, 4), dpi=110, layout="constrained")
ax = fig.subplots()
for hav in HAVS:
    series = aligned[aligned["hav"] == hav].sort_values("step")
    (line,) = ax.plot(series["step"] * dt, series["position_error_m"], label=f"HAV {hav} ({NAMES[hav]})")
    color = line.get_color()
    ax.axhline(lag.loc[lag["hav"] == hav, "expected_lag_m"].iloc[0], color=color, ls=":", lw=1)
    split = int(summary.loc[summary["hav"] == hav, "split_step"].iloc[0])
    if split >= 0:
        ax.axvline(split * dt, color=color, ls="--", lw=1)
ax.set(xlabel="t [s]", ylabel="position error [m]", title="time-aligned rear-axle distance, twin vs. physics")
ax.legend(fontsize="small")
display(fig)

# %% [markdown]
# ## Speed: commands vs. what the physics train does
#
# One HAV (`SPEED_HAV`). `v` in the traces is the controller's speed command; the driven speed is the
# rear-axle displacement from one control step to the next along the tractor heading Θ0, so it is signed
# (negative when reversing). The twin's driven speed equals its command; the physics train ramps toward it
# at its acceleration limit.

# %%
SPEED_HAV = HAVS[0]


def driven_speed(trace: pd.DataFrame) -> np.ndarray:
    """Signed speed over each control step [m/s], aligned with the command given at its start (NaN last)."""
    dx, dy = np.diff(trace["x"].to_numpy()), np.diff(trace["y"].to_numpy())
    heading = trace["theta_0"].to_numpy()[:-1]
    return np.append((dx * np.cos(heading) + dy * np.sin(heading)) / dt, np.nan)


a, b = hav_trace(twin, SPEED_HAV), hav_trace(physics, SPEED_HAV)
fig = Figure(figsize=(9, 4), dpi=110, layout="constrained")
ax = fig.subplots()
ax.step(a.index * dt, a["v"], where="post", color="tab:blue", lw=4, alpha=0.35, label="twin command (= twin speed)")
ax.step(b.index * dt, b["v"], where="post", color="tab:orange", ls="--", label="physics command")
ax.step(b.index * dt, driven_speed(b), where="post", color="tab:orange", label="physics speed from positions")
ax.set(xlabel="t [s]", ylabel="v [m/s]", title=f"HAV {SPEED_HAV} ({NAMES[SPEED_HAV]}): speed")
ax.legend(fontsize="small")
display(fig)

# %% [markdown]
# ## Why time-aligned error measures timing, and what judges the path
#
# The kinematic twin accelerates instantly: the step after the controller asks for v it moves at v. A
# physical train with longitudinal acceleration limit a needs v/a seconds to get there and covers v²/(2a)
# on the way, half of the v²/a the twin covers in the same time. From then on both move at v and the
# train trails the twin by about **v²/(2a)**, along the same path: 8 m at 4 m/s and 1 m/s², 4 m at 4 m/s
# and 2 m/s². Every later stop and restart adds to the gap or takes from it. So a time-aligned error of
# several metres says that the train is *late*, not that it drives elsewhere; it mixes timing and shape
# and grows with speed and with every speed change.
#
# The timing-free measures ignore when a point is reached:
#
# - the **discrete Fréchet distance** is the shortest leash with which one can walk both paths forward at
#   any pace each; it is large where the shapes differ. The walk must end at both end points, so where one
#   path is longer it also counts the piece the other never drove: over a time window (the first k steps)
#   the trailing train's path is v²/(2a) shorter and the Fréchet distance is at least that lag. The harness
#   therefore cuts both paths to the shorter one's arc length first (`frechet_m`, `frechet_before_split_m`);
# - the **directed Hausdorff distance** from the path that got less far to the other: how far it strays;
# - the **error at equal arc length** compares the points each run reaches after the same distance
#   driven, up to the shorter path's length, so a late train on the same path scores near zero.
#
# The arrival delay carries the timing on its own. And while both runs take the same evasion decisions
# (before `split_step`) the paths should be near-identical in shape; after a split the
# runs are different runs, and no measure of one against the other judges the physics model.

# %%
lag.round(3)

# %% [markdown]
# ## Error at equal arc length
#
# ‖p_twin(s) − p_physics(s)‖ every 0.5 m of distance driven, up to the shorter path's length.

# %%
fig = Figure(figsize=(9, 4), dpi=110, layout="constrained")
ax = fig.subplots()
for hav in HAVS:
    a, b = hav_trace(twin, hav), hav_trace(physics, hav)
    error = divergence.arc_length_error(a[["x", "y"]].to_numpy(), b[["x", "y"]].to_numpy(), spacing=0.5)
    ax.plot(0.5 * np.arange(len(error)), error, label=f"HAV {hav} ({NAMES[hav]})")
ax.set(xlabel="distance driven s [m]", ylabel="error at equal arc length [m]",
       title="timing-free: where the paths differ in shape")
ax.legend(fontsize="small")
display(fig)

# %% [markdown]
# ## Physics events

# %%
events.assign(t=events["step"] * dt).head(30) if len(events) else "no physics events besides replans"

# %%
print(f"mean over HAVs: time-aligned error before the split {summary['mean_error_before_split_m'].mean():.2f} m, "
      f"equal-arc Fréchet before the split {summary['frechet_before_split_m'].mean():.3f} m and over the whole runs "
      f"{summary['frechet_m'].mean():.2f} m, arrival delay {summary['arrival_delay_s'].mean():.2f} s "
      f"(nan: no goal both runs reached)")
