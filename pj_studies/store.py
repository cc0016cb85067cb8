"""A study folder on disk: its manifest and one Parquet part per finished run.

    DIR/study.json                 {"study": name, "design": {...}, "runs": R, "format": 1}
    DIR/runs/<cell>/seedNNNNN.parquet   one row (`SCHEMA`), written to a hidden temp file and os.replace'd,
                                   so a part is either complete or absent, even after SIGKILL
    DIR/report/                    what `pj report DIR` writes

The run id of a part is ``<study>/<cell>/<file stem>``: which runs are done is known from file names
alone. Finished runs are written by the process that submitted them (the client), so workers on a cluster
need no shared filesystem.
"""

from __future__ import annotations

import json
import os
import tempfile
from pathlib import Path
from typing import Any

import pyarrow as pa
import pyarrow.parquet as pq

MANIFEST = "study.json"
RUNS = "runs"
FORMAT = 1
_umask = os.umask(0)
os.umask(_umask)
_FILE_MODE = 0o666 & ~_umask
"""mkstemp makes 0600 files; parts get the usual mode (what open() would give) instead."""

_float_list = pa.list_(pa.float64())
_int_list = pa.list_(pa.int64())
SCHEMA = pa.schema([
    ("run_id", pa.string()), ("study", pa.string()), ("cell", pa.string()),
    ("n_havs", pa.int64()), ("density", pa.float64()), ("parameter", pa.string()), ("value", pa.float64()),
    ("seed", pa.int64()), ("max_steps", pa.int64()),
    ("outcome", pa.string()), ("error", pa.string()), ("traceback", pa.string()),
    ("steps", pa.int64()), ("sim_time_s", pa.float64()), ("wall_time_s", pa.float64()),
    ("jackknife_events", pa.int64()), ("collision_events", pa.int64()), ("chain_collision_events", pa.int64()),
    ("replans", pa.int64()), ("recheck_fallbacks", pa.int64()),
    ("affected_fraction", pa.float64()), ("n_affected", pa.int64()),
    ("mean_path_deviation", pa.float64()), ("mean_avg_speed", pa.float64()),
    ("hav_n_trailers", _int_list), ("hav_radius", _float_list), ("hav_reached", _int_list),
    ("hav_distance", _float_list), ("hav_avg_speed", _float_list), ("hav_path_deviation", _float_list),
])
"""Every part has exactly this schema (error rows hold nulls), so all parts read as one table."""


class StudyStore:
    """Reads and writes one study folder."""

    def __init__(self, root: str | Path):
        self.root = Path(root)
        self.runs_dir = self.root / RUNS

    # --- the folder and its manifest ---------------------------------------------------------------

    def prepare(self) -> None:
        """Create the folder (and runs/) and prove it is writable; a clear ValueError if not."""
        try:
            self.runs_dir.mkdir(parents=True, exist_ok=True)
            with tempfile.NamedTemporaryFile(dir=self.root, prefix=".write-test-"):
                pass
        except OSError as error:
            raise ValueError(f"cannot write to output folder {str(self.root)!r}: "
                             f"{error.strerror or error}") from None

    def read_manifest(self) -> dict[str, Any] | None:
        path = self.root / MANIFEST
        if not path.is_file():
            return None
        try:
            return json.loads(path.read_text())
        except json.JSONDecodeError as error:
            raise ValueError(f"{path} is not valid JSON: {error}") from None

    def check_or_write_manifest(self, study: str, design: dict[str, Any], runs: int) -> None:
        """Write DIR/study.json, or check that the one there describes the same study and design.

        `runs` (scenarios per cell) may change between invocations: seeds are seed_base + 0..runs−1, so a
        larger value adds seeds to every cell and a smaller one runs (and reports) a prefix.
        """
        design = json.loads(json.dumps(design))  # tuples -> lists, as read back from JSON
        old = self.read_manifest()
        if old is not None:
            if old.get("study") != study:
                raise ValueError(f"{str(self.root)!r} holds a {old.get('study')!r} study, not {study!r}; "
                                 "use another --out")
            if old.get("design") != design:
                keys = sorted(k for k in set(design) | set(old.get("design", {}))
                              if design.get(k) != old.get("design", {}).get(k))
                raise ValueError(f"{str(self.root)!r} holds a {study!r} study with a different design "
                                 f"(differs in: {', '.join(keys)}); use the same options or another --out")
        manifest = {"study": study, "design": design, "runs": runs, "format": FORMAT}
        _atomic_write_bytes(self.root / MANIFEST, (json.dumps(manifest, indent=2) + "\n").encode())

    # --- parts ---------------------------------------------------------------------------------

    def part_path(self, run_id: str) -> Path:
        _, cell, stem = run_id.split("/")
        return self.runs_dir / cell / f"{stem}.parquet"

    def done_ids(self, study: str, *, include_errors: bool = True) -> set[str]:
        """Run ids with a part on disk (by file name; with include_errors=False, error parts are left out)."""
        done = set()
        if not self.runs_dir.is_dir():
            return done
        for cell in os.scandir(self.runs_dir):
            if not cell.is_dir() or cell.name.startswith("."):
                continue
            for part in os.scandir(cell.path):
                if part.name.endswith(".parquet") and not part.name.startswith("."):
                    done.add(f"{study}/{cell.name}/{part.name[:-len('.parquet')]}")
        if not include_errors and done:
            errors = self.error_ids()
            done -= errors
        return done

    def error_ids(self) -> set[str]:
        table = self.read_table(columns=["run_id", "outcome"])
        if table is None:
            return set()
        frame = table.to_pandas()
        return set(frame.loc[frame["outcome"] == "error", "run_id"])

    def write_row(self, row: dict[str, Any]) -> Path:
        """Write one run's part atomically (hidden temp file in the same folder, then os.replace)."""
        path = self.part_path(row["run_id"])
        path.parent.mkdir(parents=True, exist_ok=True)
        table = pa.Table.from_pylist([row], schema=SCHEMA)
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.stem}.", suffix=".tmp")
        try:
            with os.fdopen(fd, "wb") as handle:
                pq.write_table(table, handle)
            os.chmod(tmp, _FILE_MODE)
            os.replace(tmp, path)
        except BaseException:
            Path(tmp).unlink(missing_ok=True)
            raise
        return path

    def remove_stale_temp_files(self) -> int:
        """Delete temp files left by a killed writer (hidden names, never read as parts)."""
        count = 0
        if self.runs_dir.is_dir():
            for tmp in self.runs_dir.glob("*/.*.tmp"):
                tmp.unlink(missing_ok=True)
                count += 1
        return count

    def read_table(self, columns: list[str] | None = None) -> pa.Table | None:
        """All parts as one Arrow table (None if there are none). Hidden temp files are ignored."""
        import pyarrow.dataset as ds

        if not self.runs_dir.is_dir() or not any(self.runs_dir.glob("*/*.parquet")):
            return None
        dataset = ds.dataset(str(self.runs_dir), format="parquet", schema=SCHEMA, ignore_prefixes=[".", "_"])
        return dataset.to_table(columns=columns)


def _atomic_write_bytes(path: Path, data: bytes) -> None:
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as handle:
            handle.write(data)
        os.chmod(tmp, _FILE_MODE)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
