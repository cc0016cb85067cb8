"""The README's examples run as written: its sections on your own controller and on the environments.

Every ```python block of those sections is executed in a fresh namespace (in a temporary folder); the `pj twin`
line of the controller section runs through the command line. (`pj compare` lines take minutes of physics:
tests/test_protocol.py covers the controller option of every command.)
"""

from __future__ import annotations

import re
import shlex
from pathlib import Path

import pytest

from pj_app.cli import main

README = Path(__file__).resolve().parents[1] / "README.md"
SECTIONS = ("## Your own controller", "## Environments (Gymnasium, PettingZoo)")


def section(title: str) -> str:
    text = README.read_text(encoding="utf-8")
    start = text.index(title + "\n")
    end = text.find("\n## ", start + len(title))
    return text[start:end if end >= 0 else None]


def blocks(title: str, language: str) -> list[str]:
    return re.findall(rf"```{language}\n(.*?)```", section(title), flags=re.S)


CASES = [(title, k) for title in SECTIONS for k in range(len(blocks(title, "python")))]


def test_each_section_has_a_python_example():
    assert all(blocks(title, "python") for title in SECTIONS)


@pytest.mark.parametrize("title, k", CASES, ids=[f"{t.split()[-1]}-{k}" for t, k in CASES])
def test_a_python_example_of_the_readme_runs_as_written(title, k, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    exec(compile(blocks(title, "python")[k], f"README.md {title} [{k}]", "exec"), {"__name__": "__readme__"})
    if title == SECTIONS[0]:  # its output is stated in the example's comment
        assert capsys.readouterr().out.split() == ["livelock", "20.0", "1"]


def test_the_readmes_pj_twin_line_with_the_reference_controller_runs(capsys):
    lines = [line for block in blocks(SECTIONS[0], "bash") for line in block.splitlines()
             if line.startswith(".venv/bin/pj twin")]
    assert lines
    assert main(shlex.split(lines[0])[1:]) == 0
    assert "outcome   success" in capsys.readouterr().out
