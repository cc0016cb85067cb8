"""One module per `pj` subcommand, each with ``register(subparsers)`` (argparse only, cheap) and
``run_command(args) -> int`` (imports what it needs), so `pj twin` never pays for importing MuJoCo."""

from __future__ import annotations

import dataclasses
import math
import os
from pathlib import Path


def default(cls, name: str):
    """The default of dataclass field `name`: an option's default is read from the dataclass that owns it."""
    for item in dataclasses.fields(cls):
        if item.name == name:
            return item.default
    raise AttributeError(f"{cls.__name__} has no field {name!r}")


def csv(values) -> str:
    """A tuple of defaults as the comma-separated text an option takes."""
    return ",".join(f"{v:g}" if isinstance(v, float) else str(v) for v in values)


def check_output_file(path: str | Path | None, option: str, *, overwrite: bool = True) -> None:
    """Refuse, before any work, an output file that could not be written (ValueError naming the option).

    Refused: a folder; a path under a file; a folder (or the nearest one that exists) not writable; an existing
    file not writable; with overwrite=False, any existing file. A missing parent folder is fine (it is made).
    """
    if path is None:
        return
    path = Path(path)
    if path.is_dir():
        raise ValueError(f"{option} {str(path)!r} is a folder; give a file name")
    if path.exists():
        if not overwrite:
            raise ValueError(f"{option} {str(path)!r} exists; pass --force to overwrite it")
        if not os.access(path, os.W_OK):
            raise ValueError(f"{option} {str(path)!r} is not writable")
        return
    parent = path.parent
    while not parent.exists() and parent != parent.parent:
        parent = parent.parent
    if not parent.is_dir():
        raise ValueError(f"{option} {str(path)!r}: {str(parent)!r} is a file, not a folder")
    if not os.access(parent, os.W_OK | os.X_OK):
        raise ValueError(f"{option} {str(path)!r}: the folder {str(parent)!r} is not writable")


def check_range(value, option: str, low: float, high: float, unit: str = "") -> None:
    """ValueError "{option} must be in [low, high] unit; got value" unless a finite number in that range."""
    ok = isinstance(value, int | float) and not isinstance(value, bool) and math.isfinite(value) \
        and low <= value <= high
    if not ok:
        raise ValueError(f"{option} must be a finite number in [{low:g}, {high:g}]{' ' + unit if unit else ''}; "
                         f"got {value!r}")


def add_controller_arguments(parser) -> None:
    """--controller and --controller-params (`pj compare`, `pj sweep`, `pj twin`, `pj study`)."""
    parser.add_argument("--controller", default=None, metavar="MODULE:CLASS",
                        help="a controller by import path, e.g. pj_core.reference:PathFollowing (default: "
                             "PreventJack with --params; the protocol: pj_core/protocol.py)")
    parser.add_argument("--controller-params", default=None, metavar="FILE.json",
                        help="keyword arguments for --controller's class, a JSON object")


def controller_spec(args):
    """The --controller named, imported and its --controller-params checked (one-line ValueError), or None."""
    if args.controller is None:
        if args.controller_params is not None:
            raise ValueError("--controller-params needs --controller")
        return None
    from pj_core.protocol import load_controller

    return load_controller(args.controller, args.controller_params)
