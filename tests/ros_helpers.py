"""Helpers for tests that spin nodes: bounded waits, never fixed sleeps."""

from __future__ import annotations

import time
from collections.abc import Callable

from rclpy.executors import Executor

from conftest import REPO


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
