"""Helpers for tests that spin nodes: bounded waits, never fixed sleeps."""

from __future__ import annotations

import time
from collections.abc import Callable

from rclpy.executors import Executor
from rclpy.experimental import EventsExecutor
from rclpy.node import Node
from rclpy.parameter import Parameter

from conftest import REPO
from rampgame_wire.config import flatten


def installed_executable(package: str, name: str) -> str:
    """An installed executable of the workspace (what ``ros2 run package name`` would start)."""
    return str(REPO / "ros_ws" / "install" / package / "lib" / package / name)


def spin_until(executor: Executor, done: Callable[[], bool], timeout_sec: float = 10.0) -> bool:
    """Spin ``executor`` until ``done()`` holds or ``timeout_sec`` of wall time pass."""
    end_time = time.monotonic() + timeout_sec
    while not done():
        if time.monotonic() >= end_time:
            return False
        executor.spin_once(timeout_sec=0.05)
    return True


def bridge_parameters(scenario, out, **extra) -> list[Parameter]:
    """The in-process bridge's parameter overrides: ``scenario``, its outputs into ``out``, a 10 s start-up timeout,
    and ``extra`` (parameter name -> value)."""
    values = {f"scenario.{k}": v for k, v in flatten(scenario).items()}
    values.update({"output_dir": str(out), "startup_timeout": 10.0, **extra})
    return [Parameter(k, value=v) for k, v in values.items()]


def run_until_done(context, bridge, *nodes: Node, timeout_sec: float) -> None:
    """Spin the in-process bridge and ``nodes`` on one EventsExecutor (the composed graph's) until its run is done
    (asserted within ``timeout_sec``), let the last messages land, then destroy them all."""
    executor = EventsExecutor(context=context)
    for node in (bridge, *nodes):
        executor.add_node(node)
    try:
        assert spin_until(executor, lambda: bridge.done, timeout_sec=timeout_sec)
        spin_until(executor, lambda: False, timeout_sec=0.5)  # let the last messages land
    finally:
        for node in (*nodes, bridge):
            node.destroy_node()
