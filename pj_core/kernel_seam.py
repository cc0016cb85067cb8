"""The seam where compiled kernels plug into pj_core, which stays numpy / scipy only (ARCHITECTURE.md).

pj_core's numpy code is the reference. A faster implementation of the same arithmetic, bit for bit, may install
itself here: the package `pj_kernels` (numba; ARCHITECTURE.md) does with `pj_kernels.install()`, which the `pj`
command, the studies' workers, the comparison harness and the environments call. pj_core never imports it: a
script that uses pj_core alone runs the numpy reference unless it installs the kernels itself:

    import pj_kernels
    pj_kernels.install()

The hot paths ask `kernels()` when they are built (a twin, a judge, a controller) or called (a Dubins plan, a
path's samples, the command checks, the Fréchet distance, the physical controller's articulation prediction, the
command shaper's ramp over a control step).
What it returns does the numpy code's arithmetic in its order (the contract `pj_kernels.plugin` fulfils): `step`,
`judge`, `commands_within`, `sample_path`, `dubins_plan`, `discrete_frechet`, `jackknife_rollout`, `ramp_commands` and
`compiled_decide(controller)` (a `CompiledDecide` or None where the compiled control step does not apply).

Which path runs: the environment variable PJ_KERNELS, read at each `kernels()` call: "auto" (default: the
installed kernels, numpy if none), "compiled" (an error if none are installed), "numpy" (the reference alone).
"""

from __future__ import annotations

import os
from types import ModuleType

ENVIRONMENT = "PJ_KERNELS"
"""Environment variable that picks the path: "auto" (default), "compiled" or "numpy"."""

MODES = ("auto", "compiled", "numpy")

_installed: ModuleType | None = None


def install(implementation: ModuleType | None) -> None:
    """Make `implementation` the compiled kernels pj_core uses (None: the numpy reference only)."""
    global _installed
    _installed = implementation


def mode() -> str:
    """The requested path, from PJ_KERNELS; a bad value is a one-line error."""
    value = os.environ.get(ENVIRONMENT, "auto").strip().lower() or "auto"
    if value not in MODES:
        raise ValueError(f"{ENVIRONMENT} must be one of {MODES}; got {os.environ.get(ENVIRONMENT)!r}")
    return value


def kernels() -> ModuleType | None:
    """The compiled kernels to run now, or None for the numpy reference (PJ_KERNELS and what is installed)."""
    requested = mode()
    if requested == "numpy":
        return None
    if _installed is None and requested == "compiled":
        raise ValueError(f"{ENVIRONMENT}=compiled, but no compiled kernels are installed: call "
                         "pj_kernels.install() first (it needs numba: pip install numba)")
    return _installed
