"""The application: the `pj` command, Rerun recordings, the shipped scenarios, file output.

    load_scenario   pj_app.scenarios.load: a shipped scenario by name (three-havs, ...) or a scenario file,
                    its vehicle presets resolved to lengths

Exported names (`from pj_app import load_scenario`) are imported on first use, so that importing one module of
the package (the `pj` command reads `pj_app.commands` to build its options) does not import the rest. A name is
never a module's name (pj_app.scenarios stays the module). ARCHITECTURE.md: an __init__ imports only from its
own package.
"""

from __future__ import annotations

import importlib

_EXPORTS = {
    "load_scenario": "pj_app.scenarios:load",
    "write_comparison": "pj_app.output",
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
