"""The scenario options every benchmark of one cell takes, written once: ``--demand``, ``--penetration``,
``--duration`` (the congested cell by default, seed 1 in every benchmark)."""

from __future__ import annotations

import argparse


def add_cell_arguments(parser: argparse.ArgumentParser, duration: float = 300.0, penetration: float = 1.0,
                       demand: float = 3400.0) -> None:
    """Add the cell's demand (veh/h), CAV share and demand window (s), with these defaults."""
    parser.add_argument("--demand", type=float, default=demand, help=f"veh/h (default {demand:g})")
    parser.add_argument("--penetration", type=float, default=penetration,
                        help=f"CAV share, 0..1 (default {penetration:g})")
    parser.add_argument("--duration", type=float, default=duration, help=f"demand window, s (default {duration:g})")
