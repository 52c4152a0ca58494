"""The learning bench's subcommand: ``rampgame train`` (an ``add_*`` for the ``rampgame`` command's table,
rampgame_bringup.cli, and its handler)."""

from __future__ import annotations

import argparse
import dataclasses
import os
from pathlib import Path

from rampgame_cav.strategy import StrategyConfig
from rampgame_cav.strategy.network import PolicyNetwork
from rampgame_run.options import floats, ints
from sumo_bridge.scenario import ScenarioConfig


def _train(args: argparse.Namespace) -> int:
    if args.jobs < 1:
        raise ValueError(f"--jobs must be >= 1, got {args.jobs}")
    if args.out.suffix != ".npz":
        raise ValueError(f"--out must name a .npz policy file, got {str(args.out)!r}")
    scenario = ScenarioConfig.from_yaml(args.config) if args.config else ScenarioConfig()
    strategy = StrategyConfig.from_yaml(args.strategy_config) if args.strategy_config else StrategyConfig()
    trainer = _train_moves if args.actions == "moves" else _train_continuous
    network, command, written = trainer(args, scenario, strategy)
    network.provenance["command"] = command + (f" --config {args.config}" if args.config else "") + (
        f" --strategy-config {args.strategy_config}" if args.strategy_config else "")
    network.save(args.out)
    print(f"policy written to {args.out} ({written}); run it with --strategy policy:{args.out}")
    return 0


def _train_continuous(args: argparse.Namespace, scenario: ScenarioConfig,
                      strategy: StrategyConfig) -> tuple[PolicyNetwork, str, str]:
    """The cross-entropy search over the continuous action (rampgame_learning.training): the policy, the command
    that makes it, what else was written."""
    from rampgame_learning.merging_env import EnvConfig
    from rampgame_learning.training import TRAINING_DURATION, TRAINING_END_TIME, TrainConfig, train

    _refuse_others(args, "continuous", MOVES_ONLY)
    duration = TRAINING_DURATION if args.duration is None else args.duration
    end_time = TRAINING_END_TIME if args.end_time is None else args.end_time
    demand = _or(args.demand, CONTINUOUS_DEMAND)
    env = EnvConfig(demand=demand, duration=duration, end_time=end_time, scenario=scenario, strategy=strategy)
    config = TrainConfig(seed=args.seed, generations=_or(args.generations, TrainConfig.generations),
                         population=_or(args.population, TrainConfig.population),
                         elite=_or(args.elite, TrainConfig.elite), hidden=_or(args.hidden, TrainConfig.hidden),
                         penetrations=_or(args.penetrations, TrainConfig.penetrations), env=env)
    _check_scenarios(env, config.penetrations, args.seed)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    network = train(config, args.jobs, args.out.with_suffix(".csv"))
    command = (f"rampgame train --out {args.out} --seed {args.seed} --generations {config.generations} --population "
               f"{config.population} --elite {config.elite} --hidden {','.join(map(str, config.hidden))} "
               f"--demand {demand:g} --penetrations {','.join(f'{p:g}' for p in config.penetrations)} "
               f"--duration {duration:g} --end-time {end_time:g}")
    return network, command, f"history: {args.out.with_suffix('.csv')}"


def _train_moves(args: argparse.Namespace, scenario: ScenarioConfig,
                 strategy: StrategyConfig) -> tuple[PolicyNetwork, str, str]:
    """Cloning of the game, then CMA-ES, over the game's moves (rampgame_learning.moves_training); the clone
    written beside the policy."""
    from rampgame_learning.merging_env import EnvConfig
    from rampgame_learning.moves_training import (MOVES_DECISION_INTERVAL_STEPS, MOVES_EPISODE_DURATION,
                                                  MOVES_EPISODE_END_TIME, MovesTrainConfig, train_moves)
    from rampgame_learning.reward import RewardConfig

    _refuse_others(args, "moves", CONTINUOUS_ONLY)
    duration = MOVES_EPISODE_DURATION if args.duration is None else args.duration
    end_time = MOVES_EPISODE_END_TIME if args.end_time is None else args.end_time
    interval = _or(args.decision_interval_steps, MOVES_DECISION_INTERVAL_STEPS)
    d = MovesTrainConfig
    demands = _or(args.demands, d.demands)
    env = EnvConfig(demand=demands[0], duration=duration, end_time=end_time, scenario=scenario, strategy=strategy,
                    actions="moves", decision_interval_steps=interval,
                    reward=RewardConfig(kind="merge"))
    config = MovesTrainConfig(
        seed=args.seed, hidden=_or(args.hidden, d.hidden), demands=tuple(demands),
        penetrations=_or(args.penetrations, d.penetrations),
        demonstration_seeds=_or(args.demonstration_seeds, d.demonstration_seeds),
        dagger_rounds=_or(args.dagger_rounds, d.dagger_rounds), generations=_or(args.generations, d.generations),
        population=_or(args.population, d.population), episode_seeds=_or(args.episode_seeds, d.episode_seeds),
        selection_seeds=_or(args.selection_seeds, d.selection_seeds), sigma=_or(args.sigma, d.sigma), env=env)
    for episode_env in config.envs():  # every episode's scenario checked before the training starts
        episode_env.scenario_for(args.seed)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    clone_path = args.out.with_name(args.out.stem + "_clone.npz")
    history, checkpoint = args.out.with_suffix(".csv"), args.out.with_suffix(".checkpoint.pkl")
    cloned, improved = train_moves(config, args.jobs, history, checkpoint_file=checkpoint)
    command = (f"rampgame train --actions moves --out {args.out} --seed {args.seed} --hidden "
               f"{','.join(map(str, config.hidden))} --demands {','.join(f'{x:g}' for x in config.demands)} "
               f"--penetrations "
               f"{','.join(f'{p:g}' for p in config.penetrations)} --duration {duration:g} --end-time {end_time:g} "
               f"--decision-interval-steps {interval} --demonstration-seeds "
               f"{config.demonstration_seeds} --dagger-rounds {config.dagger_rounds} --generations "
               f"{config.generations} --population {config.population} --episode-seeds {config.episode_seeds} "
               f"--selection-seeds {config.selection_seeds} --sigma {config.sigma:g}")
    cloned.provenance["command"] = command + " (this file: the clone, before CMA-ES)"
    cloned.save(clone_path)
    return improved, command, (f"the clone before CMA-ES: {clone_path}; history: {history}; "
                               f"state to resume or continue from: {checkpoint}")


MOVES_ONLY = ("decision_interval_steps", "demonstration_seeds", "dagger_rounds", "episode_seeds", "selection_seeds",
              "sigma", "demands")
CONTINUOUS_ONLY = ("elite", "demand")
CONTINUOUS_DEMAND = 3400.0  # veh/h: the continuous training's episodes


def _refuse_others(args: argparse.Namespace, actions: str, options: tuple[str, ...]) -> None:
    """``ValueError`` naming an option given that the other kind of training takes."""
    given = [f"--{name.replace('_', '-')}" for name in options if getattr(args, name) is not None]
    if given:
        raise ValueError(f"not an option of --actions {actions}: {', '.join(given)}")


def _or(value, default):
    return default if value is None else value


def _check_scenarios(env, penetrations, seed: int) -> None:
    """Every episode's scenario checked before the training starts."""
    for penetration in penetrations:
        dataclasses.replace(env, penetration=penetration).scenario_for(seed)


def add_train(sub) -> None:
    """``rampgame train``: train a policy for --strategy policy:FILE."""
    from rampgame_learning.moves_training import (MOVES_DECISION_INTERVAL_STEPS, MOVES_EPISODE_DURATION,
                                                  MOVES_EPISODE_END_TIME, MovesTrainConfig)
    from rampgame_learning.training import TRAINING_DURATION, TRAINING_END_TIME, TrainConfig

    c, m = TrainConfig, MovesTrainConfig

    def both(name: str, show=str) -> str:
        return f"(default {show(getattr(c, name))} continuous, {show(getattr(m, name))} moves)"

    def listed(values) -> str:
        return ",".join(f"{v:g}" for v in values)

    learn = sub.add_parser("train", help="train a policy for --strategy policy:FILE on the PettingZoo environment: "
                           "the cross-entropy method over the continuous action, or (--actions moves) cloning of "
                           "the game then CMA-ES over the game's moves (docs/learning.md)")
    learn.add_argument("--out", type=Path, required=True, help="the policy file to write (.npz; the per-generation "
                       "history beside it as .csv; with --actions moves the clone as STEM_clone.npz and the "
                       "training's state after each stage as STEM.checkpoint.pkl: a rerun with the same settings "
                       "resumes from it, one with more --generations continues the search)")
    learn.add_argument("--actions", choices=("continuous", "moves"), default="continuous",
                       help="what the policy chooses (default continuous: [acceleration, merge request])")
    learn.add_argument("--seed", type=int, default=c.seed, help=f"the training's seed (default {c.seed})")
    learn.add_argument("--generations", type=int, help=f"generations {both('generations')}")
    learn.add_argument("--population", type=int, help=f"candidates per generation {both('population')}")
    learn.add_argument("--elite", type=int, help="continuous: the best candidates the next mean is made of "
                       f"(default {c.elite})")
    learn.add_argument("--hidden", type=ints, help="hidden layer widths, comma-separated "
                       f"{both('hidden', listed)}")
    learn.add_argument("--demand", type=float, help="continuous: the episodes' demand, veh/h (default "
                       f"{CONTINUOUS_DEMAND:g})")
    learn.add_argument("--demands", type=floats, help="moves: the training's demands, veh/h, every one at every "
                       f"penetration in every stage (default {','.join(f'{x:g}' for x in m.demands)})")
    learn.add_argument("--penetrations", type=floats, help="one episode per CAV share per candidate and seed "
                       f"{both('penetrations', listed)}")
    learn.add_argument("--duration", type=float, help="the episodes' demand window, s (default "
                       f"{TRAINING_DURATION:g} continuous, {MOVES_EPISODE_DURATION:g} moves)")
    learn.add_argument("--end-time", type=float, help="an episode ends at this simulated time at the latest, s "
                       f"(0: when the network is empty; default {TRAINING_END_TIME:g} continuous, "
                       f"{MOVES_EPISODE_END_TIME:g} moves)")
    learn.add_argument("--decision-interval-steps", type=int,
                       help=f"moves: steps a move is held (default {MOVES_DECISION_INTERVAL_STEPS})")
    learn.add_argument("--demonstration-seeds", type=int, help="moves: runs of the game per penetration to clone "
                       f"(default {m.demonstration_seeds})")
    learn.add_argument("--dagger-rounds", type=int, help="moves: rounds of the clone driving and the game labelling "
                       f"(default {m.dagger_rounds})")
    learn.add_argument("--episode-seeds", type=int, help="moves: traffic seeds per generation, each at every "
                       f"penetration (default {m.episode_seeds})")
    learn.add_argument("--selection-seeds", type=int, help="moves: traffic seeds, at every demand and penetration, "
                       "on which each generation's mean is scored to choose the one shipped (default "
                       f"{m.selection_seeds})")
    learn.add_argument("--sigma", type=float, help=f"moves: CMA-ES's initial step size (default {m.sigma:g})")
    learn.add_argument("--config", type=Path, help="scenario YAML (default: the calibrated scenario)")
    learn.add_argument("--strategy-config", type=Path, help="strategy parameter YAML: the safety filter's")
    learn.add_argument("--jobs", type=int, default=os.cpu_count() or 1, help="parallel episodes (default: cores)")
    learn.set_defaults(handler=_train)
