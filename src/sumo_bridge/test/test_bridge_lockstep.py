"""The bridge's lockstep policy without DDS, a fault of docs/reliability.md per case, on a hand-driven clock."""

from __future__ import annotations

import pytest

from rampgame_wire.partitions import partition_of
from sumo_bridge.lockstep import LockstepSession, RecorderWindow, StartupGate, readers_ready


class Clock:
    def __init__(self) -> None:
        self.now = 0.0

    def __call__(self) -> float:
        return self.now


def _session(clock: Clock, leases: dict[str, str] | None = None) -> LockstepSession:
    leases = leases if leases is not None else {}
    return LockstepSession(command_timeout=10.0, clock=clock, lease=leases.get)


def test_a_step_is_complete_when_every_active_cav_has_a_valid_command():
    clock, session = Clock(), None
    session = _session(clock)
    session.begin_step(["a", "b"], entered=["a", "b"])
    assert not session.complete()
    session.answer("fleet", valid=["a"], commanded=["a", "x"])
    assert not session.complete()          # a bad command (x) answers for nothing
    session.answer("fleet", valid=["b"], commanded=["b"])
    assert session.complete() and not session.timed_out()
    session.begin_step([], entered=[])
    assert session.complete()              # no CAV: nothing to wait for


def test_a_killed_fleet_costs_one_timeout_then_its_partition_is_not_waited_for():
    # a fleet of partition 0 of 2 drives a and b, then dies; its CAVs become orphans within one timeout
    clock = Clock()
    ours = [v for v in (f"main.{i}" for i in range(40)) if partition_of(v, 2) == 0]
    theirs = [v for v in (f"main.{i}" for i in range(40)) if partition_of(v, 2) == 1]
    leases = {ours[0]: "fleet_0", ours[1]: "fleet_0"}
    session = _session(clock, leases)
    session.begin_step([ours[0], ours[1]], entered=[])
    session.answer("fleet_0", valid=[ours[0], ours[1]], commanded=[ours[0], ours[1]], partition=(0, 2))
    session.answer("fleet_1", valid=[], commanded=[], partition=(1, 2))
    assert session.complete()
    session.begin_step([ours[0], ours[1]], entered=[])
    clock.now = 9.99
    assert not session.timed_out()
    clock.now = 10.0
    assert session.timed_out()
    missing, gone = session.give_up()
    assert missing == [ours[0], ours[1]] and gone == {"fleet_0"} and session.orphans == {ours[0], ours[1]}
    assert session.complete()
    # the next steps need no timeout: the orphans are not waited for, nor a new CAV of the gone fleet's
    # partition; a new CAV of the live fleet's partition is
    leases.clear()  # a missed step ends a lease
    session.begin_step([ours[0], ours[1], ours[2], theirs[0]], entered=[ours[2], theirs[0]])
    assert session.orphans == {ours[0], ours[1], ours[2]} and not session.complete()
    session.answer("fleet_1", valid=[theirs[0]], commanded=[theirs[0]], partition=(1, 2))
    assert session.complete()
    # orphans that left are forgotten
    session.begin_step([theirs[0]], entered=[])
    assert session.orphans == set()


def test_a_restarted_fleet_takes_its_cavs_back_with_a_stale_command():
    clock = Clock()
    session = _session(clock, {"a": "old"})
    session.begin_step(["a"], entered=["a"])
    clock.now = 10.0
    session.give_up()
    assert session.gone_hosts == {"old"}
    session.begin_step(["a"], entered=[])
    # the new fleet's first command is for a step already past: not valid, but it brings its CAV back
    back, returning = session.answer("new", valid=[], commanded=["a"])
    assert (back, returning) == (False, {"a"}) and not session.complete()  # waited for again from now on
    back, _ = session.answer("old", valid=["a"], commanded=["a"])
    assert back and session.gone_hosts == set() and session.complete()


def test_a_host_silent_for_40_steps_costs_one_timeout_not_40():
    clock = Clock()
    session = _session(clock, {"a": "host"})
    timeouts = 0
    for step in range(40):
        session.begin_step(["a"], entered=[])
        if not session.complete():
            clock.now += session.command_timeout
            assert session.timed_out()
            session.give_up()
            timeouts += 1
        clock.now += 0.02
    assert timeouts == 1 and session.orphans == {"a"}
    session.begin_step(["a"], entered=[])
    session.answer("host", valid=["a"], commanded=["a"])
    assert session.orphans == set() and session.complete() and session.gone_hosts == set()


def test_a_stalled_agent_costs_its_own_cav_alone():
    clock = Clock()
    session = _session(clock)
    session.begin_step(["a", "stalled"], entered=["a", "stalled"])
    session.answer("fleet", valid=["a"], commanded=["a"])
    clock.now = 10.0
    missing, gone = session.give_up()
    assert missing == ["stalled"] and gone == set()  # no host known for it: none marked gone
    session.begin_step(["a", "stalled"], entered=[])
    session.answer("fleet", valid=["a"], commanded=["a"])
    assert session.complete()


def test_the_bridge_stays_within_the_recorders_window_and_gives_a_silent_one_up():
    clock = Clock()
    window = RecorderWindow(window=500, silence_timeout=30.0, clock=clock)
    assert window.keeps_up(499) and not window.keeps_up(500)  # nothing recorded yet (-1): up to 500 steps ahead
    window.progress(100)
    assert window.keeps_up(600) and not window.keeps_up(601)
    clock.now = 20.0
    assert not window.keeps_up(601)       # waiting since t = 20
    clock.now = 45.0
    window.progress(120)                  # a word from the recorder restarts the silence
    assert window.keeps_up(620) and not window.keeps_up(621)
    clock.now = 75.0
    assert not window.keeps_up(621) and not window.lost  # 30 s since its last word: not yet over
    clock.now = 75.01
    assert not window.keeps_up(621) and window.lost
    assert window.keeps_up(10_000)        # given up: the run goes on without it


def test_startup_waits_for_the_expected_readers_by_name():
    # a monitoring tool (ros2 topic echo) matched before the recorder: a count would say ready, names do not
    assert not readers_ready({"run_recorder"}, ["_ros2cli_echo"], matched=1)
    assert not readers_ready({"run_recorder"}, ["_ros2cli_echo", "run_recorder"], matched=1)  # one not matched
    assert readers_ready({"run_recorder"}, ["_ros2cli_echo", "run_recorder"], matched=2)
    assert readers_ready(set(), [], matched=0)
    clock = Clock()
    gate = StartupGate(timeout=30.0, clock=clock)
    assert gate.decide(False) is None
    clock.now = 29.9
    assert gate.decide(False) is None and gate.decide(True) == "start"
    clock.now = 30.0
    assert gate.decide(False) == "late"


@pytest.mark.parametrize("count", [1, 2, 3])
def test_a_cav_new_to_a_gone_hosts_partition_is_an_orphan_at_once(count):
    clock = Clock()
    session = _session(clock)
    vehicles = [f"ramp.{i}" for i in range(30)]
    session.answer("dead", valid=[], commanded=[], partition=(0, count))
    mine = [v for v in vehicles if partition_of(v, count) == 0]
    session.begin_step(mine[:1], entered=mine[:1])
    clock.now = 10.0
    session.give_up()
    assert session.gone_hosts == {"dead"}
    session.begin_step(vehicles, entered=vehicles)
    assert session.orphans == set(mine)


def test_a_host_marked_gone_stays_gone_when_another_host_misses_a_later_deadline():
    clock = Clock()
    session = _session(clock, {"a": "fleet_a", "b": "fleet_b"})
    session.begin_step(["a", "b"], entered=["a", "b"])
    session.answer("fleet_b", valid=["b"], commanded=["b"])
    clock.now = 10.0
    assert session.give_up() == (["a"], {"fleet_a"})
    session.begin_step(["a", "b"], entered=[])
    clock.now = 20.0
    assert session.give_up() == (["b"], {"fleet_b"})  # a is an orphan already: not missing again
    assert session.gone_hosts == {"fleet_a", "fleet_b"}


def test_a_new_cav_of_a_partition_with_a_gone_and_a_live_fleet_belongs_to_the_live_one():
    clock = Clock()
    session = _session(clock)
    session.answer("fleet_old", valid=[], commanded=[], partition=(0, 1))
    session.answer("fleet_new", valid=[], commanded=[], partition=(0, 1))
    session.gone_hosts.add("fleet_old")
    assert session.owner("ramp.7") == "fleet_new"
    session.begin_step(["ramp.7"], entered=["ramp.7"])
    assert session.orphans == set()  # its fleet is alive: waited for, not an orphan
