"""An agent host's lockstep without DDS: a step is released only whole, in order, whatever the arrival order."""

from __future__ import annotations

import math

from rampgame_cav.lockstep import StepAssembler, StepNotice, V2VMailbox
from rampgame_wire.enums import Origin, V2VKind
from rampgame_wire.records import V2VMessage

INVITE = int(V2VKind.INVITATION)


def _message(sender: str, recipient: str, step: int) -> V2VMessage:
    return V2VMessage(V2VKind.INVITATION, sender, recipient, step, 10.0, 12.0, 0.0, 5.0, Origin.MAINLINE, 0,
                      0.4, 0.6)


def _ours(vehicle_id: str) -> bool:
    return vehicle_id.startswith("ours")


def test_a_step_waits_for_its_record_states_radar_and_every_message_due_to_a_hosted_cav():
    assembler = StepAssembler(_ours)
    assembler.add_record(StepNotice(4, ("ours.1",)))
    assembler.add_states(4, "states 4")
    assembler.add_radar(4, "radar 4")
    assert assembler.next_ready().record.step == 4
    due = (("ours.1", "other.1", INVITE, 4), ("theirs.1", "other.1", INVITE, 4), ("ours.1", "other.2", INVITE, 4))
    # arrival order across topics: radar, a message, the record, the states, the other message
    assembler.add_radar(5, "radar 5")
    assembler.mailbox.put(due[0], _message("other.1", "ours.1", 4))
    assert assembler.next_ready() is None
    assembler.add_record(StepNotice(5, ("ours.1", "theirs.1"), deliveries=due))
    assert assembler.next_ready() is None  # no states yet
    assembler.add_states(5, "states 5")
    assert assembler.next_ready() is None  # the message from other.2 is due and not here (theirs.1's is not ours)
    assembler.mailbox.put(due[2], _message("other.2", "ours.1", 4))
    ready = assembler.next_ready()
    assert (ready.record.step, ready.hosted, ready.states, ready.radar) == (5, ["ours.1"], "states 5", "radar 5")
    assert [m.sender for m in ready.inbox["ours.1"]] == ["other.1", "other.2"]  # the record's order
    assert assembler.first_step == 4 and assembler.next_step == 6 and assembler.next_ready() is None


def test_steps_come_out_in_order_and_one_with_no_hosted_cav_needs_only_its_record():
    assembler = StepAssembler(_ours)
    for k in (0, 1, 2):
        assembler.add_states(k, k)
        assembler.add_radar(k, k)
    assembler.add_record(StepNotice(0, ("ours.1",)))
    assembler.add_record(StepNotice(2, ("ours.1",)))
    assert assembler.next_ready().record.step == 0
    assert assembler.next_ready() is None            # step 1's record is missing: step 2 waits
    assembler.add_record(StepNotice(1, ("theirs.1",), left=("ours.9",)))
    one = assembler.next_ready()
    assert (one.record.step, one.hosted, one.states, one.record.left) == (1, [], None, ("ours.9",))
    assert assembler.next_ready().record.step == 2


def test_a_host_that_joins_late_starts_at_the_first_whole_step_and_counts_earlier_messages_lost():
    assembler = StepAssembler(_ours)
    assembler.add_record(StepNotice(40, ("ours.1",)))   # it missed step 40's states
    for k in (41, 42):
        assembler.add_states(k, k)
        assembler.add_radar(k, k)
    assembler.add_record(StepNotice(41, ("ours.1",), deliveries=(("ours.1", "x", INVITE, 39),)))
    assembler.add_record(StepNotice(42, ("ours.1",), deliveries=(("ours.1", "x", INVITE, 41),)))
    ready = assembler.next_ready()
    assert ready.record.step == 41 and ready.inbox == {}  # sent at 39, before it joined at 41: lost
    assert assembler.next_ready() is None                  # sent at 41: waited for
    assembler.mailbox.put(("ours.1", "x", INVITE, 41), _message("x", "ours.1", 41))
    assert list(assembler.next_ready().inbox) == ["ours.1"]


def test_a_malformed_message_is_lost_and_never_waited_for():
    mailbox = V2VMailbox()
    key = ("ours.1", "x", INVITE, 3)
    mailbox.drop(key)
    assert mailbox.collect([key]) == {} and mailbox.malformed == 1
    mailbox.put(("ours.1", "y", INVITE, 3), _message("y", "ours.1", 3))
    assert mailbox.collect([key, ("ours.1", "y", INVITE, 3)])["ours.1"][0].sender == "y"
    assert mailbox.collect([("ours.1", "y", INVITE, 3)]) is None  # delivered once: taken out


def test_the_mailbox_forgets_what_was_lost_on_the_way_after_a_while():
    mailbox = V2VMailbox(keep_steps=10)
    mailbox.put(("a", "b", INVITE, 5), _message("b", "a", 5))
    mailbox.drop(("a", "c", INVITE, 5))
    mailbox.forget_before(15)
    assert mailbox.collect([("a", "b", INVITE, 5)], joined_at=0) == {"a": [_message("b", "a", 5)]}
    mailbox.put(("a", "b", INVITE, 5), _message("b", "a", 5))
    mailbox.forget_before(16)  # sent 11 steps ago: forgotten, and the dropped key with it
    assert mailbox.collect([("a", "b", INVITE, 5)], joined_at=0) is None
    assert mailbox.collect([("a", "c", INVITE, 5)], joined_at=0) is None
    assert math.isclose(_message("b", "a", 5).cost_lead, 0.4)


def test_a_step_waits_for_its_radar_as_for_its_states():
    assembler = StepAssembler(_ours)
    assembler.add_record(StepNotice(0, ("ours.1",)))
    assembler.add_states(0, "states 0")
    assembler.add_radar(0, "radar 0")
    assert assembler.next_ready().record.step == 0
    assembler.add_record(StepNotice(1, ("ours.1",)))
    assembler.add_states(1, "states 1")
    assert assembler.next_ready() is None  # states without radar: not whole
    assembler.add_radar(1, "radar 1")
    assert assembler.next_ready().radar == "radar 1"


def test_a_late_joiner_starts_where_it_holds_record_states_and_radar_not_where_it_misses_one():
    # joined while step 5 went out: it got step 5's record and radar, not its states; step 6 whole
    for missed in ("states", "radar"):
        assembler = StepAssembler(_ours)
        for step in (5, 6):
            assembler.add_record(StepNotice(step, ("ours.1",)))
            if not (step == 5 and missed == "states"):
                assembler.add_states(step, f"states {step}")
            if not (step == 5 and missed == "radar"):
                assembler.add_radar(step, f"radar {step}")
        ready = assembler.next_ready()
        assert ready is not None and ready.record.step == 6 == assembler.first_step, missed


def test_a_step_with_no_hosted_cav_has_an_empty_inbox_and_a_released_step_is_forgotten():
    assembler = StepAssembler(_ours)
    assembler.add_record(StepNotice(3, ("theirs.1",)))
    assembler.add_states(3, "states 3")
    assembler.add_radar(3, "radar 3")
    ready = assembler.next_ready()
    assert ready.hosted == [] and ready.inbox == {}
    # nothing of a released step is kept (a run of hours must not keep every step's states)
    assert (assembler._records, assembler._states, assembler._radar) == ({}, {}, {})


def test_the_mailbox_waits_by_default_for_a_message_sent_at_step_0_and_counts_every_malformed_one():
    mailbox = V2VMailbox()
    key = ("ours.1", "other.1", INVITE, 0)
    assert mailbox.collect([key]) is None  # due and not here yet: waited for, whatever its sent step
    mailbox.put(key, _message("other.1", "ours.1", 0))
    assert list(mailbox.collect([key])) == ["ours.1"]
    mailbox.drop(("ours.1", "other.2", INVITE, 0))
    mailbox.drop(("ours.1", "other.3", INVITE, 0))
    assert mailbox.malformed == 2


def test_a_malformed_message_is_remembered_as_lost_up_to_the_horizon_itself():
    mailbox = V2VMailbox(keep_steps=100)
    key = ("ours.1", "other.1", INVITE, 10)
    mailbox.drop(key)
    mailbox.forget_before(110)  # horizon 10: a message sent at step 10 is still within the memory
    assert mailbox.collect([key]) == {}  # lost, not waited for
