"""The layers of ARCHITECTURE.md, checked on the code: imports go one way, downwards, and nothing goes in circles.

    pj_core     numpy / scipy only; no other pj package
    pj_mujoco   pj_core and MuJoCo; never pj_studies or the application
    pj_studies  pj_core (pj_mujoco where a study runs physics); never pj_envs or the application
    pj_envs     pj_core, pj_mujoco, gymnasium, pettingzoo; never pj_studies or the application
    pj_app      everything

Every import counts, also the ones inside functions: a circle broken by a late import is still a circle.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
PACKAGES = ("pj_core", "pj_mujoco", "pj_studies", "pj_envs", "pj_app")

ENVIRONMENTS = {"gymnasium", "pettingzoo"}
"""The optional `envs` extra: only pj_envs (and the application) may import it."""

FORBIDDEN = {
    "pj_core": {"mujoco", "rerun", "pandas", "pyarrow", "tqdm", "dask", "matplotlib", "pj_mujoco", "pj_studies",
                "pj_envs", "pj_app"} | ENVIRONMENTS,
    "pj_mujoco": {"rerun", "pj_studies", "pj_envs", "pj_app"} | ENVIRONMENTS,
    "pj_studies": {"rerun", "pj_envs", "pj_app"} | ENVIRONMENTS,
    "pj_envs": {"rerun", "pandas", "pyarrow", "tqdm", "dask", "matplotlib", "pj_studies", "pj_app"},
    "pj_app": set(),
}
"""What each layer must never import (top-level package names)."""

INIT_IMPORTS = {"pj_envs": {"gymnasium"}}
"""What a package __init__ may import: nothing, except pj_envs, which imports gymnasium to register
pj/BaggageTrain-v0 (an entry point given as a string, so no module of the project loads with it)."""


def module_name(path: Path) -> str:
    parts = path.relative_to(REPO).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def imports_of(path: Path) -> set[str]:
    """Every module `path` imports, at any depth of its code."""
    found = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            found.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            found.add(node.module)
            found.update(f"{node.module}.{alias.name}" for alias in node.names)
    return found


def project_modules() -> dict[str, Path]:
    return {module_name(p): p for package in PACKAGES for p in sorted((REPO / package).rglob("*.py"))}


@pytest.mark.parametrize("package", PACKAGES)
def test_a_layer_imports_nothing_above_it(package):
    bad = []
    for path in sorted((REPO / package).rglob("*.py")):
        for name in imports_of(path):
            if name.split(".")[0] in FORBIDDEN[package]:
                bad.append(f"{path.relative_to(REPO)} imports {name}")
    assert not bad, "\n".join(bad)


@pytest.mark.parametrize("package", PACKAGES)
def test_a_package_init_imports_nothing_but_the_environments_registration(package):
    imports = {name.split(".")[0] for name in imports_of(REPO / package / "__init__.py")} - {"__future__"}
    assert imports <= INIT_IMPORTS.get(package, set()), f"{package}/__init__.py imports {sorted(imports)}"


def test_no_modules_of_the_project_import_each_other_in_a_circle():
    modules = project_modules()
    graph = {name: {m for m in imports_of(path) if m in modules and m != name} for name, path in modules.items()}
    # a package's __init__ that only hands names on would tie everything together: none of ours imports
    assert all(not graph[p] for p in PACKAGES if p in graph), "package __init__ files import nothing"
    state: dict[str, int] = {}
    stack: list[str] = []

    def visit(node: str) -> None:
        state[node] = 1
        stack.append(node)
        for nxt in sorted(graph[node]):
            if state.get(nxt) == 1:
                cycle = stack[stack.index(nxt):] + [nxt]
                pytest.fail("import circle: " + " -> ".join(cycle))
            if nxt not in state:
                visit(nxt)
        stack.pop()
        state[node] = 2

    for name in sorted(graph):
        if name not in state:
            visit(name)
