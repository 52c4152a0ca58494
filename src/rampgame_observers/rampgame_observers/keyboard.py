"""A person's keys turned into driving input, without ROS or a terminal (the teleop node's logic).

Keys: w / up arrow: accelerate harder (or brake less) by one step; s / down arrow: the
opposite; space: coast (0 m/s^2); a / left arrow: change one lane to the left; d / right arrow:
one lane to the right; q: quit. The acceleration is held until the next key.
"""

from __future__ import annotations

from dataclasses import dataclass

ARROWS = {"\x1b[A": "w", "\x1b[B": "s", "\x1b[D": "a", "\x1b[C": "d"}
HELP = "w/s or up/down: accelerate/brake  a/d or left/right: lane left/right  space: coast  q: quit"


def split_keys(data: str) -> list[str]:
    """The keys in a chunk of terminal input, arrow escape sequences mapped to w/s/a/d."""
    keys, i = [], 0
    while i < len(data):
        chunk = data[i:i + 3]
        if chunk in ARROWS:
            keys.append(ARROWS[chunk])
            i += 3
        else:
            keys.append(data[i])
            i += 1
    return keys


@dataclass
class Pedals:
    """The held acceleration setpoint and one-off lane-change requests."""

    step: float = 1.0          # m/s^2 per key press
    min_accel: float = -5.0
    max_accel: float = 3.0
    acceleration: float = 0.0

    def press(self, key: str) -> tuple[float, int] | None:
        """(acceleration, lane change) after ``key``; None for quit; the unchanged input for other keys."""
        lane_change = 0
        if key == "q":
            return None
        if key == "w":
            self.acceleration = min(self.max_accel, self.acceleration + self.step)
        elif key == "s":
            self.acceleration = max(self.min_accel, self.acceleration - self.step)
        elif key == " ":
            self.acceleration = 0.0
        elif key == "a":
            lane_change = 1
        elif key == "d":
            lane_change = -1
        return self.acceleration, lane_change
