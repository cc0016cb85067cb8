"""Studies at scale: the paper's experiments (sections 5.2, 5.4, 5.5) as batches of simulator runs.

    runs.py       one run: a `RunTask` (stable run id, cell, seed) -> one result row
    store.py      a study folder: manifest DIR/study.json, one Parquet part per finished run in DIR/runs/
    executors.py  where runs execute: in-process, stdlib process pool, or Dask (local cluster or scheduler)
    runner.py     submits the runs not yet on disk, writes each as it finishes, shows a progress bar
    studies.py    the designs and their defaults: swarm (5.5), avoid-jack (5.4), params (5.2), optimum picking
    stats.py      Wilson intervals, cluster-adjusted HAV shares, the paired (McNemar) comparison
    loading.py    a study folder read back;  tables.py  per-cell / per-run / per-HAV tables and their text
    paired.py     one study against another on the same scenarios
    report.py     `pj report`: the tables and figures of a study;  figures.py  the paper-like PNGs

pj_studies imports pj_core, numpy, pandas, pyarrow and tqdm; Dask only inside the Dask code path and
matplotlib only when figures are drawn. It never imports the application (pj_app).

Exported names (`from pj_studies import run_study, load_study`) are imported on first use, so that the `pj`
command reading `pj_studies.studies` for its defaults does not import the rest. A name is never a module's name.
ARCHITECTURE.md: an __init__ imports nothing of the project but pj_core.exports (lazy_exports).
"""

from __future__ import annotations

from pj_core.exports import lazy_exports

_EXPORTS = {
    "swarm_design": "pj_studies.studies",
    "avoid_jack_design": "pj_studies.studies",
    "params_design": "pj_studies.studies",
    "run_study": "pj_studies.runner",
    "load_study": "pj_studies.loading",
    "write_report": "pj_studies.report",
}
"""Exported name -> "module" or "module:attribute" of this package."""

__getattr__, __dir__, __all__ = lazy_exports(__name__, _EXPORTS)
