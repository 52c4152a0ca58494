"""The ``run_recorder`` node: every topic of the graph into an MCAP rosbag2, losslessly.

It subscribes with ``raw=True`` and writes the serialised CDR bytes straight into the bag with
their schemas, as rosbag2 does: no message is deserialised but the final /run_status. Every
``RECORDER_PROGRESS_EVERY`` steps it tells the bridge on /recorder/progress the last step whose
per-step messages it holds (each of those topics has one reliable writer, the bridge, publishing
once per step, so its count of messages is the count of steps), and the bridge runs no further
ahead than its ``recorder_window``: a recorder on a loaded machine slows the run instead of
losing samples. The run's metrics are the bridge's (it computes them from its own data); when
/run_status says the run finished, at step k, the recorder closes the bag and exits once it holds
every per-step message up to k: messages on different topics may arrive in any order, so the last
step's may come after the final status (waited for at most ``FINAL_WAIT_S``).
"""

from __future__ import annotations

import time
from pathlib import Path

from rampgame_msgs.msg import (CavCommands, DriverInput, GameDecisions, GameInvitations, GameResponses,
                               RadarDetections, RunStatus, ScenarioInfo, StepInfo, VehicleStates)
from rclpy.node import Node
from rclpy.serialization import deserialize_message
from rosgraph_msgs.msg import Clock
from std_msgs.msg import UInt64
from visualization_msgs.msg import MarkerArray

from rampgame_observers.bag import BagWriter
from rampgame_wire.node_main import run_node
from rampgame_wire import protocol as p


def ros_type_name(message_type: type) -> str:
    """A message class's ROS type name, as a bag records it (``rampgame_msgs/msg/StepInfo``)."""
    return f"{message_type.__module__.split('.')[0]}/msg/{message_type.__name__}"


RECORDED = {topic: (message_type, ros_type_name(message_type), qos) for topic, (message_type, qos) in {
    p.TOPIC_CLOCK: (Clock, p.CLOCK_QOS),
    p.TOPIC_SCENARIO: (ScenarioInfo, p.LATCHED_QOS),
    p.TOPIC_STEP: (StepInfo, p.STEP_QOS),
    p.TOPIC_LEGACY_STATES: (VehicleStates, p.STEP_QOS),
    p.TOPIC_CAV_STATES: (VehicleStates, p.STEP_QOS),
    p.TOPIC_RADAR: (RadarDetections, p.STEP_QOS),
    p.TOPIC_COMMANDS: (CavCommands, p.STEP_QOS),
    p.TOPIC_INVITATIONS: (GameInvitations, p.STEP_QOS),
    p.TOPIC_RESPONSES: (GameResponses, p.STEP_QOS),
    p.TOPIC_DECISIONS: (GameDecisions, p.STEP_QOS),
    p.TOPIC_RUN_STATUS: (RunStatus, p.STEP_QOS),
    p.TOPIC_DRIVER_INPUT: (DriverInput, p.INPUT_QOS),
    p.TOPIC_MARKERS: (MarkerArray, p.STEP_QOS),
}.items()}  # (message class, its type name in a bag, QoS) per recorded topic


# the bridge's topics published exactly once per step: their counts say which steps the bag holds
PER_STEP = (p.TOPIC_CLOCK, p.TOPIC_STEP, p.TOPIC_LEGACY_STATES, p.TOPIC_CAV_STATES, p.TOPIC_RADAR)
FINAL_WAIT_S = 10.0  # s of wall time the last steps' messages may take after the final /run_status


class RecorderNode(Node):
    """Writes every recorded topic of the run into the bag at ``bag``."""

    def __init__(self, **kwargs) -> None:
        super().__init__("run_recorder", **kwargs)
        self.declare_parameter("bag", "")
        bag = self.get_parameter("bag").value
        if not bag:
            raise ValueError("the bag parameter (the bag's path) is required")
        self.bag: BagWriter | None = BagWriter(Path(bag))
        self.counts = dict.fromkeys(PER_STEP, 0)
        self.done = False
        self._final_step: int | None = None  # the step the final /run_status names
        self._final_deadline = 0.0
        self._pub_progress = self.create_publisher(UInt64, p.TOPIC_RECORDER_PROGRESS, p.STEP_QOS)
        for topic, (msg_type, type_name, qos) in RECORDED.items():
            self.create_subscription(msg_type, topic, self._callback(topic, type_name), qos, raw=True)

    def whole_until(self) -> int:
        """The last step k such that the bag holds every per-step message of steps 0..k (-1: none yet)."""
        return min(self.counts.values()) - 1

    def _callback(self, topic: str, type_name: str):
        counted = topic in self.counts

        def on_message(data: bytes) -> None:
            if self.bag is None:
                return
            self.bag.write(topic, type_name, time.time_ns(), data)
            if counted:
                self.counts[topic] += 1
                whole = self.whole_until()
                if whole >= 0 and whole % p.RECORDER_PROGRESS_EVERY == 0 and self.counts[topic] == whole + 1:
                    self._pub_progress.publish(UInt64(data=whole))
                if self._final_step is not None:
                    self._finish_when_whole()
            elif topic == p.TOPIC_RUN_STATUS and self._final_step is None:
                status = deserialize_message(data, RunStatus)
                if status.finished:
                    self._final_step = status.step
                    self._final_deadline = time.monotonic() + FINAL_WAIT_S
                    self.create_timer(0.05, self._finish_when_whole)
                    self._finish_when_whole()
        return on_message

    def _finish_when_whole(self) -> None:
        """Close the bag once it holds every per-step message up to the final step, or the wait is over."""
        if self.bag is None:
            return
        whole = self.whole_until()
        if whole < self._final_step and time.monotonic() < self._final_deadline:
            return
        if whole < self._final_step:
            self.get_logger().warning(f"the bag holds the per-step messages up to step {whole} only, not "
                                      f"{self._final_step}: the rest did not come within {FINAL_WAIT_S} s")
        self.done = True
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
    run_node(args, "run_recorder", "Record every topic of the run into an MCAP rosbag2 at the path "
             "given by the bag parameter.", RecorderNode)
