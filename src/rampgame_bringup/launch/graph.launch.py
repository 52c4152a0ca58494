"""ROS 2 launch of a run's graph from its specification (where ``launch`` and ``launch_ros`` exist: the Docker
image): ``ros2 launch rampgame_bringup graph.launch.py spec:=DIR/graph.json`` starts the nodes that
``rampgame run --mode ros`` wrote into DIR/graph.json, each with the run's parameter file and its own
parameters, as ``rampgame launch DIR/graph.json`` does without launch (rampgame_run.graph)."""

from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, OpaqueFunction
from launch.substitutions import LaunchConfiguration

from rampgame_run.graph import GraphSpec, launch_description


def _nodes(context):
    return launch_description(GraphSpec.read(LaunchConfiguration("spec").perform(context))).entities


def generate_launch_description() -> LaunchDescription:
    """The graph of the specification given as ``spec``."""
    return LaunchDescription([DeclareLaunchArgument("spec", description="a graph specification (DIR/graph.json)"),
                              OpaqueFunction(function=_nodes)])
