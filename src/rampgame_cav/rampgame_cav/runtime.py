"""The agents of many CAVs, transport-free: what the fleet node and the direct runner both call.

An :class:`AgentHost` turns one step's inputs of the CAVs it hosts (their own states, their
radar returns, the V2V messages delivered to each) into each CAV's
:class:`~rampgame_cav.strategy.Decision` and the V2V messages it sends, stamped with its
own state. Nothing here knows whether the inputs came over DDS or from the simulator
in-process, so the two modes compute the same numbers from the same inputs. The built-in
game-theory strategy is decided in one batched call (:mod:`rampgame_cav.strategy.batch`);
any other strategy one ``decide`` per CAV.
"""

from __future__ import annotations

from dataclasses import dataclass

from rampgame_cav.strategy import (Decision, GameTheoryStrategy, Geometry, Origin, StrategyConfig, V2VMessage,
                                   strategy_factory)
from rampgame_cav.strategy.batch import GameTheoryBatch, PerVehicleBatch
from rampgame_cav.strategy.rows import CavRows, Inbox, RadarRows
from rampgame_cav.strategy.interface import StrategyFactory
from rampgame_wire.records import Command


@dataclass(slots=True)
class AgentStep:
    """What one CAV's agent produced at one step."""

    vehicle_id: str
    decision: Decision
    sent: list[V2VMessage]  # as they will be delivered (sender state of this step)

    @classmethod
    def stamped(cls, step: int, cavs: CavRows, i: int, decision: Decision) -> "AgentStep":
        """CAV i's decision at ``step`` with its outgoing V2V stamped with its state of that step."""
        vehicle_id = cavs.vehicle_id[i]
        sent = []
        if decision.outgoing:
            s, speed, acceleration = float(cavs.s[i]), float(cavs.speed[i]), float(cavs.acceleration[i])
            length, origin, lane = float(cavs.length[i]), Origin(int(cavs.origin[i])), int(cavs.lane[i])
            sent = [V2VMessage(out.kind, vehicle_id, out.recipient, step, s, speed, acceleration, length,
                               origin, lane, out.cost_lead, out.cost_follow) for out in decision.outgoing]
        return cls(vehicle_id, decision, sent)

    def command(self, step: int) -> Command:
        """The decision as the command the bridge applies at ``step``."""
        d = self.decision
        games = tuple((g.competitor, int(g.game_type)) for g in d.games) if d.games else ()
        return Command(step, self.vehicle_id, d.acceleration, d.target_lane, int(d.role), signal_lane=d.signal_lane,
                       games=games)


class AgentHost:
    """The decision loop of every CAV a host holds, around a merging strategy."""

    def __init__(self, strategy: str | StrategyFactory, config: StrategyConfig, geometry: Geometry,
                 batched: bool = True) -> None:
        """``strategy``: a name for the registry, or the factory itself."""
        self.geometry = geometry
        factory = strategy_factory(strategy) if isinstance(strategy, str) else strategy
        self._decider = GameTheoryBatch(config, geometry) if batched and factory is GameTheoryStrategy \
            else PerVehicleBatch(factory, config, geometry)

    def step(self, step: int, cavs: CavRows, radar: RadarRows, inbox: Inbox) -> list[AgentStep]:
        """Decide step ``step`` for every CAV of ``cavs`` and stamp their outgoing V2V with their states."""
        return [AgentStep.stamped(step, cavs, i, decision)
                for i, decision in enumerate(self._decider.decide(step, cavs, radar, inbox))]

    def forget(self, vehicle_id: str) -> None:
        """Drop a CAV that left the network."""
        self._decider.forget(vehicle_id)
