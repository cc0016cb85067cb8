"""Package exports imported on first use (PEP 562), for the __init__ of every package of the project.

    from pj_core.exports import lazy_exports

    _EXPORTS = {"Twin": "pj_core.twin", "compare_simulators": "pj_mujoco.harness.compare:compare"}
    __getattr__, __dir__, __all__ = lazy_exports(__name__, _EXPORTS)

`from pj_core import Twin` then imports `pj_core.twin` and keeps the name in the package, so that importing one
module of a package (the `pj` command reads `pj_core.run` to build its options) does not import the rest. numpy-
free and import-free beyond the standard library: every package may import it from its __init__.
"""

from __future__ import annotations

import importlib
import sys
from collections.abc import Callable


def lazy_exports(package: str, exports: dict[str, str]) -> tuple[Callable[[str], object], Callable[[], list[str]],
                                                                   list[str]]:
    """`__getattr__`, `__dir__` and `__all__` for `package`, whose exported names (name -> "module" or
    "module:attribute") are imported on first use and then kept in the package's namespace."""
    namespace = vars(sys.modules[package])

    def __getattr__(name: str):
        if name not in exports:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        module, _, attribute = exports[name].partition(":")
        value = getattr(importlib.import_module(module), attribute or name)
        namespace[name] = value
        return value

    def __dir__() -> list[str]:
        return sorted({*namespace, *exports})

    return __getattr__, __dir__, sorted(exports)
