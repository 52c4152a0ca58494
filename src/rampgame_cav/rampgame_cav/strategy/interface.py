"""The strategy interface: what the agent nodes and the direct runner call, once per CAV per step.

A merging strategy is any object with a ``decide(observation) -> Decision`` method; one
instance serves one CAV and may keep state between steps. Plug in another strategy by
name (``"game_theory"``) or by import path (``"my_package.my_module:MyStrategy"``, a class
taking a :class:`StrategyConfig`) without touching the nodes or the bridge.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable
from typing import Protocol

from rampgame_cav.strategy.config import StrategyConfig
from rampgame_cav.strategy.model import Decision, Observation
from rampgame_cav.strategy.pipeline import GameTheoryStrategy


class MergingStrategy(Protocol):
    """One CAV's decision maker."""

    name: str

    def decide(self, observation: Observation) -> Decision:
        """The command, the V2V to send and the games played at ``observation.step``."""
        ...


StrategyFactory = Callable[[StrategyConfig], MergingStrategy]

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
