"""Golden data for the physics regressions: the three-havs comparison's outcomes, events and divergence.

    .venv/bin/python -m pj_app.goldens tests/golden     # rewrite tests/golden/three_havs.json

Regenerate only on purpose (a change to the model, the controller or the harness), and say why in the
commit message; tests/test_physics_regression.py fails when a run drifts from the file beyond its
tolerances.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

from pj_mujoco.params import COMPARISON_RUN

GOLDEN_NAME = "three_havs.json"
"""The golden file's name in the folder the command is given (the repository's tests/golden)."""

SCENARIO, PARAMS = "three-havs", "baggage-tractor"

PINNED = ("split_step", "mean_error_before_split_m", "max_error_before_split_m", "frechet_before_split_m",
          "frechet_m", "hausdorff_m", "outcome_agree", "events_agree")
"""Per HAV and pair: the comparison's measures that the regression pins."""

PINNED_PER_HAV = ("reached", "jackknife_events", "footprint_events", "chain_events")
"""Per HAV and simulator: counts the regression pins exactly."""


def run_comparison():
    from pj_app import scenarios
    from pj_core.params import load_preset
    from pj_mujoco.harness.compare import compare

    return compare(scenarios.find(SCENARIO), load_preset(PARAMS), COMPARISON_RUN, context_hav=None)  # all three


def current() -> dict:
    """The golden record of a fresh run."""
    result = run_comparison()
    return {
        "scenario": SCENARIO,
        "params": PARAMS,
        "max_steps": COMPARISON_RUN.max_steps,
        "outcomes": result.outcomes(),
        "steps": {sim: run.summary["steps"] for sim, run in result.runs.items()},
        "havs": [{"hav": row["hav"], "name": row["name"],
                  **{f"{sim}_{column}": _plain(row[f"{sim}_{column}"]) for sim in result.runs
                     for column in PINNED_PER_HAV}}
                 for row in result.per_hav.to_dict("records")],
        "pairs": [{column: _plain(row[column]) for column in ("hav", "name", "pair", *PINNED)}
                  for row in result.per_pair.to_dict("records")],
    }


def _plain(value):
    return value.item() if hasattr(value, "item") else value


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    if len(argv) != 1 or argv[0].startswith("-"):
        print("usage: python -m pj_app.goldens FOLDER   (the repository's tests/golden)", file=sys.stderr)
        return 2
    folder = Path(argv[0])
    if not folder.is_dir():
        print(f"goldens: error: no folder {str(folder)!r}", file=sys.stderr)
        return 2
    record = current()
    path = folder / GOLDEN_NAME
    path.write_text(json.dumps(record, indent=2) + "\n")
    ended = ", ".join(f"{sim} {outcome} ({record['steps'][sim]} steps)" for sim, outcome in record["outcomes"].items())
    print(f"wrote {path}: {ended}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
