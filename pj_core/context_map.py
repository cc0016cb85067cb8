"""Context maps over the (v, φ) action grid and their merge, paper Algorithm 1.

    B   = OR_k (C_D^k > ε_D)          block mask from the danger maps
    C_S = Σ_k w_k C_I^k                merged interest
    C_F = (1 − B) ⊙ C_S                filtered interest
    if B is all ones: stand still (0, 0)
    else: upsample C_F to n_v^int × n_φ^int, take the argmax, map the index back to (v, φ)

Upsampling is a bicubic interpolating spline when n_v ≥ 4 and n_φ ≥ 4, else bilinear, as scipy's
`RectBivariateSpline` (s = 0) computes it. A spline on a fixed grid is linear in its data, so the
upsampled map of every HAV is one matrix product with a (n_v·n_φ → n_v^int·n_φ^int) operator built once
per grid from the splines of the unit maps; `Upsampler` checks it against RectBivariateSpline.

Maps are (H, n_v, n_φ) arrays, one per HAV; the flattened action index is m·n_φ + n for speed V[m] and
steering Φ[n].
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
from scipy.interpolate import RectBivariateSpline

from pj_core.params import GridParams


@dataclass(frozen=True)
class ActionGrid:
    """The discrete actions and their upsampled counterparts.

    speeds (n_v,), steerings (n_φ,): the context-map grid V × Φ
    fine_speeds (n_v^int,), fine_steerings (n_φ^int,): the upsampled grid
    """

    params: GridParams

    @cached_property
    def speeds(self) -> np.ndarray:
        return self.params.speeds

    @cached_property
    def steerings(self) -> np.ndarray:
        return self.params.steerings

    @property
    def shape(self) -> tuple[int, int]:
        return self.params.n_v, self.params.n_phi

    @cached_property
    def fine_speeds(self) -> np.ndarray:
        return np.linspace(0.0, self.params.v_max, self.params.n_v_int)

    @cached_property
    def fine_steerings(self) -> np.ndarray:
        return np.linspace(-self.params.phi_max, self.params.phi_max, self.params.n_phi_int)

    def flat_actions(self) -> tuple[np.ndarray, np.ndarray]:
        """(speed (A,), steering (A,)) of every grid action, A = n_v·n_φ, index m·n_φ + n."""
        speed, steering = np.meshgrid(self.speeds, self.steerings, indexing="ij")
        return speed.ravel(), steering.ravel()


class Upsampler:
    """The linear operator of Algorithm 1's UPSAMPLE on one grid.

    `__call__(maps)` maps (H, n_v, n_φ) to (H, n_v^int, n_φ^int), equal to calling
    RectBivariateSpline(V, Φ, map, kx=ky=degree, s=0)(V^int, Φ^int) on each map.
    """

    def __init__(self, grid: ActionGrid):
        n_v, n_phi = grid.shape
        self.degree = 3 if (n_v >= 4 and n_phi >= 4) else 1
        self.fine_shape = (len(grid.fine_speeds), len(grid.fine_steerings))
        columns = []
        for index in range(n_v * n_phi):
            unit = np.zeros(n_v * n_phi)
            unit[index] = 1.0
            spline = RectBivariateSpline(grid.speeds, grid.steerings, unit.reshape(n_v, n_phi),
                                         kx=self.degree, ky=self.degree, s=0)
            columns.append(spline(grid.fine_speeds, grid.fine_steerings).ravel())
        self.operator = np.stack(columns, axis=0)  # (n_v·n_φ, n_v^int·n_φ^int)

    def __call__(self, maps):
        maps = np.asarray(maps, dtype=float)
        flat = maps.reshape(len(maps), -1) @ self.operator
        return flat.reshape((len(maps), *self.fine_shape))


def merge(dangers, interests, weights, threshold: float):
    """Algorithm 1's masking: (block mask B, filtered interest C_F).

    dangers: list of (H, n_v, n_φ) danger maps; interests: list of (H, n_v, n_φ) interest maps;
    weights: one w_k per interest map; threshold: ε_D.
    returns (blocked (H, n_v, n_φ) bool, filtered (H, n_v, n_φ)).
    """
    blocked = np.zeros(interests[0].shape, dtype=bool)
    for danger in dangers:
        blocked |= danger > threshold
    merged = sum(weight * interest for weight, interest in zip(weights, interests, strict=True))
    return blocked, np.where(blocked, 0.0, merged)


def argmax_prefer_fast(values):
    """Index (p, q) of the largest value per map; ties go to the higher speed, then the lower steering.

    values: (H, P, Q) with speed on axis 1. returns (p (H,), q (H,)).
    """
    h, p_count, q_count = values.shape
    flipped = values[:, ::-1, :].reshape(h, -1)
    best = np.argmax(flipped, axis=1)
    return p_count - 1 - best // q_count, best % q_count
