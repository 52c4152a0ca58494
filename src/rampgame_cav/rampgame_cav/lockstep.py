"""An agent host's side of the lockstep protocol, without ROS: when a step's inputs are complete, and the V2V
mailbox. The fleet node feeds it what arrives over DDS, direct mode what the scenario run hands over; both
then compute exactly the steps it releases, with exactly the messages it delivers.

A host computes step k once it holds the bridge's step record for k and, if it hosts an active CAV, the
step's states and radar and every V2V message the record lists as due at k to one of its CAVs, each
identified by its key (recipient, sender, kind, sent step): arrival order across topics never matters.
A host that joins a running bridge starts at the first step it holds whole; a message sent before that,
or one that arrived malformed, is lost (never waited for). States and radar payloads are opaque here:
what a host keeps of them is its adapter's business.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

from rampgame_wire.records import V2VMessage

V2VKey = tuple[str, str, int, int]  # recipient, sender, kind, sent step
KEEP_V2V_STEPS = 1000  # a message is forgotten this many steps after it was sent (it was lost: 20 s)


@dataclass(frozen=True, slots=True)
class StepNotice:
    """What the bridge says of step ``step`` (StepInfo.msg): the CAVs it waits for, those that left, the V2V due."""

    step: int
    active_cavs: tuple[str, ...]
    left: tuple[str, ...] = ()
    deliveries: tuple[V2VKey, ...] = ()


class V2VMailbox:
    """V2V messages by key until they are delivered, malformed ones as lost."""

    def __init__(self, keep_steps: int = KEEP_V2V_STEPS) -> None:
        self._keep = keep_steps
        self._messages: dict[V2VKey, V2VMessage] = {}
        self._dropped: set[V2VKey] = set()
        self.malformed = 0

    def put(self, key: V2VKey, message: V2VMessage) -> None:
        """A message that arrived."""
        self._messages[key] = message

    def drop(self, key: V2VKey) -> None:
        """A message that arrived malformed: a CAV cannot trust it, it counts as lost."""
        self._dropped.add(key)
        self.malformed += 1

    def collect(self, due: Sequence[V2VKey], joined_at: int = 0) -> dict[str, list[V2VMessage]] | None:
        """The messages ``due`` by recipient, in ``due``'s order, taken out of the mailbox; None (nothing taken)
        while one of them may still come. Lost: malformed ones and those sent before ``joined_at``."""
        wanted = [key for key in due if key not in self._dropped and (key in self._messages or key[3] >= joined_at)]
        if any(key not in self._messages for key in wanted):
            return None
        inbox: dict[str, list[V2VMessage]] = {}
        for key in wanted:
            inbox.setdefault(key[0], []).append(self._messages.pop(key))
        return inbox

    def forget_before(self, step: int) -> None:
        """Drop what was sent more than ``keep_steps`` before ``step`` (lost on the way, never to be delivered)."""
        horizon = step - self._keep
        if self._messages:
            for key in [key for key in self._messages if key[3] < horizon]:
                del self._messages[key]
        if self._dropped:
            self._dropped = {key for key in self._dropped if key[3] >= horizon}


@dataclass(frozen=True, slots=True)
class WholeStep:
    """A step whose inputs a host holds whole."""

    record: StepNotice
    hosted: list[str]       # the active CAVs this host commands
    states: Any             # the step's CAV states (None when it hosts no active CAV)
    radar: Any              # the step's radar returns (likewise)
    inbox: dict[str, list[V2VMessage]]


@dataclass
class StepAssembler:
    """Collects a host's inputs step by step and releases each step, in order, once it is complete."""

    hosts: Callable[[str], bool]   # whether this host commands a CAV
    mailbox: V2VMailbox = field(default_factory=V2VMailbox)
    first_step: int | None = None  # the first step this host computed (it may have joined a running bridge)
    next_step: int = 0
    _records: dict[int, StepNotice] = field(default_factory=dict, repr=False)
    _states: dict[int, Any] = field(default_factory=dict, repr=False)
    _radar: dict[int, Any] = field(default_factory=dict, repr=False)

    def add_record(self, record: StepNotice) -> None:
        """The bridge's record of a step."""
        self._records[record.step] = record

    def add_states(self, step: int, states: Any) -> None:
        """A step's CAV states."""
        self._states[step] = states

    def add_radar(self, step: int, radar: Any) -> None:
        """A step's radar returns."""
        self._radar[step] = radar

    def next_ready(self) -> WholeStep | None:
        """The next step if its inputs are complete (the host then computes it), else None."""
        if self.first_step is None:
            whole = set(self._records).intersection(self._states, self._radar)
            if not whole:
                return None
            self.first_step = self.next_step = min(whole)
        k = self.next_step
        record = self._records.get(k)
        if record is None:
            return None
        hosted = [v for v in record.active_cavs if self.hosts(v)]
        states = radar = None
        inbox: dict[str, list[V2VMessage]] = {}
        if hosted:
            states, radar = self._states.get(k), self._radar.get(k)
            if states is None or radar is None:
                return None
            collected = self.mailbox.collect([key for key in record.deliveries if self.hosts(key[0])],
                                             self.first_step)
            if collected is None:
                return None
            inbox = collected
        for table in (self._records, self._states, self._radar):
            for step in [step for step in table if step <= k]:
                del table[step]
        self.mailbox.forget_before(k)
        self.next_step = k + 1
        return WholeStep(record, hosted, states, radar, inbox)
