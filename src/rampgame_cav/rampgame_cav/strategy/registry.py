"""Merging strategies by name: the built-in ones, presets of them, or any class by import path.

Plug in another strategy by name (``"game_theory"``, ``"fifo"``), a trained policy (``"policy:FILE"``) or by
import path (``"my_package.my_module:MyStrategy"``, a class taking a :class:`StrategyConfig`) without
touching the nodes or the bridge. A preset (``"game_theory_eco"``) is a built-in strategy with
some of its parameters set, so a sweep can put it beside the others by name.
"""

from __future__ import annotations

import dataclasses
import functools
import importlib
import re
from pathlib import Path, PurePath

from rampgame_cav.strategy.fifo import FifoStrategy
from rampgame_cav.strategy.config import StrategyConfig
from rampgame_cav.strategy.interface import StrategyFactory
from rampgame_cav.strategy.game_theory import GameTheoryStrategy
from rampgame_cav.strategy.moves import MovesStrategy, NetworkChooser
from rampgame_cav.strategy.network import PolicyNetwork
from rampgame_cav.strategy.policy import PolicyStrategy, check_observation_size

POLICY_PREFIX = "policy:"

BUILTIN_STRATEGIES: dict[str, StrategyFactory] = {GameTheoryStrategy.name: GameTheoryStrategy,
                                                  FifoStrategy.name: FifoStrategy}
# preset -> (strategy, parameters set on top of the configured ones); eco_weight 1: docs/algorithm.md #20
STRATEGY_PRESETS: dict[str, tuple[str, dict[str, object]]] = {"game_theory_eco": ("game_theory", {"eco_weight": 1.0})}


def resolve_preset(name: str, config: StrategyConfig) -> tuple[str, StrategyConfig]:
    """The strategy a name runs and its parameters: a preset's strategy with its values set on ``config``, any
    other name as it is with ``config``."""
    if name not in STRATEGY_PRESETS:
        return name, config
    strategy, values = STRATEGY_PRESETS[name]
    return strategy, dataclasses.replace(config, **values)


def policy_factory(name: str) -> StrategyFactory:
    """The factory of ``policy:FILE``: the file read and checked once, one strategy per CAV around it (a
    continuous policy's :class:`PolicyStrategy`, a moves policy's :class:`MovesStrategy`)."""
    network = PolicyNetwork.load(Path(name[len(POLICY_PREFIX):]))
    check_observation_size(network, f"policy {name!r}")
    if network.actions == "moves":
        return functools.partial(MovesStrategy, choose=NetworkChooser(network),
                                 interval_steps=network.decision_interval_steps)
    return functools.partial(PolicyStrategy, network=network)


def strategy_factory(name: str) -> StrategyFactory:
    """The factory of a built-in strategy, or of ``"module:Class"``; ``ValueError`` if unknown."""
    if name in BUILTIN_STRATEGIES:
        return BUILTIN_STRATEGIES[name]
    if name.startswith(POLICY_PREFIX):
        return policy_factory(name)
    module_name, _, class_name = name.partition(":")
    if not class_name:
        raise ValueError(f"unknown strategy {name!r}: use one of {sorted(BUILTIN_STRATEGIES)}, "
                         f"'{POLICY_PREFIX}FILE' (a trained policy) or 'package.module:Class'")
    try:
        factory = getattr(importlib.import_module(module_name), class_name)
    except (ImportError, AttributeError) as error:
        raise ValueError(f"cannot load strategy {name!r}: {error}") from error
    if not callable(getattr(factory, "decide", None)):
        raise ValueError(f"strategy {name!r} has no decide(observation) method")
    return factory


def strategy_folder(name: str) -> str:
    """A folder name for a strategy's runs: ``policy-STEM`` for ``policy:DIR/STEM.npz``, any other name with
    each character a file name should not hold replaced by ``_``."""
    if name.startswith(POLICY_PREFIX):
        name = "policy-" + PurePath(name[len(POLICY_PREFIX):]).stem
    return re.sub(r"[^A-Za-z0-9_.-]", "_", name)
