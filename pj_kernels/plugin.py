"""What `pj_kernels` installs into pj_core's seam (`pj_core.kernel_seam`): the compiled kernels by the names the
seam documents.

`install()` puts this module into the seam when numba is installed (and is a no-op otherwise, leaving the numpy
reference); calling it again changes nothing.
"""

from __future__ import annotations

import sys

from pj_core import kernel_seam
from pj_kernels import compiled
from pj_kernels.kernels import (
    commands_within,
    discrete_frechet,
    dubins_plan,
    jackknife_rollout,
    judge,
    numba,
    ramp_commands,
    sample_path,
    step,
)

__all__ = ["commands_within", "compiled_decide", "discrete_frechet", "dubins_plan", "install", "jackknife_rollout",
           "judge", "ramp_commands", "sample_path", "step"]


def compiled_decide(controller) -> compiled.CompiledDecide | None:
    """The compiled control step of a `PreventJack`, or None where it does not apply (`compiled.applies`)."""
    return compiled.CompiledDecide(controller) if compiled.applies(controller.params) else None


def install() -> bool:
    """Install the compiled kernels into pj_core (`pj_core.kernel_seam`); False (numpy only) without numba."""
    if numba is None:
        return False
    kernel_seam.install(sys.modules[__name__])
    return True
