"""The strategy interface: what the agent nodes and the direct runner call, once per CAV per step.

A merging strategy is any object with a ``decide(observation) -> Decision`` method; one
instance serves one CAV and may keep state between steps. :mod:`rampgame_cav.strategy.registry`
finds one by name or import path.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Protocol

from rampgame_cav.strategy.config import StrategyConfig
from rampgame_cav.strategy.model import Decision, Observation


class MergingStrategy(Protocol):
    """One CAV's decision maker."""

    name: str

    def decide(self, observation: Observation) -> Decision:
        """The command, the V2V to send and the games played at ``observation.step``."""
        ...


StrategyFactory = Callable[[StrategyConfig], MergingStrategy]
