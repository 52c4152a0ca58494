"""The one entry-point skeleton of every node executable of the project (the Jazzy idiom, on one executor)."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable
from typing import TypeVar

import rclpy
from rclpy.exceptions import InvalidParameterValueException
from rclpy.executors import ExternalShutdownException
from rclpy.experimental import EventsExecutor
from rclpy.node import Node
from rclpy.utilities import remove_ros_args

N = TypeVar("N", bound=Node)


def run_node(argv: list[str] | None, prog: str, description: str, make_node: Callable[[], N]) -> N:
    """Parse ``--help``, init rclpy, build the node (bad input, a ValueError or a rejected parameter: its
    message and exit 2), spin it on an EventsExecutor until its ``done`` flag, Ctrl-C or shutdown, then
    destroy it and shut rclpy down; returns the node (its state says how the run went)."""
    argv = sys.argv if argv is None else argv
    argparse.ArgumentParser(prog=prog, description=description).parse_args(remove_ros_args(argv)[1:])
    rclpy.init(args=argv)
    try:
        node = make_node()
    except (ValueError, InvalidParameterValueException) as error:
        print(f"{prog}: {error}", file=sys.stderr)
        rclpy.try_shutdown()
        sys.exit(2)
    executor = EventsExecutor()
    executor.add_node(node)
    try:
        while rclpy.ok() and not node.done:
            executor.spin_once(timeout_sec=0.1)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
    return node
