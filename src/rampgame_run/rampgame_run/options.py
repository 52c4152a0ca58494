"""The options of a run on the command line, shared by every subcommand that runs scenarios (run, sweep,
sensitivity, drive), and the value types of list options."""

from __future__ import annotations

import argparse
from pathlib import Path

from rampgame_cav.strategy import StrategyConfig
from rampgame_cav.strategy.registry import resolve_preset
from rampgame_run.run_config import GRAPHS, MODES, RunConfig
from sumo_bridge.scenario import ScenarioConfig


def add_run_arguments(parser: argparse.ArgumentParser, mode: str = "ros") -> None:
    """The options every run takes: mode, demand window, scenario, strategy, the graph's shape."""
    parser.add_argument("--mode", choices=MODES, default=mode, help="ros: the DDS graph (see --graph); "
                        f"direct: the scenario run (SUMO, radar, V2V) and the agents in this process (default {mode})")
    parser.add_argument("--duration", type=float, default=1800.0, help="demand window, s (default 1800)")
    parser.add_argument("--config", type=Path, help="scenario YAML (default: the calibrated scenario)")
    parser.add_argument("--strategy", default="game_theory", help="strategy: game_theory, fifo, the preset "
                        "game_theory_eco (game_theory with strategy.eco_weight 1), policy:FILE (a policy trained "
                        "with rampgame train) or package.module:Class (default game_theory)")
    parser.add_argument("--strategy-config", type=Path, help="strategy parameter YAML (default: the paper's "
                        "Table 3 and docs/algorithm.md)")
    parser.add_argument("--fleets", type=int, default=1, help="cav_fleet nodes (partitions) in ros mode (default 1)")
    parser.add_argument("--graph", choices=GRAPHS, default="processes", help="ros mode: processes, one process per "
                        "node as ros2 run starts them; composed, every node in one process on one executor, still "
                        "over DDS (default processes)")
    parser.add_argument("--markers", action="store_true", help="ros mode: publish the game as MarkerArray on "
                        "/game_markers (recorded in the bag)")


def config_from(args: argparse.Namespace, demand: float, penetration: float, seed: int, out: Path,
                strategy_name: str | None = None) -> RunConfig:
    """The run the options describe (with ``strategy_name`` instead of ``--strategy`` if given): the scenario
    and strategy files read once, this cell's values applied."""
    scenario = ScenarioConfig.from_yaml(args.config) if args.config else None
    strategy = StrategyConfig.from_yaml(args.strategy_config) if args.strategy_config else StrategyConfig()
    strategy_name, strategy = resolve_preset(strategy_name or args.strategy, strategy)
    return RunConfig.cell(demand, penetration, seed, out, args.duration, scenario, strategy=strategy,
                          strategy_name=strategy_name, mode=args.mode, bag=getattr(args, "bag", None),
                          fleets=args.fleets, graph=args.graph, markers=args.markers,
                          dashboard=getattr(args, "dashboard", False))


def floats(text: str) -> tuple[float, ...]:
    """Comma-separated numbers."""
    try:
        return tuple(float(v) for v in text.split(",") if v)
    except ValueError as error:
        raise argparse.ArgumentTypeError(f"expected comma-separated numbers, got {text!r}") from error


def ints(text: str) -> tuple[int, ...]:
    """Comma-separated integers."""
    try:
        return tuple(int(v) for v in text.split(",") if v)
    except ValueError as error:
        raise argparse.ArgumentTypeError(f"expected comma-separated integers, got {text!r}") from error


def names(text: str) -> tuple[str, ...]:
    """Comma-separated names."""
    return tuple(v.strip() for v in text.split(",") if v.strip())
