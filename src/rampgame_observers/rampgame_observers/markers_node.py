"""The ``game_markers`` node: /game_markers (MarkerArray) from the states, commands and games of each step.

Step k's array is built once step k+1's states are in: by then the bridge has all of step k's
commands, so every CAV's role and every game of step k are here too. Parameter
``period_steps`` (default 5: 10 Hz of simulated time) thins the output. It exits when the run finishes.
"""

from __future__ import annotations

from collections import defaultdict

from rampgame_msgs.msg import CavCommands, GameDecisions, RunStatus, ScenarioInfo, VehicleStates
from rcl_interfaces.msg import IntegerRange, ParameterDescriptor
from rclpy.node import Node
from visualization_msgs.msg import MarkerArray

from rampgame_observers.markers import VehicleView, game_markers
from rampgame_wire.node_main import run_node
from rampgame_wire import protocol as p
from rampgame_wire.conversions import StatePairs


def vehicle_views(*batches: VehicleStates, cav: tuple[bool, ...]) -> list[VehicleView]:
    """VehicleView of every vehicle of VehicleStates batches (``cav``: whether each batch holds CAVs)."""
    return [VehicleView(m.id[i], m.x[i], m.y[i], m.heading[i], m.length[i], is_cav, bool(m.controlled[i]))
            for m, is_cav in zip(batches, cav) for i in range(len(m.id))]


class GameMarkersNode(Node):
    """Publishes the game of every ``period_steps``-th step as markers."""

    def __init__(self, **kwargs) -> None:
        super().__init__("game_markers", **kwargs)
        self.declare_parameter("period_steps", 5, ParameterDescriptor(
            description="publish every n-th step", integer_range=[IntegerRange(from_value=1, to_value=1000, step=1)]))
        self.period = self.get_parameter("period_steps").value
        self.human = ""
        self.published = 0
        self.done = False
        self._pairs = StatePairs()
        self._complete: dict[int, tuple[VehicleStates, VehicleStates]] = {}  # step -> (legacy, cavs)
        self._roles: dict[int, dict[str, int]] = defaultdict(dict)
        self._games: dict[int, list[tuple[str, str, int]]] = defaultdict(list)
        self._pub = self.create_publisher(MarkerArray, p.TOPIC_MARKERS, p.STEP_QOS)
        self.create_subscription(ScenarioInfo, p.TOPIC_SCENARIO, self._on_scenario, p.LATCHED_QOS)
        for topic in (p.TOPIC_LEGACY_STATES, p.TOPIC_CAV_STATES):
            self.create_subscription(VehicleStates, topic, lambda m, t=topic: self._on_states(t, m), p.STEP_QOS)
        self.create_subscription(CavCommands, p.TOPIC_COMMANDS, self._on_commands, p.STEP_QOS)
        self.create_subscription(GameDecisions, p.TOPIC_DECISIONS, self._on_games, p.STEP_QOS)
        self.create_subscription(RunStatus, p.TOPIC_RUN_STATUS, self._on_status, p.STEP_QOS)

    def _on_status(self, msg: RunStatus) -> None:
        self.done = self.done or msg.finished

    def _on_scenario(self, msg: ScenarioInfo) -> None:
        self.human = msg.human_vehicle

    def _on_commands(self, msg: CavCommands) -> None:
        self._roles[msg.step].update(zip(msg.vehicle_id, msg.role))

    def _on_games(self, msg: GameDecisions) -> None:
        self._games[msg.step] += [(d.ego, d.competitor, d.game_type) for d in msg.decisions]

    def _on_states(self, topic: str, msg: VehicleStates) -> None:
        pair = self._pairs.add(topic, msg)
        if pair is None:
            return
        self._complete[msg.step] = pair
        self._pairs.drop_before(msg.step)
        for step in sorted(k for k in self._complete if k < msg.step):
            legacy, cavs = self._complete.pop(step)
            roles, games = self._roles.pop(step, {}), self._games.pop(step, [])
            if step % self.period == 0:
                views = vehicle_views(legacy, cavs, cav=(False, True))
                self._pub.publish(game_markers(cavs.header.stamp, views, roles, games, self.human))
                self.published += 1
        for table in (self._roles, self._games):
            for step in [k for k in table if k < msg.step]:
                del table[step]


def main(args: list[str] | None = None) -> None:
    """Entry point of ``game_markers``."""
    run_node(args, "game_markers", "Publish the merging game as visualization_msgs/MarkerArray on /game_markers.",
             GameMarkersNode)
