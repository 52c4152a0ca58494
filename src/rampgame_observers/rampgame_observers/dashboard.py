"""The ``run_dashboard`` node: one live terminal line about a long run.

Sim time, real-time factor (over the last few seconds of wall time), vehicles in the network,
CAVs controlled (and orphaned), games per simulated second, collisions and fallback steps so
far, from /run_status and /game_decisions. :class:`Dashboard` is the arithmetic, apart from ROS.
"""

from __future__ import annotations

import sys
import time
from collections import deque

from rampgame_msgs.msg import GameDecisions, RunStatus
from rclpy.node import Node

from rampgame_wire.node_main import run_node
from rampgame_wire import protocol as p

WINDOW_S = 5.0  # s of wall time over which the rates are measured


class Dashboard:
    """Rates and counts of a run from its status messages and game counts."""

    def __init__(self, step_length: float = 0.02) -> None:
        self.step_length = step_length
        self.status: RunStatus | None = None
        self._samples: deque[tuple[float, float, int]] = deque()  # (wall s, sim s, games so far)
        self.games = 0

    def add_games(self, count: int) -> None:
        """Count the games of one GameDecisions batch."""
        self.games += count

    def add_status(self, msg: RunStatus, wall: float) -> None:
        """Take one /run_status at wall time ``wall`` (s)."""
        self.status = msg
        self._samples.append((wall, msg.step * self.step_length, self.games))
        while len(self._samples) > 2 and wall - self._samples[0][0] > WINDOW_S:
            self._samples.popleft()

    def rates(self) -> tuple[float, float]:
        """(real-time factor, games per simulated second) over the window; NaN before two samples."""
        if len(self._samples) < 2:
            return float("nan"), float("nan")
        (w0, s0, g0), (w1, s1, g1) = self._samples[0], self._samples[-1]
        rtf = (s1 - s0) / (w1 - w0) if w1 > w0 else float("nan")
        games = (g1 - g0) / (s1 - s0) if s1 > s0 else float("nan")
        return rtf, games

    def line(self) -> str:
        """The dashboard line."""
        s = self.status
        if s is None:
            return "waiting for /run_status ..."
        rtf, games = self.rates()
        return (f"t {s.step * self.step_length:7.1f} s | RTF {rtf:5.1f}x | vehicles {s.vehicles_in_network:3d} | "
                f"CAVs controlled {s.cavs_controlled:3d} (orphaned {s.orphaned_cavs}) | games/s {games:6.1f} | "
                f"collisions {s.collisions} | fallback steps {s.fallback_steps}"
                + (" | finished" if s.finished else ""))


class DashboardNode(Node):
    """Prints :meth:`Dashboard.line` every ``refresh`` s (over itself, on a terminal)."""

    def __init__(self, out=sys.stderr, **kwargs) -> None:
        super().__init__("run_dashboard", **kwargs)
        self.declare_parameter("refresh", 0.5)
        self.declare_parameter("scenario.bridge.step_length", 0.02)
        self.dashboard = Dashboard(self.get_parameter("scenario.bridge.step_length").value)
        self.done = False
        self._out = out
        self._end = "\r" if out.isatty() else "\n"
        self.create_subscription(RunStatus, p.TOPIC_RUN_STATUS, self._on_status, p.STEP_QOS)
        self.create_subscription(GameDecisions, p.TOPIC_DECISIONS,
                                 lambda m: self.dashboard.add_games(len(m.decisions)), p.STEP_QOS)
        self.create_timer(self.get_parameter("refresh").value, self.show)

    def _on_status(self, msg: RunStatus) -> None:
        self.dashboard.add_status(msg, time.monotonic())
        if msg.finished:
            self.show()
            self.done = True

    def show(self) -> None:
        """Print the line now."""
        print(self.dashboard.line(), end=self._end, file=self._out, flush=True)


def main(args: list[str] | None = None) -> None:
    """Entry point of ``run_dashboard``."""
    run_node(args, "run_dashboard", "A live line about the running scenario (on standard error).", DashboardNode)
    print(file=sys.stderr)
