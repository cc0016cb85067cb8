"""The README's Python API block runs as written and prints what the README shows."""

from __future__ import annotations

import contextlib
import io
import re
from pathlib import Path

README = Path(__file__).resolve().parent.parent / "README.md"


def readme_blocks(language: str) -> list[str]:
    """The fenced code blocks of `language` in README.md's "Python API" section."""
    section = README.read_text(encoding="utf-8").split("## Python API", 1)[1].split("\n## ", 1)[0]
    return re.findall(rf"```{language}\n(.*?)```", section, flags=re.S)


def test_the_readme_api_block_runs_and_prints_the_outcomes_it_shows():
    (code,), (shown,) = readme_blocks("python"), readme_blocks("text")
    printed = io.StringIO()
    with contextlib.redirect_stdout(printed):
        exec(compile(code, str(README), "exec"), {"__name__": "readme"})
    lines, expected = printed.getvalue().splitlines(), shown.splitlines()
    assert lines[0] == expected[0]  # the outcomes, exactly
    assert lines[1].split() == expected[1].split()  # the table's columns
    # Per HAV and pair: name, pair, split step and agreement exactly; the distance as shown (6 digits), to 1 mm,
    # the last bits of MuJoCo may differ across CPUs (tests/test_physics_regression.py).
    assert len(lines) == len(expected)
    for line, want in zip(lines[2:], expected[2:], strict=True):
        got, pinned = line.split(), want.split()
        assert got[:3] + got[4:] == pinned[:3] + pinned[4:]
        assert abs(float(got[3]) - float(pinned[3])) < 1e-3
