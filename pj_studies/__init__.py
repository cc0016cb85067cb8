"""Studies at scale: the paper's experiments (sections 5.2, 5.4, 5.5) as batches of kinematic-twin runs.

    runs.py       one run: a `RunTask` (stable run id, cell, seed) -> one result row
    store.py      a study folder: manifest DIR/study.json, one Parquet part per finished run in DIR/runs/
    executors.py  where runs execute: in-process, stdlib process pool, or Dask (local cluster or scheduler)
    runner.py     submits the runs not yet on disk, writes each as it finishes, shows a progress bar
    studies.py    the designs: swarm (5.5), avoid-jack (5.4), params (5.2) and its optimum picking
    report.py     tables per cell with confidence intervals; figures.py the paper-like PNGs

pj_studies imports pj_core, numpy, pandas, pyarrow and tqdm; Dask only inside the Dask code path and
matplotlib only when figures are drawn.
"""
