"""How many option flags each `pj` subcommand has (argparse over `pj_app.cli.build_parser()`).

    PYTHONPATH=. .venv/bin/python tools/cli_flags.py            # one line per subcommand, then the total
    PYTHONPATH=. .venv/bin/python tools/cli_flags.py --names    # with the flags themselves

A flag is an option action (one with option strings) other than --help; its aliases count once. The study
subcommands count per study (`study swarm`, ...), with the options they share.
"""

from __future__ import annotations

import argparse
import sys


def subcommands(parser: argparse.ArgumentParser) -> dict[str, argparse.ArgumentParser]:
    """The parser's subcommands by name (none: {})."""
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            return dict(action.choices)
    return {}


def flags(parser: argparse.ArgumentParser) -> list[str]:
    """Each option flag's first long name, in the order --help lists them."""
    return [max(action.option_strings, key=len) for action in parser._actions
            if action.option_strings and not isinstance(action, argparse._HelpAction)]


def counts(parser: argparse.ArgumentParser) -> dict[str, list[str]]:
    """Subcommand ("study swarm" for a nested one) -> its flags."""
    out = {}
    for name, sub in subcommands(parser).items():
        nested = subcommands(sub)
        for inner, leaf in (nested.items() if nested else [(None, sub)]):
            out[f"{name} {inner}" if inner else name] = flags(leaf)
    return out


def main(argv: list[str] | None = None) -> int:
    options = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    options.add_argument("--names", action="store_true", help="list each subcommand's flags")
    args = options.parse_args(argv)
    from pj_app.cli import build_parser

    table = counts(build_parser())
    width = max(len(name) for name in table)
    for name, names in table.items():
        print(f"{name:<{width}} {len(names):>3}" + (f"  {' '.join(names)}" if args.names else ""))
    print(f"{'total':<{width}} {sum(len(names) for names in table.values()):>3} over {len(table)} subcommands")
    return 0


if __name__ == "__main__":
    sys.exit(main())
