"""Shared fixtures: a private rclpy context per test, initialised and always shut down."""

from __future__ import annotations

import os
import uuid
from collections.abc import Iterator
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]


@pytest.fixture
def ros_context() -> Iterator[object]:
    """A fresh rclpy Context on a DDS domain of its own, shut down after the test."""
    import rclpy
    from rclpy.context import Context

    context = Context()
    domain = int(uuid.uuid4().int % 100) + 100  # 100..199, away from the default 0
    rclpy.init(context=context, domain_id=domain)
    try:
        yield context
    finally:
        rclpy.try_shutdown(context=context)


@pytest.fixture
def tmp_out(tmp_path: Path) -> Path:
    """An output folder for one test."""
    out = tmp_path / "out"
    out.mkdir()
    return out


def pytest_report_header(config) -> str:
    return f"rampgame repo: {REPO}; RMW: {os.environ.get('RMW_IMPLEMENTATION', 'default')}"
