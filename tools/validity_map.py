"""The validity map on one page, from one `pj study validity` folder per parameter (docs/validation.md).

    PYTHONPATH=. python tools/validity_map.py DIR [DIR ...] --out docs/figures/validity_map.png

Each DIR is a validity study (`pj study validity --parameter NAME --out DIR`); the figure has a row per
parameter (pj_studies.validation_report.validity_overview) and the trust sentences are printed below it.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("folders", nargs="+", type=Path)
    parser.add_argument("--out", type=Path, default=Path("docs/figures/validity_map.png"))
    args = parser.parse_args(argv)
    from pj_studies.loading import load_study
    from pj_studies.validation_report import hav_divergence, trust_sentences, validity_overview, validity_table

    tables = {}
    for folder in args.folders:
        data = load_study(folder)
        if data.study != "validity":
            parser.error(f"{folder}: a {data.study} study, not a validity study")
        parameter = data.design.parameter
        tables[parameter] = validity_table(data.runs, hav_divergence(data.runs))
        print(f"{parameter}: {len(data.runs)} of {data.expected} runs")
        for sentence in trust_sentences(tables[parameter], parameter):
            print("  " + sentence)
    validity_overview(tables).savefig(args.out)
    print(f"written: {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
