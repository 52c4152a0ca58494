"""Direct mode: the bridge core and every CAV's agent in one process, no DDS.

The same BridgeCore and AgentRuntime as the ROS graph, fed the same values in the same
order (radar slices, V2V deliveries sorted as the bridge lists them), so a scenario and seed
give bit-identical results in both modes (tests/test_graph.py::test_direct_mode_equals_the_dds_graph); only
the transport differs.
"""

from __future__ import annotations

from collections.abc import Callable

from rampgame_cav.runtime import AgentRuntime, detections_from_arrays, ego_state
from rampgame_cav.strategy import Geometry, StrategyConfig, V2VMessage, strategy_factory
from sumo_bridge.core import BridgeCore, Command, StepData


class DirectAgents:
    """Every CAV's AgentRuntime, driven from StepData in-process."""

    def __init__(self, core: BridgeCore, strategy: str = "game_theory",
                 strategy_config: StrategyConfig | None = None) -> None:
        self.core = core
        self._factory = strategy_factory(strategy)
        self._config = strategy_config or StrategyConfig()
        frame = core.frame
        self.geometry = Geometry(frame.merge_zone_length, frame.mainline_lanes, core.scenario.bridge.step_length)
        self.agents: dict[str, AgentRuntime] = {}
        self._in_flight: dict[tuple[str, str, int, int], V2VMessage] = {}

    def step(self, data: StepData) -> tuple[list[Command], list[tuple[str, str, int]]]:
        """Every active CAV's command for ``data.step`` and the V2V they declare."""
        for vehicle_id in data.left:
            self.agents.pop(vehicle_id, None)
        inbox: dict[str, list[V2VMessage]] = {}
        for d in data.deliveries:
            inbox.setdefault(d.recipient, []).append(self._in_flight.pop((d.recipient, d.sender, d.kind, d.sent_step)))
        # messages the channel dropped are never delivered: forget them after the delay
        horizon = data.step - self.core.scenario.v2v.delay_steps
        for key in [k for k in self._in_flight if k[3] < horizon]:
            del self._in_flight[key]
        index = data.index()
        r = data.radar
        track_ids = [data.ids[i] for i in r.target.tolist()]
        lanes, lengths = data.lane[r.target].tolist(), data.length[r.target].tolist()
        distances, range_rates = r.distance.tolist(), r.range_rate.tolist()
        firsts, counts = r.first.tolist(), r.count.tolist()
        commands, declared = [], []
        for c, vehicle_id in enumerate(data.active_cavs):
            agent = self.agents.get(vehicle_id)
            if agent is None:
                agent = self.agents[vehicle_id] = AgentRuntime(vehicle_id, self._factory(self._config), self.geometry)
            i = index[vehicle_id]
            ego = ego_state(vehicle_id, int(data.origin[i]), int(data.lane[i]), float(data.s[i]),
                            float(data.speed[i]), float(data.acceleration[i]), float(data.length[i]))
            detections = detections_from_arrays(track_ids, lanes, distances, range_rates, lengths, firsts[c], counts[c])
            result = agent.step(data.step, ego, detections, tuple(inbox.get(vehicle_id, ())))
            d = result.decision
            commands.append(Command(data.step, vehicle_id, d.acceleration, d.target_lane, int(d.role),
                                    signal_lane=d.signal_lane))
            for m in result.sent:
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
