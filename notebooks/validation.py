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
# # Validation study: where the kinematic twin can be trusted
#
# Explores a study folder written by `pj study validate --out DIR` (or `pj study validity`): random fleets of
# baggage tractors, each scenario run in the ideal twin, the actuated twin and MuJoCo with the same controller
# preset (pj_studies/validation.py). Set `PJ_VALIDATION_DIR` to the folder; the default is
# `studies/validate`. Intervals are 95 % Wilson; "unpredicted" counts physics runs with a safety event of a
# kind the twin run did not have.

# %%
# %matplotlib inline
import os
from pathlib import Path

import numpy as np
import pandas as pd

from pj_studies import validation_report as vr
from pj_studies.loading import load_study

STUDY_DIR = Path(os.environ.get("PJ_VALIDATION_DIR", "studies/validate"))
data = load_study(STUDY_DIR)
runs = vr.finished(data.runs)
print(f"{data.study} study: {len(data.runs):,} of {data.expected:,} runs finished in {data.root}")
print(f"presets {', '.join(data.design.params)}; N_H {data.design.sizes}; cap {data.design.max_steps} steps")

# %% [markdown]
# ## Outcomes: twin against physics, actuated twin against physics

# %%
confusion = pd.concat([vr.confusion_table(data.runs, pair) for pair in vr.CONFUSION_PAIRS], ignore_index=True)
print(vr.format_confusion(confusion, data.runs))

# %%
vr.confusion_figure(confusion, data.runs)

# %% [markdown]
# ## Safety events the twin did not predict

# %%
events = vr.event_table(data.runs, ["preset", "n_havs"])
print(vr.format_events(events, ["preset", "n_havs"]))

# %% [markdown]
# ## How far the paths diverge (per HAV, bias-free measures; log axis)

# %%
havs = vr.hav_divergence(data.runs)
print(vr.format_divergence(vr.divergence_table(havs, ["preset"])))

# %%
vr.divergence_figure(havs)

# %% [markdown]
# ## Does the divergence grow with the lateral acceleration the controller asks for?
#
# The no-slip model needs the tyres to carry v² tan φ / l0; MuJoCo's Coulomb contact carries at most μ g.

# %%
frechet = runs["twin_physics_frechet_max"].to_numpy(dtype=float)
demand = runs["physics_max_lateral_acceleration"].to_numpy(dtype=float)
keep = np.isfinite(frechet) & np.isfinite(demand) & (frechet > 0)
table = pd.DataFrame({"preset": runs["preset"][keep], "max a_lat [m/s²]": demand[keep],
                      "twin_physics Fréchet max [m]": frechet[keep]})
table.groupby("preset").describe().round(2).transpose()

# %% [markdown]
# ## The runs whose outcomes disagree

# %%
disagree = runs[runs["outcome_twin"] != runs["outcome_physics"]]
disagree[["run_id", "hav_preset", "outcome_twin", "outcome_actuated", "outcome_physics", "physics_footprint_events",
          "twin_footprint_events", "twin_physics_frechet_max"]]
