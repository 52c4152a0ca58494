"""The V2V channel model: which declared messages reach their recipient, and when.

A message that CAV ``a`` declares as sent to ``b`` at step k is delivered at step
``k + delay_steps`` if ``b`` is a CAV, the two were within ``range`` of each other at step k,
and a loss draw keyed by (seed, sender, recipient, kind, k) does not drop it. The draw is a
hash, not a stateful stream, so it is the same whoever hosts the agents and in whatever
order the declarations arrive.
"""

from __future__ import annotations

import hashlib
import math
from collections import defaultdict

from rampgame_wire.records import Delivery

from sumo_bridge.scenario import V2VChannelConfig


def loss_draw(seed: int, sender: str, recipient: str, kind: int, step: int) -> float:
    """A uniform number in [0, 1) fixed by the message's identity."""
    digest = hashlib.blake2b(f"{seed}|{sender}|{recipient}|{kind}|{step}".encode(), digest_size=8).digest()
    return int.from_bytes(digest, "big") / 2 ** 64


class V2VChannel:
    """Schedules declared messages for delivery; counts what was dropped and why."""

    def __init__(self, config: V2VChannelConfig, seed: int) -> None:
        self.config = config
        self.seed = seed
        self._due: dict[int, list[Delivery]] = defaultdict(list)
        self.sent = 0
        self.lost = 0
        self.out_of_range = 0

    def submit(self, step: int, declared: list[tuple[str, str, int]],
               positions: dict[str, tuple[float, float]], cavs: set[str]) -> None:
        """Take the (sender, recipient, kind) messages declared at ``step``; positions are map x/y."""
        for sender, recipient, kind in declared:
            if recipient not in cavs or sender not in positions:
                continue  # a legacy vehicle has no radio: nothing to deliver, nothing lost
            self.sent += 1
            (xs, ys), (xr, yr) = positions[sender], positions[recipient]
            if math.hypot(xs - xr, ys - yr) > self.config.range:
                self.out_of_range += 1
                continue
            if self.config.loss > 0 and loss_draw(self.seed, sender, recipient, kind, step) < self.config.loss:
                self.lost += 1
                continue
            self._due[step + self.config.delay_steps].append(Delivery(recipient, sender, kind, step))

    def due(self, step: int, active: set[str]) -> list[Delivery]:
        """Deliveries for ``step`` to recipients still in the network, in a fixed order."""
        return sorted(d for d in self._due.pop(step, ()) if d.recipient in active)
