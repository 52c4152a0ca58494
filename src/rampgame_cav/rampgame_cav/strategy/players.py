"""Module 3, player identification, and the V2V memory the cooperative game needs.

The ego invites every radar-detected competitor. A vehicle that sends anything back (a
response, or an invitation of its own) is a CAV; one that stays silent for
``identification_timeout_steps`` after the first invitation is legacy. The classification
is cached per track id.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import Enum

from rampgame_cav.strategy.model import V2VMessage


class PlayerKind(Enum):
    """What the ego knows about a competitor."""

    UNKNOWN = "unknown"
    CAV = "cav"
    LEGACY = "legacy"


@dataclass(slots=True)
class SharedCosts:
    """Both players' costs of one pair's game as sent at one step (Table 2's inputs)."""

    step: int
    ego_s: float
    ego_cost_lead: float
    ego_cost_follow: float
    competitor_s: float
    competitor_cost_lead: float
    competitor_cost_follow: float


class PlayerRegistry:
    """Per-ego memory of invitations, classifications and the costs both sides shared."""

    def __init__(self, timeout_steps: int, max_age_steps: int) -> None:
        self._timeout = timeout_steps
        self._max_age = max_age_steps
        self._first_invited: dict[str, int] = {}
        self._kind: dict[str, PlayerKind] = {}
        self._sent: dict[str, dict[int, tuple[float, float, float]]] = {}
        self._received: dict[str, dict[int, V2VMessage]] = {}
        self.latest: dict[str, V2VMessage] = {}

    def kind(self, track_id: str, step: int) -> PlayerKind:
        """The classification of ``track_id`` at ``step`` (silence past the timeout: legacy)."""
        known = self._kind.get(track_id)
        if known is not None:
            return known
        first = self._first_invited.get(track_id)
        if first is not None and step - first >= self._timeout:
            self._kind[track_id] = PlayerKind.LEGACY
            return PlayerKind.LEGACY
        return PlayerKind.UNKNOWN

    def receive(self, message: V2VMessage) -> None:
        """Record a delivered message: its sender is a CAV."""
        self._kind[message.sender] = PlayerKind.CAV
        self._received.setdefault(message.sender, {})[message.sent_step] = message
        latest = self.latest.get(message.sender)
        if latest is None or message.sent_step >= latest.sent_step:
            self.latest[message.sender] = message

    def record_sent(self, recipient: str, step: int, ego_s: float, cost_lead: float, cost_follow: float) -> None:
        """Remember what the ego told ``recipient`` at ``step`` (the first one starts the timeout)."""
        self._first_invited.setdefault(recipient, step)
        self._sent.setdefault(recipient, {})[step] = (ego_s, cost_lead, cost_follow)

    def shared_costs(self, competitor: str, step: int) -> SharedCosts | None:
        """Costs of the latest step at which both sides sent theirs, if recent enough.

        Both CAVs of a pair hold the same two messages for that step (each its own as sent and
        the other's as received), so both solve Eq. 10 on identical numbers; when loss or delay
        leaves them with different latest steps, each uses the newest step it holds for both.
        """
        sent = self._sent.get(competitor)
        received = self._received.get(competitor)
        if not sent or not received:
            return None
        for m in range(step, step - self._max_age - 1, -1):
            message = received.get(m)
            if message is None or m not in sent or not message.has_costs:
                continue
            ego_s, lead, follow = sent[m]
            if math.isnan(lead) or math.isnan(follow):
                continue
            return SharedCosts(m, ego_s, lead, follow, message.s, message.cost_lead, message.cost_follow)
        return None

    def forget_old(self, step: int) -> None:
        """Every ``max_age`` steps, drop sent and received costs older than the age limit."""
        if step % self._max_age:
            return
        horizon = step - self._max_age
        for table in (*self._sent.values(), *self._received.values()):
            for m in [m for m in table if m < horizon]:
                del table[m]
