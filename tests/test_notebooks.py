"""The analysis notebooks under notebooks/ execute top to bottom on small data the test makes.

Each notebook is a jupytext percent-format .py file. The swarm notebook is converted and run with the two
commands docs/studies.md gives (`jupytext --to ipynb`, `jupyter execute`); the comparison notebook is read
with `jupytext.read` and run with `nbclient.NotebookClient`; both in a kernel that is this interpreter (a
kernelspec written to a temporary JUPYTER_PATH, so a clean CI machine needs no `ipykernel install`).
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from pj_app.cli import main

NOTEBOOKS = Path(__file__).resolve().parent.parent / "notebooks"
KERNEL = "pj-test-python"


@pytest.fixture
def kernel(tmp_path, monkeypatch) -> str:
    """A kernelspec named KERNEL that launches ipykernel in this very interpreter."""
    pytest.importorskip("ipykernel")
    spec = tmp_path / "jupyter" / "kernels" / KERNEL
    spec.mkdir(parents=True)
    (spec / "kernel.json").write_text(json.dumps({
        "argv": [sys.executable, "-m", "ipykernel_launcher", "-f", "{connection_file}"],
        "display_name": "pj test kernel", "language": "python"}))
    monkeypatch.setenv("JUPYTER_PATH", str(tmp_path / "jupyter"))
    monkeypatch.setenv("MPLBACKEND", "Agg")
    return KERNEL


def execute_notebook(path: Path, kernel_name: str, cwd: Path):
    jupytext = pytest.importorskip("jupytext")
    nbclient = pytest.importorskip("nbclient")
    notebook = jupytext.read(path)
    client = nbclient.NotebookClient(notebook, kernel_name=kernel_name, timeout=120,
                                     resources={"metadata": {"path": str(cwd)}})
    client.execute()
    return notebook


def test_the_swarm_study_notebook_runs_on_a_tiny_study_with_the_commands_docs_studies_gives(tmp_path, kernel,
                                                                                             monkeypatch):
    """docs/studies.md: `jupytext --to ipynb --output X.ipynb notebooks/swarm_study.py`, then `jupyter execute
    --inplace X.ipynb` (here with the test's kernel, `--kernel_name`)."""
    pytest.importorskip("jupytext")
    pytest.importorskip("nbclient")
    study = tmp_path / "swarm"
    assert main(["study", "swarm", "--sizes", "1,2", "--densities", "0.1", "--runs", "2", "--max-steps", "300",
                 "--workers", "1", "--no-progress", "--out", str(study)]) == 0
    monkeypatch.setenv("PJ_STUDY_DIR", str(study))
    ipynb = tmp_path / "out" / "swarm_study.ipynb"
    ipynb.parent.mkdir()  # mkdir -p out
    for command in (["jupytext", "--to", "ipynb", "--output", str(ipynb), str(NOTEBOOKS / "swarm_study.py")],
                    ["jupyter", "execute", "--inplace", f"--kernel_name={kernel}", str(ipynb)]):
        done = subprocess.run([sys.executable, "-m", *command], capture_output=True, text=True, timeout=300)
        assert done.returncode == 0, done.stderr
    notebook = json.loads(ipynb.read_text())
    outputs = [output for cell in notebook["cells"] if cell["cell_type"] == "code" for output in cell["outputs"]]
    assert not [o for o in outputs if o.get("output_type") == "error"]
    assert any("image/png" in o.get("data", {}) for o in outputs), "the notebook should show a figure"
    printed = "".join("".join(o.get("text", "")) for o in outputs if o.get("output_type") == "stream")
    assert "swarm study: 4 of 4 runs finished" in printed


def test_the_comparison_notebook_runs_on_a_short_comparison(tmp_path, kernel, monkeypatch):
    from pj_app import scenarios
    from pj_app.output import write_comparison
    from pj_core.params import load_preset
    from pj_core.run import RunParams
    from pj_mujoco.harness import compare

    folder = tmp_path / "three-havs"
    comparison = compare.compare(scenarios.find("three-havs"), load_preset("baggage-tractor"),
                                 RunParams(max_steps=150), context_hav=None)
    write_comparison(comparison, folder, recording=False)
    monkeypatch.setenv("PJ_COMPARISON_DIR", str(folder))
    notebook = execute_notebook(NOTEBOOKS / "comparison.py", kernel, tmp_path)
    outputs = [output for cell in notebook.cells if cell.cell_type == "code" for output in cell.get("outputs", [])]
    assert not [o for o in outputs if o.get("output_type") == "error"]
    figures = [o for o in outputs if "image/png" in o.get("data", {})]
    assert len(figures) >= 4, "paths, position error, speed and arc-length error should each be a figure"
    printed = "".join(o.get("text", "") for o in outputs if o.get("output_type") == "stream")
    assert "three-havs comparison: 3 HAVs" in printed


def test_the_validation_notebook_runs_on_a_tiny_validation_study(tmp_path, kernel, monkeypatch):
    study = tmp_path / "validate"
    assert main(["study", "validate", "--sizes", "1", "--runs", "1", "--max-steps", "60", "--vehicles",
                 "baggage-1cart", "--workers", "1", "--no-progress", "--out", str(study)]) == 0
    monkeypatch.setenv("PJ_VALIDATION_DIR", str(study))
    notebook = execute_notebook(NOTEBOOKS / "validation.py", kernel, tmp_path)
    outputs = [output for cell in notebook.cells if cell.cell_type == "code" for output in cell.get("outputs", [])]
    assert not [o for o in outputs if o.get("output_type") == "error"]
    assert sum("image/png" in o.get("data", {}) for o in outputs) >= 2, "confusion and divergence figures"
    printed = "".join(o.get("text", "") for o in outputs if o.get("output_type") == "stream")
    assert "validate study: 2 of 2 runs finished" in printed
    assert "twin (rows) vs physics (columns)" in printed
