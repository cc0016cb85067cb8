"""`pj`: the testbed's command line.

Each subcommand lives in its own module under `pj_app.commands` with two functions,
``register(subparsers)`` (cheap: argparse and the parameter dataclasses) and ``run_command(args) -> int``
(imports what it needs), so `pj twin` never pays for importing MuJoCo or Rerun it does not use.

Errors from bad input (ValueError, FileNotFoundError) are printed as one line, ``pj <cmd>: error: ...``,
with exit status 2; anything else is a bug and keeps its traceback. A closed output pipe (``pj twin | head``)
ends the command quietly.
"""

from __future__ import annotations

import argparse
import importlib
import os
import sys

import pj_kernels

COMMANDS = ("twin", "mjcf", "identify", "view", "compare", "sweep", "swept_path", "study", "report")
"""Subcommand modules, in the order `pj --help` lists them."""


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="pj", description="Prevent-Jack testbed: kinematic twin and MuJoCo physics.")
    parser.add_argument("--version", action="version", version=f"%(prog)s {version()}")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for name in COMMANDS:
        module = importlib.import_module(f"pj_app.commands.{name}")
        module.register(sub)
    return parser


def version() -> str:
    """The installed package's version (pyproject.toml)."""
    from importlib.metadata import PackageNotFoundError
    from importlib.metadata import version as package_version

    try:
        return package_version("prevent-jack-testbed")
    except PackageNotFoundError:
        return "unknown (not installed)"


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    pj_kernels.install()  # the compiled kernels into pj_core's seam (PJ_KERNELS still picks the path)
    try:
        code = int(args.run(args) or 0)
        sys.stdout.flush()
        return code
    except BrokenPipeError:
        # The reader went away (`| head`): stop quietly; point stdout at /dev/null so that Python's own flush
        # at exit does not fail again.
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 0
    except (ValueError, FileNotFoundError, PermissionError, NotADirectoryError) as error:
        message = " ".join(str(error).split())
        print(f"pj {args.command}: error: {message}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
