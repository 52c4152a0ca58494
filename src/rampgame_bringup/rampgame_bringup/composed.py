"""The ``composed_graph`` executable: the whole graph as nodes of one process on one executor.

The same nodes as ``scripts/launch.sh`` starts one process each (sumo_bridge, N cav_fleet
partitions, and run_recorder / game_markers / run_dashboard on request), composed as in
ros2/examples ``executors/composed.py``: still over DDS topics, so the lockstep, the V2V
and the bag are those of the separate processes, and the metrics equal them bit for bit
(tests/test_graph.py). Every node reads the one parameter file given with ``--ros-args
--params-file``; what differs per node (a fleet's partition, the recorder's bag) is passed
to it as an override.
"""

from __future__ import annotations

import argparse
import sys

import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.experimental import EventsExecutor
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.utilities import remove_ros_args

from rampgame_bringup.dashboard import DashboardNode
from rampgame_bringup.markers_node import GameMarkersNode
from rampgame_bringup.recorder_node import RecorderNode
from rampgame_cav.fleet_node import CavFleetNode
from sumo_bridge.bridge_node import SumoBridgeNode


def compose(executor: EventsExecutor, fleets: int, bag: str = "", markers: bool = False,
            dashboard: bool = False) -> tuple[SumoBridgeNode, list[Node]]:
    """Create the graph's nodes on ``executor``; returns the bridge and every node (bridge last)."""
    nodes: list[Node] = []
    if bag:
        nodes.append(RecorderNode(parameter_overrides=[Parameter("bag", value=bag)]))
    for i in range(fleets):
        nodes.append(CavFleetNode(executor, name=f"cav_fleet_{i}",
                                  parameter_overrides=[Parameter("partition_index", value=i)]))
    if markers:
        nodes.append(GameMarkersNode())
    if dashboard:
        nodes.append(DashboardNode())
    bridge = SumoBridgeNode(parameter_overrides=[Parameter("observers", value=1 if bag else 0)])
    nodes.append(bridge)
    for node in nodes:
        executor.add_node(node)
    return bridge, nodes


def main(args: list[str] | None = None) -> None:
    """Entry point of ``composed_graph``."""
    argv = sys.argv if args is None else args
    parser = argparse.ArgumentParser(prog="composed_graph", description="Run the rampgame graph (bridge, fleets, "
                                     "recorder) as nodes of one process; parameters from --ros-args --params-file.")
    parser.add_argument("--fleets", type=int, default=1, help="cav_fleet nodes, one partition each (default 1)")
    parser.add_argument("--bag", default="", help="record every topic into this MCAP bag (default: no bag)")
    parser.add_argument("--markers", action="store_true", help="add the game_markers node")
    parser.add_argument("--dashboard", action="store_true", help="add the run_dashboard node (standard error)")
    options = parser.parse_args(remove_ros_args(argv)[1:])
    if options.fleets < 1:
        parser.error(f"--fleets must be >= 1, got {options.fleets}")
    rclpy.init(args=argv)
    executor = EventsExecutor()
    try:
        bridge, nodes = compose(executor, options.fleets, options.bag, options.markers, options.dashboard)
    except ValueError as error:
        print(f"composed_graph: {error}", file=sys.stderr)
        rclpy.try_shutdown()
        sys.exit(2)
    try:
        # the run ends with the bridge; the others finish on its last /run_status, delivered before it is done
        while rclpy.ok() and not (bridge.done and all(getattr(n, "done", True) for n in nodes)):
            executor.spin_once(timeout_sec=0.1)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        for node in reversed(nodes):
            node.destroy_node()
        rclpy.try_shutdown()
    if not bridge.done:
        sys.exit(1)  # interrupted: the run is incomplete
