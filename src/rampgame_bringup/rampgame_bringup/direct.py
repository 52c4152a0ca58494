"""Direct mode: the bridge core and every CAV's agent in one process, no DDS.

The same BridgeCore and AgentHost as the ROS graph, fed the same values in the same
order (radar slices, V2V deliveries sorted as the bridge lists them), so a scenario and seed
give bit-identical results in both modes (tests/test_graph.py::test_direct_mode_equals_the_dds_graph); only
the transport differs.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from rampgame_cav.runtime import AgentHost
from rampgame_cav.strategy import Geometry, StrategyConfig, V2VMessage
from rampgame_cav.strategy.batch import CavRows, RadarRows
from rampgame_wire.conversions import radar_targets
from rampgame_wire.records import Command
from sumo_bridge.core import BridgeCore, StepData


class DirectAgents:
    """Every CAV's agent, driven from StepData in-process (``batched``: see :class:`AgentHost`)."""

    def __init__(self, core: BridgeCore, strategy: str = "game_theory",
                 strategy_config: StrategyConfig | None = None, batched: bool = True) -> None:
        self.core = core
        frame = core.frame
        self.geometry = Geometry(frame.merge_zone_length, frame.mainline_lanes, core.scenario.bridge.step_length,
                                 frame.mainline_entry_s)
        self.host = AgentHost(strategy, strategy_config or StrategyConfig(), self.geometry, batched)
        self._in_flight: dict[tuple[str, str, int, int], V2VMessage] = {}

    def step(self, data: StepData) -> tuple[list[Command], list[tuple[str, str, int]]]:
        """Every active CAV's command for ``data.step`` and the V2V they declare."""
        for vehicle_id in data.left:
            self.host.forget(vehicle_id)
        inbox: dict[str, list[V2VMessage]] = {}
        for d in data.deliveries:
            inbox.setdefault(d.recipient, []).append(self._in_flight.pop((d.recipient, d.sender, d.kind, d.sent_step)))
        # messages the channel dropped are never delivered: forget them after the delay
        horizon = data.step - self.core.scenario.v2v.delay_steps
        for key in [k for k in self._in_flight if k[3] < horizon]:
            del self._in_flight[key]
        index = data.index
        rows = np.array([index[v] for v in data.active_cavs], dtype=np.int64)
        cavs = CavRows(data.active_cavs, data.origin[rows], data.lane[rows], data.s[rows], data.speed[rows],
                       data.acceleration[rows], data.length[rows])
        r = data.radar
        track_id, lane, length = radar_targets(data)
        radar = RadarRows(r.first, r.count, track_id, lane, r.distance, r.range_rate, length)
        commands, declared = [], []
        for agent in self.host.step(data.step, cavs, radar, {k: tuple(v) for k, v in inbox.items()}):
            commands.append(agent.command(data.step))
            for m in agent.sent:
                self._in_flight[(m.recipient, m.sender, int(m.kind), data.step)] = m
                declared.append((m.sender, m.recipient, int(m.kind)))
        return commands, declared


def run_direct(core: BridgeCore, agents: DirectAgents, observe: Callable[[StepData], None] | None = None) -> None:
    """Run the scenario to its end; ``observe`` sees every step's data (metrics, recording)."""
    while not core.finished:
        data = core.current
        if observe is not None:
            observe(data)
        commands, declared = agents.step(data)
        core.advance(commands, declared)
    if observe is not None:
        observe(core.current)
