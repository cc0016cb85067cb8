"""The layers of ARCHITECTURE.md, checked on the code: imports go one way, downwards, and nothing goes in circles.

    pj_core     numpy / scipy only; no other pj package (compiled kernels plug in at its seam, pj_core.kernel_seam)
    pj_kernels  pj_core, numpy and numba: the compiled kernels; never MuJoCo or a layer above
    pj_mujoco   pj_core and MuJoCo; never pj_studies or the application. Inside it, sub-packages in layers too:
                params (no MuJoCo) <- model <- sim <- identify, harness (identify and harness side by side)
    pj_studies  pj_core (pj_mujoco where a study runs physics); never pj_envs or the application
    pj_envs     pj_core, pj_mujoco, gymnasium, pettingzoo; never pj_studies or the application
    pj_app      everything

Every import counts, also the ones inside functions: a circle broken by a late import is still a circle.
A package's __init__ exports its public names (`from pj_core import Twin`), imported on first use from a table
`_EXPORTS` of its own modules (pj_core.exports.lazy_exports): it imports nothing else of the project, and no
exported name hides a module.
"""

from __future__ import annotations

import ast
import importlib
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
PACKAGES = ("pj_core", "pj_kernels", "pj_mujoco", "pj_studies", "pj_envs", "pj_app")

ENVIRONMENTS = {"gymnasium", "pettingzoo"}
"""The optional `envs` extra: only pj_envs (and the application) may import it."""

FORBIDDEN = {
    "pj_core": {"numba", "llvmlite", "mujoco", "rerun", "pandas", "pyarrow", "tqdm", "dask", "matplotlib",
                "pj_kernels", "pj_mujoco", "pj_studies", "pj_envs", "pj_app"} | ENVIRONMENTS,
    "pj_kernels": {"mujoco", "rerun", "pandas", "pyarrow", "tqdm", "dask", "matplotlib", "scipy", "pj_mujoco",
                   "pj_studies", "pj_envs", "pj_app"} | ENVIRONMENTS,
    "pj_mujoco": {"rerun", "pj_studies", "pj_envs", "pj_app"} | ENVIRONMENTS,
    "pj_studies": {"rerun", "pj_envs", "pj_app"} | ENVIRONMENTS,
    "pj_envs": {"rerun", "pandas", "pyarrow", "tqdm", "dask", "matplotlib", "pj_studies", "pj_app"},
    "pj_app": set(),
}
"""What each layer must never import (top-level package names)."""

EXPORTS_HELPER = "pj_core.exports"
"""The one module of another package a package __init__ may import: `lazy_exports` (standard library only)."""

INIT_IMPORTS = {package: {"pj_core"} for package in PACKAGES} | {"pj_envs": {"pj_core", "gymnasium"}}
"""What a package __init__ may import: pj_core.exports (its exports load on first use), and pj_envs gymnasium,
to register pj/BaggageTrain-v0 (an entry point given as a string, so no module of the project loads with it)."""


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
def test_a_package_init_imports_only_importlib_and_the_environments_registration(package):
    found = imports_of(REPO / package / "__init__.py")
    imports = {name.split(".")[0] for name in found} - {"__future__"}
    assert imports <= INIT_IMPORTS.get(package, set()), f"{package}/__init__.py imports {sorted(imports)}"
    project = {name for name in found if name.split(".")[0] in PACKAGES}
    assert project <= {EXPORTS_HELPER, f"{EXPORTS_HELPER}.lazy_exports"} | {m for m in project
                                                                            if m.startswith(package + ".")}, project


PHYSICS_LAYERS = {
    "params": set(),
    "model": {"params"},
    "sim": {"params", "model"},
    "identify": {"params", "model", "sim"},
    "harness": {"params", "model", "sim"},
}
"""pj_mujoco's sub-packages and what each may import of pj_mujoco: what a vehicle is (model), running it (sim),
experiments on it (identify), and the comparison of the simulators (harness)."""


def test_pj_mujocos_sub_packages_import_only_the_ones_below_them():
    bad = []
    for path in sorted((REPO / "pj_mujoco").rglob("*.py")):
        parts = path.relative_to(REPO / "pj_mujoco").with_suffix("").parts
        if parts == ("__init__",):
            continue
        room = parts[0]
        assert room in PHYSICS_LAYERS, f"pj_mujoco/{path.name} belongs to no sub-package of PHYSICS_LAYERS"
        for name in imports_of(path):
            if name.startswith("pj_mujoco."):
                other = name.split(".")[1]
                if other != room and other not in PHYSICS_LAYERS[room]:
                    bad.append(f"{path.relative_to(REPO)} imports {name}")
    assert not bad, "\n".join(bad)


def test_no_modules_of_the_project_import_each_other_in_a_circle():
    modules = project_modules()
    graph = {name: {m for m in imports_of(path) if m in modules and m != name} for name, path in modules.items()}
    # a package's __init__ hands on only its own package's names (test_a_package_exports_only_its_own_names)
    assert all(m.startswith(p + ".") or m == EXPORTS_HELPER for p in PACKAGES if p in graph for m in graph[p])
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


def exports_of(package: str) -> dict[str, str]:
    """The `_EXPORTS` table of a package's __init__: name -> "module" or "module:attribute"."""
    tree = ast.parse((REPO / package / "__init__.py").read_text(encoding="utf-8"))
    for node in tree.body:
        if isinstance(node, ast.Assign) and [getattr(t, "id", None) for t in node.targets] == ["_EXPORTS"]:
            return ast.literal_eval(node.value)
    return {}


@pytest.mark.parametrize("package", PACKAGES)
def test_a_package_exports_only_its_own_names_and_none_hides_a_module(package):
    exports = exports_of(package)
    assert exports, f"{package}/__init__.py exports nothing"
    init = REPO / package / "__init__.py"
    project = [m for m in imports_of(init) if m.split(".")[0] in PACKAGES and not m.startswith(EXPORTS_HELPER)]
    assert all(m.startswith(package + ".") for m in project), project
    submodules = {p.stem for p in (REPO / package).glob("*.py")} | {p.name for p in (REPO / package).iterdir()
                                                                    if (p / "__init__.py").exists()}
    assert not set(exports) & submodules, "an exported name would hide the module of the same name"
    module = importlib.import_module(package)
    for name, target in exports.items():
        source, _, attribute = target.partition(":")
        assert source.startswith(package + "."), f"{package}.{name} comes from {source}"
        assert getattr(module, name) is getattr(importlib.import_module(source), attribute or name)
    assert sorted(module.__all__) == sorted(exports)
