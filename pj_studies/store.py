"""A study folder on disk: its manifest and one Parquet part per finished run.

    DIR/study.json                 {"study": name, "design": {...}, "runs": R, "format": 1}
    DIR/runs/<cell>/seedNNNNN.parquet   one row (`SCHEMA`), written to a hidden temp file, read back and
                                   checked, then os.replace'd: a part is complete or absent, even after SIGKILL
    DIR/quarantine/<cell>/...      parts that failed the check on resume (log.txt: one line each, why)
    DIR/.study.lock, .study.lock-info.json   the lock of the instance working on the folder (`locked`)
    DIR/report/                    what `pj report DIR` writes

The run id of a part is ``<study>/<cell>/<file stem>``. A part counts as done only once it has been read
back whole: it opens as Parquet, has exactly `SCHEMA`, one row, a known outcome, and the run id its file
name says (`check_part`). A part that fails is not done: `verify` moves it to DIR/quarantine/ with a
one-line reason and the runner redoes its run; `read_table` leaves it out and lists it in `bad_parts`.
Each part is read once per process (a cache keyed by size and mtime), so resuming 15,000 parts costs
about 20 s once. Finished runs are written by the process that submitted them (the client), so workers on
a cluster need no shared filesystem.
"""

from __future__ import annotations

import json
import os
import shutil
import socket
import sys
import tempfile
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pyarrow as pa
import pyarrow.parquet as pq

from pj_core.checks import strict_json
from pj_core.params import without_retired

MANIFEST = "study.json"
RUNS = "runs"
QUARANTINE = "quarantine"
LOCK = ".study.lock"
LOCK_INFO = ".study.lock-info.json"
FORMAT = 1
OUTCOMES = ("success", "deadlock", "livelock", "error")
STALE_TEMP_AGE_S = 3600.0
"""A temp file whose writer cannot be asked (another host, or an old name without a pid) is deleted at
start-up only when it is older than this [s]; one of a live process on this host never is."""
HOST = socket.gethostname().replace(".", "-") or "host"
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


class StudyLocked(ValueError):
    """Another instance works on the study folder (a ValueError: `pj study` exits with status 2)."""


@dataclass(frozen=True)
class BadPart:
    """A part that failed `check_part`: where it is (relative to the study folder) and why."""

    path: Path
    reason: str

    def __str__(self) -> str:
        return f"{self.path}: {self.reason}"


class StudyStore:
    """Reads and writes one study folder."""

    def __init__(self, root: str | Path, schema: pa.Schema | None = None, outcomes: tuple[str, ...] = OUTCOMES,
                 added: frozenset[str] = frozenset()):
        """schema / outcomes: what a part must hold (default `SCHEMA` and `OUTCOMES`; a design that writes other
        rows, the validation study, names its own: `store_for`); added: columns of the schema that parts written
        before them lack (they read as nulls)."""
        self.root = Path(root)
        self.schema = SCHEMA if schema is None else schema
        self.outcomes = tuple(outcomes)
        self.added = frozenset(added)
        self.runs_dir = self.root / RUNS
        self.bad_parts: list[BadPart] = []
        """The parts the last scan (`done_ids`, `read_table`, `verify`) found bad and left out."""
        self._checked: dict[Path, tuple[tuple[int, int], str, pa.Table | None, str | None]] = {}
        """path -> ((size, mtime_ns), study, the part's table if good, the reason if bad)."""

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
        design = json.loads(json.dumps(strict_json(design), allow_nan=False))  # tuples -> lists, as read back
        old = self.read_manifest()
        if old is not None:
            old = {**old, "design": without_retired(old.get("design", {}))}  # written before a field was retired
            if old.get("study") != study:
                raise ValueError(f"{str(self.root)!r} holds a {old.get('study')!r} study, not {study!r}; "
                                 "use another --out")
            if old.get("design") != design:
                keys = sorted(k for k in set(design) | set(old.get("design", {}))
                              if design.get(k) != old.get("design", {}).get(k))
                raise ValueError(f"{str(self.root)!r} holds a {study!r} study with a different design "
                                 f"(differs in: {', '.join(keys)}); use the same options or another --out")
        manifest = {"study": study, "design": design, "runs": runs, "format": FORMAT}
        text = json.dumps(strict_json(manifest), indent=2, allow_nan=False)
        _atomic_write_bytes(self.root / MANIFEST, (text + "\n").encode())

    # --- parts ---------------------------------------------------------------------------------

    def part_path(self, run_id: str) -> Path:
        _, cell, stem = run_id.split("/")
        return self.runs_dir / cell / f"{stem}.parquet"

    def _part_files(self) -> Iterator[tuple[str, Path]]:
        """(cell, path) of every part file under runs/ (hidden names and other files are not parts)."""
        if not self.runs_dir.is_dir():
            return
        for cell in sorted(os.scandir(self.runs_dir), key=lambda entry: entry.name):
            if not cell.is_dir() or cell.name.startswith("."):
                continue
            for part in sorted(os.scandir(cell.path), key=lambda entry: entry.name):
                if part.name.endswith(".parquet") and not part.name.startswith(".") and part.is_file():
                    yield cell.name, Path(part.path)

    def _scan(self, study: str) -> list[tuple[str, pa.Table]]:
        """(run id, table) of every good part; the bad ones go to `bad_parts`. Each file is read once."""
        good, self.bad_parts = [], []
        for cell, path in self._part_files():
            try:
                stat = path.stat()
            except FileNotFoundError:
                continue
            key = (stat.st_size, stat.st_mtime_ns)
            cached = self._checked.get(path)
            if cached is None or cached[0] != key or cached[1] != study:
                table, reason = _read_part(path, f"{study}/{cell}/{path.stem}", self.schema, self.outcomes,
                                           self.added)
                cached = (key, study, table, reason)
                self._checked[path] = cached
            _, _, table, reason = cached
            if reason is None:
                good.append((f"{study}/{cell}/{path.stem}", table))
            else:
                self.bad_parts.append(BadPart(path.relative_to(self.root), reason))
        return good

    def check_part(self, path: str | Path, run_id: str) -> str | None:
        """Why the part at `path` cannot count as run `run_id` (None: it can); see the module docstring."""
        return _read_part(Path(path), run_id, self.schema, self.outcomes, self.added)[1]

    def done_ids(self, study: str, *, include_errors: bool = True) -> set[str]:
        """Run ids with a good part on disk (with include_errors=False, error parts are left out).

        A part that fails `check_part` is not done (it is listed in `bad_parts`; `verify` quarantines it).
        """
        good = self._scan(study)
        if include_errors:
            return {run_id for run_id, _ in good}
        return {run_id for run_id, table in good if table.column("outcome")[0].as_py() != "error"}

    def verify(self, study: str, log: Callable[[str], None] = print) -> list[BadPart]:
        """Check every part; move each bad one to DIR/quarantine/ (one line each to `log` and to
        quarantine/log.txt, saying why) so that its run is redone. Returns the parts moved."""
        self._scan(study)
        moved = list(self.bad_parts)
        for bad in moved:
            target = self.quarantine(bad)
            log(f"quarantined {bad.path}: {bad.reason}; moved to {target.relative_to(self.root)}, "
                "its run will be redone")
        self.bad_parts = []
        return moved

    def quarantine(self, bad: BadPart) -> Path:
        """Move one bad part to DIR/quarantine/<cell>/ (never over an earlier one) and log why."""
        source = self.root / bad.path
        folder = self.root / QUARANTINE / source.parent.name
        folder.mkdir(parents=True, exist_ok=True)
        target, k = folder / source.name, 1
        while target.exists():
            target, k = folder / f"{source.name}.{k}", k + 1
        shutil.move(source, target)
        self._checked.pop(source, None)
        stamp = time.strftime("%Y-%m-%dT%H:%M:%S%z")
        with open(self.root / QUARANTINE / "log.txt", "a", encoding="utf-8") as handle:
            handle.write(f"{stamp} {bad.path} -> {target.relative_to(self.root)}: {bad.reason}\n")
        return target

    def write_row(self, row: dict[str, Any]) -> Path:
        """Write one run's part atomically: a hidden temp file in the same folder (named after this host
        and pid, see `remove_stale_temp_files`), read back and checked, then os.replace'd."""
        path = self.part_path(row["run_id"])
        path.parent.mkdir(parents=True, exist_ok=True)
        table = pa.Table.from_pylist([row], schema=self.schema)
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.stem}.{HOST}.{os.getpid()}.", suffix=".tmp")
        try:
            with os.fdopen(fd, "wb") as handle:
                pq.write_table(table, handle)
            os.chmod(tmp, _FILE_MODE)
            written, reason = _read_part(Path(tmp), row["run_id"], self.schema, self.outcomes)
            if reason is not None:
                raise OSError(f"the part written for {row['run_id']!r} does not read back: {reason}")
            os.replace(tmp, path)
        except BaseException:
            Path(tmp).unlink(missing_ok=True)
            raise
        stat = path.stat()
        study = row["run_id"].split("/")[0]
        self._checked[path] = ((stat.st_size, stat.st_mtime_ns), study, written, None)
        return path

    def remove_stale_temp_files(self) -> int:
        """Delete temp files left by killed writers (hidden names, never read as parts).

        A temp file names its writer (``.seedNNNNN.<host>.<pid>.XXXX.tmp``): one of a process still alive
        on this host is never touched; one of another host, or with an older name, only when older than
        `STALE_TEMP_AGE_S`.
        """
        count = 0
        if self.runs_dir.is_dir():
            now = time.time()
            for tmp in self.runs_dir.glob("*/.*.tmp"):
                parts = tmp.name.split(".")  # ['', stem, host, pid, random, 'tmp']
                if len(parts) == 6 and parts[2] == HOST and parts[3].isdigit():
                    if _process_alive(int(parts[3])):
                        continue
                else:
                    try:
                        if now - tmp.stat().st_mtime < STALE_TEMP_AGE_S:
                            continue
                    except FileNotFoundError:
                        continue
                tmp.unlink(missing_ok=True)
                count += 1
        return count

    def read_table(self, columns: list[str] | None = None, study: str | None = None) -> pa.Table | None:
        """All good parts as one Arrow table (None if there are none); bad ones are left out and listed in
        `bad_parts`. study: the run ids' prefix (default: the manifest's)."""
        if study is None:
            manifest = self.read_manifest()
            study = manifest.get("study", "") if isinstance(manifest, dict) else ""
        good = self._scan(study)
        if not good:
            return None
        table = pa.concat_tables([table for _, table in good])
        return table.select(columns) if columns is not None else table

    # --- the lock ----------------------------------------------------------------------------------

    def lock_holder(self) -> str:
        """Who holds the folder's lock, from its lock-info file (pid, host, start time, command)."""
        try:
            info = json.loads((self.root / LOCK_INFO).read_text(encoding="utf-8"))
            return (f"pid {info['pid']} on {info['host']} since {info['started']} "
                    f"({' '.join(info.get('command', [])) or 'unknown command'})")
        except (OSError, ValueError, KeyError, TypeError):
            return "another process (it has not written its lock info yet)"

    @contextmanager
    def locked(self, *, wait: bool = False, log: Callable[[str], None] = print) -> Iterator[None]:
        """Hold the folder's lock (filelock, released by the OS even after SIGKILL) while the block runs.

        Held by another process: StudyLocked naming the holder, or with wait=True, a line to `log` and a
        wait until it is free. The holder writes DIR/.study.lock-info.json (pid, host, start, command).
        """
        from filelock import FileLock, Timeout

        lock = FileLock(str(self.root / LOCK), thread_local=False)
        try:
            lock.acquire(timeout=0)
        except Timeout:
            holder = self.lock_holder()
            if not wait:
                raise StudyLocked(f"study folder {str(self.root)!r} is in use by {holder}; wait for it to finish "
                                  "or pass --wait") from None
            log(f"waiting for {holder} to release {self.root}")
            lock.acquire()
        try:
            info = {"pid": os.getpid(), "host": socket.gethostname(),
                    "started": time.strftime("%Y-%m-%dT%H:%M:%S%z"), "command": list(sys.argv)}
            _atomic_write_bytes(self.root / LOCK_INFO, (json.dumps(info) + "\n").encode())
            yield
        finally:
            (self.root / LOCK_INFO).unlink(missing_ok=True)
            lock.release()


def store_for(design, root: str | Path) -> StudyStore:
    """The store of `design`'s folder, with the design's row schema and outcomes (`schema`, `outcomes` attributes;
    the twin studies' `SCHEMA` and `OUTCOMES` where it has none)."""
    return StudyStore(root, getattr(design, "schema", None), getattr(design, "outcomes", OUTCOMES),
                      getattr(design, "added_columns", frozenset()))


def _read_part(path: Path, run_id: str, schema: pa.Schema = SCHEMA, outcomes: tuple[str, ...] = OUTCOMES,
               added: frozenset[str] = frozenset()) -> tuple[pa.Table | None, str | None]:
    """(table, None) if the part at `path` is good for `run_id`, else (None, the reason in a few words). A part
    without some of the `added` columns (written before them) gets them as nulls."""
    try:
        table = pq.ParquetFile(path).read()
    except (OSError, pa.ArrowException) as error:
        first = (str(error).strip().splitlines() or [type(error).__name__])[0]
        return None, f"unreadable ({first})"
    missing = {name for name in schema.names if name not in table.schema.names}
    if missing and missing <= added and set(table.schema.names) <= set(schema.names):
        table = pa.table({name: table.column(name) if name in table.schema.names
                          else pa.nulls(table.num_rows, schema.field(name).type) for name in schema.names})
    if not table.schema.equals(schema, check_metadata=False):
        theirs = {f.name: f.type for f in table.schema}
        differ = [name for name in schema.names if theirs.get(name) != schema.field(name).type]
        extra = [name for name in theirs if name not in schema.names]
        return None, ("wrong schema (" + "; ".join(filter(None, [
            f"missing or other type: {', '.join(differ[:4])}{' ...' if len(differ) > 4 else ''}" if differ else "",
            f"unknown columns: {', '.join(extra[:4])}" if extra else ""])) + ")")
    if table.num_rows != 1:
        return None, f"holds {table.num_rows} rows, not 1"
    found = table.column("run_id")[0].as_py()
    if found != run_id:
        return None, f"holds run {found!r}, not {run_id!r} as its file name says"
    outcome = table.column("outcome")[0].as_py()
    if outcome not in outcomes:
        return None, f"outcome {outcome!r} is none of {', '.join(outcomes)}"
    return table, None


def _process_alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # alive, someone else's
        return True
    except OverflowError:
        return False
    return True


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

