"""A benchmark run on an earlier commit and on this checkout, in turn, on the same machine in one call.

    .venv/bin/python benchmarks/before_after.py REV [--rounds 2] -- benchmarks/bench_scene.py [its options]

REV is checked out into a temporary git worktree (removed afterwards). The benchmark script is this
checkout's, so both sides are measured the same way; what differs is the code it imports (the tree is put
first on PYTHONPATH and is the working directory). A script that needs code REV does not have fails on the
before side: `--their-script` runs each tree's own copy instead. The two run in turn, alternating which goes
first (before, after; after, before; ...) for `--rounds` rounds, so that a drift of the machine's speed hits
both alike; each output is printed under its label, with the machine's load (benchmarks/machine.py) before
and after the call. Compare a figure across the rounds before reading a difference into it: on a shared
2-core machine one round can run twice as fast as the next.
"""

from __future__ import annotations

import argparse
import os
import signal
import subprocess
import sys
import tempfile
from pathlib import Path

from machine import Machine

ROOT = Path(__file__).resolve().parent.parent


def run(tree: Path, command: list[str], own_script: bool) -> str:
    """The benchmark's output, run with `tree`'s packages (and `tree`'s copy of the script if own_script)."""
    script = (tree if own_script else ROOT) / command[0]
    environment = {**os.environ, "PYTHONPATH": os.pathsep.join(filter(None, [str(tree),
                                                                             os.environ.get("PYTHONPATH")]))}
    done = subprocess.run([sys.executable, str(script), *command[1:]], cwd=tree, env=environment, text=True,
                          capture_output=True, check=False)
    if done.returncode:
        raise SystemExit(f"{command[0]} failed in {tree} (exit {done.returncode}):\n{done.stderr[-2000:]}")
    return done.stdout


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter,
                                     usage="%(prog)s REV [--rounds N] -- benchmarks/SCRIPT.py [its options]")
    parser.add_argument("rev", help="the earlier commit (any git revision)")
    parser.add_argument("--rounds", type=int, default=2)
    parser.add_argument("--their-script", action="store_true",
                        help="run each tree's own copy of the benchmark (default: this checkout's for both)")
    argv = sys.argv[1:]
    split = argv.index("--") if "--" in argv else len(argv)
    args, command = parser.parse_args(argv[:split]), argv[split + 1:]
    if not command or not (ROOT / command[0]).is_file():
        parser.error("give the benchmark after --, as a path from the repository root: -- benchmarks/bench_scene.py")
    if args.rounds < 1:
        parser.error(f"--rounds must be >= 1; got {args.rounds}")
    commit = subprocess.run(["git", "rev-parse", "--verify", "--short", f"{args.rev}^{{commit}}"], cwd=ROOT,
                            text=True, capture_output=True)
    if commit.returncode:
        parser.error(f"REV {args.rev!r} is not a revision of this repository")
    head = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, text=True, capture_output=True).stdout
    dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"], cwd=ROOT, text=True,
                           capture_output=True).stdout.strip()
    labels = {"before": f"before ({commit.stdout.strip()})",
              "after": f"after ({head.strip()}{' + uncommitted changes' if dirty else ''})"}
    machine = Machine()
    print(f"{' '.join(command)}; {args.rounds} rounds, in turn; before: {machine.line()}")
    with tempfile.TemporaryDirectory() as folder:
        before = Path(folder) / "before"
        subprocess.run(["git", "worktree", "add", "--detach", "--quiet", str(before), args.rev], cwd=ROOT, check=True)
        signal.signal(signal.SIGTERM, lambda *_: sys.exit(143))  # a kill still removes the worktree
        try:
            for round_ in range(1, args.rounds + 1):
                sides = [("before", before), ("after", ROOT)]
                for side, tree in sides if round_ % 2 else sides[::-1]:
                    print(f"\n=== round {round_}, {labels[side]} ===", flush=True)
                    print(run(tree, command, args.their_script), end="", flush=True)
        finally:
            subprocess.run(["git", "worktree", "remove", "--force", str(before)], cwd=ROOT, check=False)
            subprocess.run(["git", "worktree", "prune"], cwd=ROOT, check=False)
    print(f"\nafter: {machine.line()}")


if __name__ == "__main__":
    main()
