"""A study folder read back: its manifest, its design, and the runs the design names."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import pandas as pd

from pj_studies import validation
from pj_studies.store import StudyStore, store_for
from pj_studies.studies import design_from_manifest, design_tasks


@dataclass
class StudyData:
    """A study folder read back: manifest, design, and its runs (only those the design names)."""

    root: Path
    manifest: dict[str, Any]
    design: Any
    runs: pd.DataFrame
    expected: int
    extra: dict[str, Any] = field(default_factory=dict)
    bad_parts: list = field(default_factory=list)
    """Parts left out because they failed `StudyStore.check_part` (`BadPart`: path and reason)."""

    @property
    def study(self) -> str:
        return self.manifest["study"]

    @property
    def missing(self) -> int:
        return self.expected - len(self.runs)


def load_study(root: str | Path) -> StudyData:
    """Read DIR/study.json and every good run part under DIR/runs (ValueError if DIR is not a study folder).

    A bad part (truncated, another schema, another run's row) is left out and listed in `bad_parts`.
    """
    store = StudyStore(root)
    if not store.root.is_dir():
        raise ValueError(f"no study folder {str(store.root)!r}")
    manifest = store.read_manifest()
    if manifest is None:
        raise ValueError(f"{str(store.root)!r} is not a study folder (no study.json); run `pj study ... --out` first")
    if manifest.get("study") in validation.STUDIES:
        design = validation.design_from_manifest(manifest)
        tasks = design.tasks()
    else:
        design = design_from_manifest(manifest)
        tasks = design_tasks(design, store)
    store = store_for(design, root)
    table = store.read_table(study=manifest.get("study"))
    runs = table.to_pandas() if table is not None else store.schema.empty_table().to_pandas()
    runs = runs[runs["run_id"].isin({t.run_id for t in tasks})]
    order = {t.run_id: k for k, t in enumerate(tasks)}
    runs = runs.sort_values("run_id", key=lambda ids: ids.map(order)).reset_index(drop=True)
    return StudyData(store.root, manifest, design, runs, expected=len(tasks), bad_parts=list(store.bad_parts))
