"""The game-theory ramp-merging strategy of Liao et al. as a pure-Python library.

No ROS and no SUMO import here: the agent nodes, the direct runner and the tests all call
``GameTheoryStrategy(config).decide(observation)``. docs/algorithm.md maps every equation of
the paper to its function.
"""

from rampgame_cav.strategy.config import StrategyConfig
from rampgame_cav.strategy.interface import MergingStrategy
from rampgame_cav.strategy.model import (Decision, Detection, EgoState, GameRecord, Geometry, Observation,
                                         OutgoingV2V, V2VMessage)
from rampgame_cav.strategy.game_theory import GameTheoryStrategy
from rampgame_cav.strategy.registry import strategy_factory
from rampgame_wire.enums import LANE_RAMP, GameType, Origin, Role, V2VKind

__all__ = ["StrategyConfig", "MergingStrategy", "strategy_factory", "GameTheoryStrategy", "LANE_RAMP",
           "Decision", "Detection", "EgoState", "GameRecord", "GameType", "Geometry", "Observation",
           "Origin", "OutgoingV2V", "Role", "V2VKind", "V2VMessage"]
