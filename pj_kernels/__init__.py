"""Compiled kernels (numba) for pj_core's hot paths: the same arithmetic as the numpy reference, bit for bit.

pj_core stays numpy / scipy only; this package plugs into its seam (`pj_core.acceleration`):

    import pj_kernels
    pj_kernels.install()      # the `pj` command, the studies' workers and the harness do this themselves

`kernels` holds the numba functions, `compiled` the controller step on them (`CompiledDecide`), `plugin` what
`install` hands to pj_core. ARCHITECTURE.md: an __init__ imports only from its own package, on first use.
"""

from __future__ import annotations

import importlib

_EXPORTS = {
    "install": "pj_kernels.plugin",
}
"""Exported name -> "module" or "module:attribute" of this package."""

__all__ = sorted(_EXPORTS)


def __getattr__(name: str):
    """Import an exported name's module on first use (PEP 562) and keep the name here."""
    if name not in _EXPORTS:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    module, _, attribute = _EXPORTS[name].partition(":")
    value = getattr(importlib.import_module(module), attribute or name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted({*globals(), *_EXPORTS})
