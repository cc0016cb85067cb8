"""`pj report`: tables and figures of a study folder made by `pj study` (pj_studies.report).

    pj report DIR                 print the per-cell table; write DIR/report/{cells,runs,havs}.* and PNGs
    pj report DIR --out FOLDER    write them elsewhere
    pj report DIR --no-figures    tables only
"""

from __future__ import annotations

import argparse


def register(subparsers) -> None:
    parser = subparsers.add_parser("report", help="tables and figures of a study folder",
                                   description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("dir", metavar="DIR", help="a study folder (holds study.json and runs/)")
    parser.add_argument("--out", metavar="FOLDER", help="where to write tables and figures (default DIR/report)")
    parser.add_argument("--no-figures", action="store_true", help="write the tables only")
    parser.set_defaults(run=run_command)


def run_command(args) -> int:
    from pj_studies.report import write_report

    report = write_report(args.dir, args.out, figures=not args.no_figures)
    print(report.text)
    return 0
