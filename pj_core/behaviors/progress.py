"""Progress attraction, interest (paper 4.4, eq. 16).

    I_prog = floor(n_standstill / N_prog) · Δ_{I_prog}

on every action with v > 0, where n_standstill counts consecutive control steps in which the HAV stood
still (executed v0 = 0) and resets when it moves: an impatient driver who pushes on after waiting.
"""

from __future__ import annotations

import numpy as np

from pj_core.params import ProgressParams


def progress_interest(standstill_steps, speeds, n_phi: int, params: ProgressParams):
    """standstill_steps: (H,) n_standstill; speeds: (n_v,) [m/s]. returns (H, n_v, n_φ) ≥ 0."""
    level = (np.asarray(standstill_steps) // params.period) * params.increment
    interest = np.zeros((len(level), len(speeds), n_phi))
    interest[:, np.asarray(speeds) > 0, :] = level[:, None, None]
    return interest
