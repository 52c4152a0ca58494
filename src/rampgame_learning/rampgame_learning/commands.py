"""The learning bench's subcommand: ``rampgame train`` (an ``add_*`` for the ``rampgame`` command's table,
rampgame_bringup.cli, and its handler)."""

from __future__ import annotations

import argparse
import dataclasses
import os
from pathlib import Path

from rampgame_cav.strategy import StrategyConfig
from rampgame_run.options import floats, ints
from sumo_bridge.scenario import ScenarioConfig


def _train(args: argparse.Namespace) -> int:
    from rampgame_learning.merging_env import EnvConfig
    from rampgame_learning.training import TrainConfig, train

    if args.jobs < 1:
        raise ValueError(f"--jobs must be >= 1, got {args.jobs}")
    if args.out.suffix != ".npz":
        raise ValueError(f"--out must name a .npz policy file, got {str(args.out)!r}")
    scenario = ScenarioConfig.from_yaml(args.config) if args.config else ScenarioConfig()
    strategy = StrategyConfig.from_yaml(args.strategy_config) if args.strategy_config else StrategyConfig()
    env = EnvConfig(demand=args.demand, duration=args.duration, end_time=args.end_time, scenario=scenario,
                    strategy=strategy)
    config = TrainConfig(seed=args.seed, generations=args.generations, population=args.population, elite=args.elite,
                         hidden=args.hidden, penetrations=args.penetrations, env=env)
    for penetration in config.penetrations:  # every episode's scenario checked before the search starts
        dataclasses.replace(env, penetration=penetration).scenario_for(args.seed)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    network = train(config, args.jobs, args.out.with_suffix(".csv"))
    network.provenance["command"] = (
        f"rampgame train --out {args.out} --seed {args.seed} --generations {args.generations} --population "
        f"{args.population} --elite {args.elite} --hidden {','.join(map(str, args.hidden))} --demand {args.demand:g} "
        f"--penetrations {','.join(f'{p:g}' for p in args.penetrations)} --duration {args.duration:g} "
        f"--end-time {args.end_time:g}"
        + (f" --config {args.config}" if args.config else "")
        + (f" --strategy-config {args.strategy_config}" if args.strategy_config else ""))
    network.save(args.out)
    print(f"policy written to {args.out} (history: {args.out.with_suffix('.csv')}); run it with "
          f"--strategy policy:{args.out}")
    return 0


def add_train(sub) -> None:
    """``rampgame train``: train a policy for --strategy policy:FILE."""
    from rampgame_learning.training import TRAINING_DURATION, TRAINING_END_TIME, TrainConfig

    learn = sub.add_parser("train", help="train a policy for --strategy policy:FILE with the cross-entropy method "
                           "on the PettingZoo environment (docs/learning.md)")
    learn.add_argument("--out", type=Path, required=True, help="the policy file to write (.npz; the per-generation "
                       "history beside it as .csv)")
    learn.add_argument("--seed", type=int, default=TrainConfig.seed,
                       help=f"the search's seed (default {TrainConfig.seed})")
    learn.add_argument("--generations", type=int, default=TrainConfig.generations,
                       help=f"generations (default {TrainConfig.generations})")
    learn.add_argument("--population", type=int, default=TrainConfig.population,
                       help=f"candidates per generation (default {TrainConfig.population})")
    learn.add_argument("--elite", type=int, default=TrainConfig.elite,
                       help=f"the best candidates the next mean is made of (default {TrainConfig.elite})")
    learn.add_argument("--hidden", type=ints, default=TrainConfig.hidden, help="hidden layer widths, comma-separated "
                       f"(default {','.join(map(str, TrainConfig.hidden))})")
    learn.add_argument("--demand", type=float, default=3400.0, help="the episodes' demand, veh/h (default 3400)")
    learn.add_argument("--penetrations", type=floats, default=TrainConfig.penetrations, help="one episode per CAV "
                       f"share per candidate (default {','.join(f'{p:g}' for p in TrainConfig.penetrations)})")
    learn.add_argument("--duration", type=float, default=TRAINING_DURATION,
                       help=f"the episodes' demand window, s (default {TRAINING_DURATION:g})")
    learn.add_argument("--end-time", type=float, default=TRAINING_END_TIME, help="an episode ends at this "
                       f"simulated time at the latest, s (0: when the network is empty; default {TRAINING_END_TIME:g})")
    learn.add_argument("--config", type=Path, help="scenario YAML (default: the calibrated scenario)")
    learn.add_argument("--strategy-config", type=Path, help="strategy parameter YAML: the safety filter's")
    learn.add_argument("--jobs", type=int, default=os.cpu_count() or 1, help="parallel episodes (default: cores)")
    learn.set_defaults(handler=_train)
