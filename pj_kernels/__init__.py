"""Compiled kernels (numba) for pj_core's hot paths: the same arithmetic as the numpy reference, bit for bit.

pj_core stays numpy / scipy only; this package plugs into its seam (`pj_core.kernel_seam`):

    import pj_kernels
    pj_kernels.install()      # the `pj` command, the studies' workers and the harness do this themselves

`kernels` holds the numba functions, `compiled` the controller step on them (`CompiledDecide`), `plugin` what
`install` hands to pj_core. ARCHITECTURE.md: an __init__ imports nothing of the project but pj_core.exports
(lazy_exports).
"""

from __future__ import annotations

from pj_core.exports import lazy_exports

_EXPORTS = {
    "install": "pj_kernels.plugin",
}
"""Exported name -> "module" or "module:attribute" of this package."""

__getattr__, __dir__, __all__ = lazy_exports(__name__, _EXPORTS)
