"""The ``run_recorder`` node: metrics from the graph's ground-truth topics, and the bag.

It pairs /legacy_states and /cav_states of each step into the MetricsCollector (the same
one direct mode feeds from StepData) and, with ``bag`` set, writes every topic of the graph
to an MCAP rosbag2. Every ``RECORDER_PROGRESS_EVERY`` steps it tells the bridge on
/recorder/progress how far it has every step whole, and the bridge runs no further ahead than
its ``recorder_window``: a recorder on a loaded machine slows the run instead of losing samples.
When /run_status says the run finished it writes ``<output_dir>/recorder_metrics.json``, closes
the bag and exits.
"""

from __future__ import annotations

import json
import time
from pathlib import Path

from rampgame_msgs.msg import (CavCommands, DriverInput, GameDecisions, GameInvitations, GameResponses,
                               RadarDetections, RunStatus, ScenarioInfo, StepInfo, VehicleStates)
from rclpy.node import Node
from rclpy.serialization import deserialize_message
from rosgraph_msgs.msg import Clock
from std_msgs.msg import UInt64
from visualization_msgs.msg import MarkerArray

from rampgame_bringup.bag import BagWriter
from rampgame_bringup.metrics import MetricsCollector
from rampgame_bringup.moves import MovesModel
from rampgame_bringup.node_main import run_node
from sumo_bridge import protocol as p

RECORDED = {
    p.TOPIC_CLOCK: (Clock, "rosgraph_msgs/msg/Clock", p.CLOCK_QOS),
    p.TOPIC_SCENARIO: (ScenarioInfo, "rampgame_msgs/msg/ScenarioInfo", p.LATCHED_QOS),
    p.TOPIC_STEP: (StepInfo, "rampgame_msgs/msg/StepInfo", p.STEP_QOS),
    p.TOPIC_LEGACY_STATES: (VehicleStates, "rampgame_msgs/msg/VehicleStates", p.STEP_QOS),
    p.TOPIC_CAV_STATES: (VehicleStates, "rampgame_msgs/msg/VehicleStates", p.STEP_QOS),
    p.TOPIC_RADAR: (RadarDetections, "rampgame_msgs/msg/RadarDetections", p.STEP_QOS),
    p.TOPIC_COMMANDS: (CavCommands, "rampgame_msgs/msg/CavCommands", p.STEP_QOS),
    p.TOPIC_INVITATIONS: (GameInvitations, "rampgame_msgs/msg/GameInvitations", p.STEP_QOS),
    p.TOPIC_RESPONSES: (GameResponses, "rampgame_msgs/msg/GameResponses", p.STEP_QOS),
    p.TOPIC_DECISIONS: (GameDecisions, "rampgame_msgs/msg/GameDecisions", p.STEP_QOS),
    p.TOPIC_RUN_STATUS: (RunStatus, "rampgame_msgs/msg/RunStatus", p.STEP_QOS),
    p.TOPIC_DRIVER_INPUT: (DriverInput, "rampgame_msgs/msg/DriverInput", p.INPUT_QOS),
    p.TOPIC_MARKERS: (MarkerArray, "visualization_msgs/msg/MarkerArray", p.STEP_QOS),
}


class StatesPairer:
    """Feeds a collector with each step's legacy and CAV states, in step order."""

    def __init__(self) -> None:
        self.collector: MetricsCollector | None = None
        self._pending: dict[int, dict[str, VehicleStates]] = {}
        self.observed: set[int] = set()
        self._whole = -1

    def missing_steps(self) -> int:
        """Steps from step 0 (every run starts there) to the last observed one that never became a
        complete pair: a recorder that joined late or fell behind shows here."""
        return (max(self.observed) + 1 - len(self.observed)) if self.observed else 0

    def add(self, topic: str, msg: VehicleStates) -> bool:
        """Take one state message; True when it completed its step's pair."""
        parts = self._pending.setdefault(msg.step, {})
        parts[topic] = msg
        if len(parts) == 2 and self.collector is not None:
            legacy, cavs = parts[p.TOPIC_LEGACY_STATES], parts[p.TOPIC_CAV_STATES]
            del self._pending[msg.step]
            self.observed.add(msg.step)
            self.collector.observe(msg.step, [*legacy.id, *cavs.id], [*legacy.origin, *cavs.origin],
                                   [*legacy.lane, *cavs.lane], [*legacy.s, *cavs.s], [*legacy.speed, *cavs.speed])
            return True
        return False

    def whole_until(self) -> int:
        """The last step k such that every step 0..k is paired (-1 before step 0 is)."""
        while self._whole + 1 in self.observed:
            self._whole += 1
        return self._whole


class RecorderNode(Node):
    """Records the run: metrics always, the bag when ``bag`` is a path."""

    def __init__(self, **kwargs) -> None:
        super().__init__("run_recorder", **kwargs)
        self.declare_parameter("output_dir", "results/run")
        self.declare_parameter("bag", "")
        self.output_dir = Path(self.get_parameter("output_dir").value)
        self.output_dir.mkdir(parents=True, exist_ok=True)
        bag = self.get_parameter("bag").value
        self.bag = BagWriter(Path(bag)) if bag else None
        self.pairer = StatesPairer()
        self.done = False
        self._pub_progress = self.create_publisher(UInt64, p.TOPIC_RECORDER_PROGRESS, p.STEP_QOS)
        for topic, (msg_type, type_name, qos) in RECORDED.items():
            self.create_subscription(msg_type, topic, self._callback(topic, msg_type, type_name), qos, raw=True)

    def _callback(self, topic: str, msg_type, type_name: str):
        def on_message(data: bytes) -> None:
            if self.bag is not None:
                self.bag.write(topic, type_name, time.time_ns(), data)
            if topic in (p.TOPIC_LEGACY_STATES, p.TOPIC_CAV_STATES):
                state = deserialize_message(data, msg_type)
                if self.pairer.add(topic, state) and state.step % p.RECORDER_PROGRESS_EVERY == 0:
                    self._pub_progress.publish(UInt64(data=max(0, self.pairer.whole_until())))
            elif topic == p.TOPIC_SCENARIO:
                info = deserialize_message(data, msg_type)
                self.pairer.collector = MetricsCollector(info.step_length, info.merge_zone_length)
            elif topic == p.TOPIC_RUN_STATUS and deserialize_message(data, msg_type).finished:
                self._finish()
        return on_message

    def _finish(self) -> None:
        if self.done:
            return
        self.done = True
        collector = self.pairer.collector
        result = collector.result(MovesModel.load()) if collector else {}
        result["recorder_missing_steps"] = self.pairer.missing_steps()
        if collector:
            collector.write_trajectories(self.output_dir / "trajectories.npz")
        (self.output_dir / "recorder_metrics.json").write_text(json.dumps(result) + "\n")
        self.close_bag()

    def close_bag(self) -> None:
        """Finish the bag (also on interruption)."""
        if self.bag is not None:
            self.bag.close()
            self.bag = None

    def destroy_node(self) -> None:
        """Close the bag with the node."""
        self.close_bag()
        super().destroy_node()


def main(args: list[str] | None = None) -> None:
    """Entry point of ``run_recorder``."""
    run_node(args, "run_recorder", "Record a run's metrics (and with the bag parameter, every topic to an "
             "MCAP rosbag2).", RecorderNode)
