"""The bridge's side of the lockstep protocol, without ROS: whom it waits for, and when it stops waiting.

At step k the bridge has published the step and waits until every active CAV has a valid command for
k (:class:`LockstepSession`). A CAV whose command is still missing when ``command_timeout`` expires is
an *orphan*: SUMO drives it and the bridge no longer waits for it, so a dead host costs one timeout, not
one per step. The host expected to command it (the one that drove it last, else a fleet of its
partition) is marked *gone*, and the CAVs of a gone host's partition that enter later are orphans at
once. A command for an orphan makes the bridge wait for it again; a gone host that answers is back.
A recorder paces the bridge (:class:`RecorderWindow`): the bridge stays within ``window`` steps of the
last step the recorder holds whole, and gives a recorder up that stays silent too long. Before step 0
the bridge waits for its readers and the agents' command writers by name (:class:`StartupGate`), so a
reader nobody expects (a monitoring tool) cannot stand in for one it waits for. Time comes from an
injected clock: the tests drive every fault without DDS (``test/test_bridge_lockstep.py``).
"""

from __future__ import annotations

from collections.abc import Callable, Collection, Iterable, Sequence
from dataclasses import dataclass, field

from rampgame_wire.partitions import partition_of

Clock = Callable[[], float]


class LockstepSession:
    """Whom the bridge waits for at each step: the active CAVs with no valid command yet, less the orphans."""

    def __init__(self, command_timeout: float, clock: Clock, lease: Callable[[str], str | None]) -> None:
        """``lease(vehicle)``: the host whose command drove the CAV in the last step, or None."""
        self.command_timeout = command_timeout
        self._clock = clock
        self._lease = lease
        self.orphans: set[str] = set()      # CAVs whose host missed a deadline: not waited for
        self.gone_hosts: set[str] = set()   # hosts that missed a deadline and have not answered since
        self._partitions: dict[str, tuple[int, int]] = {}  # fleet host -> (partition index, partition count)
        self._active: tuple[str, ...] = ()
        self._answered: set[str] = set()
        self.deadline = 0.0

    def begin_step(self, active_cavs: Sequence[str], entered: Iterable[str]) -> None:
        """A step went out: wait for ``active_cavs`` from now; a gone host's CAVs among ``entered`` are orphans."""
        self._active = tuple(active_cavs)
        self._answered = set()
        self.orphans.intersection_update(self._active)
        if self.gone_hosts:
            self.orphans.update(v for v in entered if self.owner(v) in self.gone_hosts)
        self.deadline = self._clock() + self.command_timeout

    def answer(self, host: str, valid: Iterable[str], commanded: Iterable[str],
               partition: tuple[int, int] | None = None) -> tuple[bool, set[str]]:
        """A command batch from ``host`` (a fleet names its ``partition``): ``valid`` the CAVs it validly commands
        for this step, ``commanded`` every CAV it commands (stale ones too). Returns whether the host was gone
        and is back, and the orphans it brings back."""
        if partition is not None:
            self._partitions[host] = partition
        back = host in self.gone_hosts
        self.gone_hosts.discard(host)
        returning = self.orphans.intersection(commanded)
        self.orphans -= returning
        self._answered.update(valid)
        return back, returning

    def complete(self) -> bool:
        """Whether every active CAV has a valid command or is an orphan."""
        answered, orphans = self._answered, self.orphans
        return all(v in answered or v in orphans for v in self._active)

    def timed_out(self) -> bool:
        """Whether the step's deadline has passed."""
        return self._clock() >= self.deadline

    def give_up(self) -> tuple[list[str], set[str]]:
        """Stop waiting: the missing CAVs become orphans and their hosts gone. Returns the missing CAVs and the
        hosts newly marked gone."""
        missing = [v for v in self._active if v not in self._answered and v not in self.orphans]
        self.orphans.update(missing)
        gone = {h for h in map(self.owner, missing) if h is not None} - self.gone_hosts
        self.gone_hosts |= gone
        return missing, gone

    def owner(self, vehicle_id: str) -> str | None:
        """The host expected to command a CAV: the one that drove it last, else a fleet of its partition (a live
        one first: a restarted fleet takes its partition back)."""
        host = self._lease(vehicle_id)
        if host is not None:
            return host
        fleets = [h for h, (index, count) in self._partitions.items() if partition_of(vehicle_id, count) == index]
        return next((h for h in fleets if h not in self.gone_hosts), fleets[0] if fleets else None)


@dataclass
class RecorderWindow:
    """How far the bridge may run ahead of a recorder, and when it gives a silent recorder up."""

    window: int                 # steps ahead of the last step the recorder holds whole
    silence_timeout: float      # s a recorder may stay silent while the bridge waits for it
    clock: Clock
    recorded: int = -1          # the last step the recorder holds whole
    lost: bool = False
    _heard: float = field(default=0.0, repr=False)
    _waiting_since: float | None = field(default=None, repr=False)

    def progress(self, step: int) -> None:
        """The recorder holds every step up to ``step``."""
        self.recorded = max(self.recorded, step)
        self._heard = self.clock()

    def keeps_up(self, step: int) -> bool:
        """Whether the bridge may publish after ``step`` now. Once it has waited ``silence_timeout`` since the
        later of the wait's start and the recorder's last word, the recorder is given up (``lost``) and the
        bridge goes on without it."""
        if self.lost or step - self.recorded <= self.window:
            self._waiting_since = None
            return True
        now = self.clock()
        if self._waiting_since is None:
            self._waiting_since = now
        if now - max(self._waiting_since, self._heard) > self.silence_timeout:
            self.lost = True
        return False


def readers_ready(expected: Collection[str], discovered: Collection[str], matched: int) -> bool:
    """Whether every ``expected`` endpoint (by node name) is among the ``discovered`` ones and every discovered one
    is matched: a count alone would let a foreign endpoint (a monitoring tool) stand in for an expected one."""
    return set(expected) <= set(discovered) and matched >= len(discovered)


@dataclass
class StartupGate:
    """Step 0 waits until the expected readers and command writers are there, at most ``timeout`` s."""

    timeout: float
    clock: Clock
    _deadline: float | None = field(default=None, repr=False)

    def decide(self, ready: bool) -> str | None:
        """"start" when ``ready``, "late" when the timeout is over without it (start anyway), else None (wait)."""
        if self._deadline is None:
            self._deadline = self.clock() + self.timeout
        if ready:
            return "start"
        return "late" if self.clock() >= self._deadline else None
