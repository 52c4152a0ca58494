"""The ``rampgame`` command line: a parser over the subcommands of each package, in one table.

Each subcommand lives with its job: a run's (``run``, ``launch``, ``drive``, ``smoke``) in rampgame_run, the
experiments' (``sweep``, ``sensitivity``, ``report``, ``compare``, ``analyze``, ``view``, ``safety``) in
rampgame_experiments, the learning bench's (``train``) in rampgame_learning. Exit codes: 0 success, 1 a run
failed, 2 bad input (the message names the field and the allowed range; nothing is written).
"""

from __future__ import annotations

import argparse
import sys

from rampgame_experiments import commands as experiments
from rampgame_learning import commands as learning
from rampgame_run import commands as run
from rampgame_run.commands import guarded

SUBCOMMANDS = {  # name -> what adds it (its options and handler), in the order of the help
    "run": run.add_run,
    "sweep": experiments.add_sweep,
    "sensitivity": experiments.add_sensitivity,
    "train": learning.add_train,
    "launch": run.add_launch,
    "report": experiments.add_report,
    "compare": experiments.add_compare,
    "analyze": experiments.add_analyze,
    "view": experiments.add_view,
    "drive": run.add_drive,
    "safety": experiments.add_safety,
    "smoke": run.add_smoke,
}


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of every subcommand."""
    parser = argparse.ArgumentParser(prog="rampgame", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True)
    for add in SUBCOMMANDS.values():
        add(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Entry point of the ``rampgame`` console script."""
    args = build_parser().parse_args(argv)
    return guarded(args.handler, args)


if __name__ == "__main__":
    sys.exit(main())
