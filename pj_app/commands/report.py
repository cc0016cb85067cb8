"""`pj report`: tables and figures of a study folder made by `pj study` (pj_studies.report).

    pj report DIR                 print the per-cell table; write DIR/report/{cells,runs,havs}.* and PNGs
    pj report DIR --out FOLDER    write them elsewhere
    pj report DIR --no-figures    tables only
    pj report DIR --against REF   also compare with the study in REF on the same scenarios (same cells and
                                  seeds, e.g. --params tuned against baseline): fixed, broke, McNemar p
"""

from __future__ import annotations

import argparse


def register(subparsers) -> None:
    parser = subparsers.add_parser("report", help="tables and figures of a study folder",
                                   description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("dir", metavar="DIR", help="a study folder (holds study.json and runs/)")
    parser.add_argument("--out", metavar="FOLDER", help="where to write tables and figures (default DIR/report)")
    parser.add_argument("--no-figures", action="store_true", help="write the tables only")
    parser.add_argument("--against", metavar="REF",
                        help="a reference study folder with the same cells and seeds: compare scenario by scenario")
    parser.add_argument("--margin", type=float, default=None, metavar="SHARE",
                        help="a validation study's equivalence margin, as a share (default "
                             "pj_studies.verdicts.MARGIN = 0.05: a twin's share transfers when its difference to "
                             "physics is within ±5 points)")
    parser.set_defaults(run=run_command)


def run_command(args) -> int:
    from pj_studies.report import write_report

    if args.margin is not None:
        from pj_app.commands import check_range

        check_range(args.margin, "--margin", 0.001, 0.5, "(a share: 0.05 is ±5 points)")
    report = write_report(args.dir, args.out, figures=not args.no_figures, margin=args.margin)
    print(report.text)
    if args.against:
        from pj_studies.paired import compare_studies, format_paired

        table = compare_studies(args.dir, args.against)
        path = report.out / "against.csv"
        table.to_csv(path, index=False)
        print(f"\nAgainst {args.against}, scenario by scenario (fixed = the reference failed, this study "
              f"completed; broke = the reverse):\n{format_paired(table)}\nWritten: {path}")
    return 0
