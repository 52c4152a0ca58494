"""The ``teleop`` node: a person drives one vehicle from the terminal (keys in rampgame_observers.keyboard).

Publishes DriverInput on /driver_input at every key press (and, after the first key, once a
second, so that the held input survives a lost message; before the first key SUMO drives) and shows the
vehicle's speed and lane from
/legacy_states. The bridge must name the same vehicle in ``scenario.bridge.human_vehicle``
and should run with ``scenario.bridge.realtime: true`` (scripts/drive.sh does both).
"""

from __future__ import annotations

import os
import select
import sys
import termios
import tty

from rampgame_msgs.msg import DriverInput, RunStatus, VehicleStates
from rclpy.node import Node

from rampgame_observers.keyboard import HELP, Pedals, split_keys
from rampgame_wire.node_main import run_node
from rampgame_wire.enums import LANE_RAMP
from rampgame_wire.protocol import INPUT_QOS, STEP_QOS, TOPIC_DRIVER_INPUT, TOPIC_LEGACY_STATES, TOPIC_RUN_STATUS

LANE_NAMES = {LANE_RAMP: "ramp/acceleration lane"}


class TeleopNode(Node):
    """Reads keys from a file descriptor (the terminal) and drives ``vehicle_id``."""

    def __init__(self, key_fd: int, out=sys.stdout, **kwargs) -> None:
        super().__init__("teleop", **kwargs)
        self.declare_parameter("vehicle_id", "")
        self.declare_parameter("acceleration_step", 1.0)
        self.vehicle_id = self.get_parameter("vehicle_id").value
        if not self.vehicle_id:
            raise ValueError("vehicle_id must name the vehicle to drive (as scenario.bridge.human_vehicle)")
        self.pedals = Pedals(step=float(self.get_parameter("acceleration_step").value))
        self.done = False
        self.run_finished = False
        self.pressed = False  # until the first key, SUMO's driver model drives the vehicle
        self._fd, self._out = key_fd, out
        self._state = "waiting for the vehicle to enter"
        self._pub = self.create_publisher(DriverInput, TOPIC_DRIVER_INPUT, INPUT_QOS)
        self.create_subscription(VehicleStates, TOPIC_LEGACY_STATES, self._on_states, STEP_QOS)
        self.create_subscription(RunStatus, TOPIC_RUN_STATUS, self._on_status, STEP_QOS)
        self.create_timer(0.02, self._read_keys)
        self.create_timer(1.0, self._heartbeat)
        self.create_timer(0.2, self._show)
        print(f"driving {self.vehicle_id}: {HELP}", file=out, flush=True)

    def _read_keys(self) -> None:
        while select.select([self._fd], [], [], 0)[0]:
            data = os.read(self._fd, 64).decode(errors="ignore")
            if not data:
                self.done = True  # end of input
                return
            for key in split_keys(data):
                result = self.pedals.press(key)
                if result is None:
                    self.done = True
                    return
                self.pressed = True
                self._publish(result[1])

    def _heartbeat(self) -> None:
        if self.pressed:
            self._publish(0)

    def _publish(self, lane_change: int) -> None:
        msg = DriverInput(vehicle_id=self.vehicle_id, acceleration=self.pedals.acceleration, lane_change=lane_change)
        msg.header.stamp = self.get_clock().now().to_msg()
        self._pub.publish(msg)

    def _on_status(self, msg: RunStatus) -> None:
        if msg.finished:
            self.done = self.run_finished = True

    def _on_states(self, msg: VehicleStates) -> None:
        if self.vehicle_id in msg.id:
            i = msg.id.index(self.vehicle_id)
            lane = LANE_NAMES.get(msg.lane[i], f"lane {msg.lane[i]}")
            self._state = f"t {msg.header.stamp.sec:5d} s  speed {msg.speed[i]:5.2f} m/s  {lane}  s {msg.s[i]:7.1f} m"

    def _show(self) -> None:
        print(f"\r{self._state}  acceleration set {self.pedals.acceleration:+.1f} m/s^2   ", end="", file=self._out,
              flush=True)


def main(args: list[str] | None = None) -> None:
    """Entry point of the ``teleop`` executable (needs a terminal): exit 0 when the run finished,
    130 when the person quit (q, Ctrl-C) before."""
    fd = sys.stdin.fileno()
    saved: list = []

    def make_node() -> TeleopNode:
        if not os.isatty(fd):
            raise ValueError("standard input is not a terminal (run it in a terminal or tmux)")
        node = TeleopNode(fd)
        saved.append(termios.tcgetattr(fd))
        tty.setcbreak(fd)
        return node

    try:
        node = run_node(args, "teleop", f"Drive the vehicle named by the vehicle_id parameter from this terminal. "
                        f"{HELP}", make_node)
    finally:
        if saved:
            termios.tcsetattr(fd, termios.TCSADRAIN, saved[0])
    print("\nthe run finished" if node.run_finished else "\nyou quit")
    sys.exit(0 if node.run_finished else 130)
