"""The ``composed_graph`` executable: the whole graph as nodes of one process on one executor.

The nodes of a :class:`~rampgame_run.graph.GraphSpec` (the one ``rampgame run --mode ros`` starts one process
each with ``--graph processes``), composed as in ros2/examples ``executors/composed.py``: still over DDS topics,
so the lockstep, the V2V and the bag are those of the separate processes, and the metrics equal them bit for
bit (tests/test_graph.py). Every node reads the one parameter file given with ``--ros-args --params-file``,
and takes its own parameters of the specification as overrides.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable

import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.experimental import EventsExecutor
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.utilities import remove_ros_args

from rampgame_run.graph import GraphSpec
from rampgame_cav.fleet_node import CavFleetNode
from rampgame_observers.dashboard import DashboardNode
from rampgame_observers.markers_node import GameMarkersNode
from rampgame_observers.recorder_node import RecorderNode
from sumo_bridge.bridge_node import SumoBridgeNode

NODES: dict[str, Callable[..., Node]] = {
    "sumo_bridge": SumoBridgeNode, "cav_fleet": CavFleetNode, "run_recorder": RecorderNode,
    "game_markers": GameMarkersNode, "run_dashboard": DashboardNode,
}


def compose(executor: EventsExecutor, spec: GraphSpec) -> list[Node]:
    """Create the specification's nodes on ``executor``, in its order (the bridge last)."""
    nodes = []
    for node_spec in spec.nodes:
        make = NODES[node_spec.executable]
        overrides = [Parameter(k, value=v) for k, v in node_spec.overrides.items()]
        kwargs = {"name": node_spec.name} if make is CavFleetNode else {}
        nodes.append(make(parameter_overrides=overrides, **kwargs))
        executor.add_node(nodes[-1])
    return nodes


def main(args: list[str] | None = None) -> None:
    """Entry point of ``composed_graph``."""
    argv = sys.argv if args is None else args
    parser = argparse.ArgumentParser(prog="composed_graph", description="Run a rampgame graph specification (the "
                                     "graph.json rampgame run --mode ros writes) as nodes of one process; "
                                     "parameters from --ros-args --params-file.")
    parser.add_argument("--spec", required=True, help="the graph specification (graph.json)")
    options = parser.parse_args(remove_ros_args(argv)[1:])
    try:
        spec = GraphSpec.read(options.spec)
    except ValueError as error:
        parser.error(str(error))
    rclpy.init(args=argv)
    executor = EventsExecutor()
    try:
        nodes = compose(executor, spec)
    except ValueError as error:
        print(f"composed_graph: {error}", file=sys.stderr)
        rclpy.try_shutdown()
        sys.exit(2)
    bridge = nodes[-1]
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
