"""The ``rampgame`` command line."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path


def _smoke(args: argparse.Namespace) -> int:
    from rampgame_bringup.smoke import run_smoke

    result = run_smoke(Path(args.out), flow_veh_per_h=args.flow, duration=args.duration, seed=args.seed)
    print(f"smoke: {result.demanded} demanded, {result.inserted} inserted, {result.arrived} arrived, "
          f"{result.collisions} collisions, network empty at t = {result.sim_time:.2f} s")
    return 0 if result.arrived == result.demanded and result.collisions == 0 else 1


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of every subcommand."""
    parser = argparse.ArgumentParser(prog="rampgame", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)
    smoke = sub.add_parser("smoke", help="a short all-legacy SUMO scenario (checks the stack)")
    smoke.add_argument("--flow", type=float, default=1400.0, help="demand, veh/h (default 1400)")
    smoke.add_argument("--duration", type=float, default=120.0, help="demand window, s (default 120)")
    smoke.add_argument("--seed", type=int, default=1)
    smoke.add_argument("--out", default="results/smoke", help="output folder")
    smoke.set_defaults(handler=_smoke)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Entry point of the ``rampgame`` console script."""
    args = build_parser().parse_args(argv)
    return args.handler(args)


if __name__ == "__main__":
    sys.exit(main())
