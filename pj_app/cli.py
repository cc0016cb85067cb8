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

COMMANDS = ("twin", "mjcf", "identify", "view", "compare", "swept_path", "study", "report")
"""Subcommand modules, in the order `pj --help` lists them."""

RETIRED = {
    ("sweep", None): "`pj sweep` is `pj compare` with list-valued limits now: e.g. pj compare --acceleration "
                     "0.5,1,2,4,inf --out DIR writes sweep.parquet",
    ("compare", "--accel"): "--accel is --acceleration now (the field it sets, m/s²; a list runs a sweep)",
    ("compare", "--steer-rate"): "--steer-rate is --steering-rate now, in rad/s (35°/s = 0.611 rad/s; a list "
                                 "runs a sweep)",
    ("swept-path", "--presets"): "--presets is --vehicles now (vehicle presets; --params names a controller preset)",
    ("validate", "--presets"): "--presets is --params now (controller presets, comma-separated)",
    ("validity", "--presets"): "--presets is --params now (controller presets, comma-separated)",
    ("params", "--preset-out"): "--preset-out is --params-out now (the tuned controller preset's file)",
    ("mjcf", "--preset"): "--preset is --vehicle now (a vehicle preset; --params names a controller preset)",
    ("identify", "--preset"): "--preset is --vehicles now (comma-separated vehicle presets)",
}
"""(subcommand, option or None for the subcommand itself) -> what replaced it: the one-line error a renamed option
or command gets, instead of argparse's "unrecognized arguments"."""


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


def retired(argv: list[str]) -> tuple[str, str] | None:
    """(command, message) for a command or option that was renamed (RETIRED), else None."""
    words = [word for word in argv if not word.startswith("-")][:2]
    if not words:
        return None
    commands = words if words[0] == "study" else words[:1]
    options = {word.split("=", 1)[0] for word in argv if word.startswith("--")}
    for command in commands:
        for (name, option), message in RETIRED.items():
            if name == command and (option is None or option in options):
                return " ".join(words if words[0] == "study" else words[:1]), message
    return None


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else list(argv)
    renamed = retired(argv)
    if renamed is not None:
        print(f"pj {renamed[0]}: error: {renamed[1]}", file=sys.stderr)
        return 2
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
