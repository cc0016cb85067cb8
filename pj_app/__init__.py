"""The application: the `pj` command, Rerun recordings, the shipped scenarios, file output.

    find_scenario   pj_app.scenarios.find: a shipped scenario by name (three-havs, ...) or a scenario file,
                    its vehicle presets resolved to lengths

Exported names (`from pj_app import find_scenario`) are imported on first use, so that importing one module of
the package (the `pj` command reads `pj_app.commands` to build its options) does not import the rest. A name is
never a module's name (pj_app.scenarios stays the module). ARCHITECTURE.md: an __init__ imports nothing of the
project but pj_core.exports (lazy_exports).
"""

from __future__ import annotations

from pj_core.exports import lazy_exports

_EXPORTS = {
    "find_scenario": "pj_app.scenarios:find",
    "write_comparison": "pj_app.output",
}
"""Exported name -> "module" or "module:attribute" of this package."""

__getattr__, __dir__, __all__ = lazy_exports(__name__, _EXPORTS)
