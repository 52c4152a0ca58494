"""Shared fixtures: a private rclpy context per test, initialised and always shut down."""

from __future__ import annotations

import itertools
import os
import random
from collections.abc import Iterator
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
# The tests' DDS domains, in turn from a random start: no two tests of a session within 100 of each other share
# one (a process a test left behind cannot talk to a later test), and none is a run's automatic domain (1..99).
_FIRST_DOMAIN = random.randrange(100)
_TEST_DOMAINS = itertools.cycle([100 + (_FIRST_DOMAIN + i) % 100 for i in range(100)])


@pytest.fixture
def ros_context() -> Iterator[object]:
    """A fresh rclpy Context on a DDS domain of its own, shut down after the test."""
    import rclpy
    from rclpy.context import Context

    context = Context()
    domain = next(_TEST_DOMAINS)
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


def pytest_terminal_summary(terminalreporter) -> None:
    """Name every skipped test and why, so that a skip is never silent (a missing tmux, CAP_NET_ADMIN, ...)."""
    skipped = terminalreporter.stats.get("skipped", [])
    if skipped:
        terminalreporter.section(f"{len(skipped)} skipped tests")
        for report in skipped:
            reason = report.longrepr[2] if isinstance(report.longrepr, tuple) else str(report.longrepr)
            terminalreporter.line(f"{report.nodeid}: {reason}")


def pytest_report_header(config) -> str:
    return f"rampgame repo: {REPO}; RMW: {os.environ.get('RMW_IMPLEMENTATION', 'default')}"
