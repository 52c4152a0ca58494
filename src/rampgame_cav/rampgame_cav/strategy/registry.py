"""Merging strategies by name: the built-in ones, or any class by import path.

Plug in another strategy by name (``"game_theory"``) or by import path
(``"my_package.my_module:MyStrategy"``, a class taking a :class:`StrategyConfig`) without
touching the nodes or the bridge.
"""

from __future__ import annotations

import importlib

from rampgame_cav.strategy.interface import StrategyFactory
from rampgame_cav.strategy.pipeline import GameTheoryStrategy

BUILTIN_STRATEGIES: dict[str, StrategyFactory] = {GameTheoryStrategy.name: GameTheoryStrategy}


def strategy_factory(name: str) -> StrategyFactory:
    """The factory of a built-in strategy, or of ``"module:Class"``; ``ValueError`` if unknown."""
    if name in BUILTIN_STRATEGIES:
        return BUILTIN_STRATEGIES[name]
    module_name, _, class_name = name.partition(":")
    if not class_name:
        raise ValueError(f"unknown strategy {name!r}: use one of {sorted(BUILTIN_STRATEGIES)} "
                         f"or 'package.module:Class'")
    try:
        factory = getattr(importlib.import_module(module_name), class_name)
    except (ImportError, AttributeError) as error:
        raise ValueError(f"cannot load strategy {name!r}: {error}") from error
    if not callable(getattr(factory, "decide", None)):
        raise ValueError(f"strategy {name!r} has no decide(observation) method")
    return factory
