"""The wire's conversions: what goes into a message comes back out as the same record or columns."""

from __future__ import annotations

from dataclasses import dataclass
from types import SimpleNamespace

import numpy as np
from rampgame_msgs.msg import CavCommands, GameInvitations, GameResponses, VehicleStates

from rampgame_wire.conversions import (StatePairs, append_declared, append_v2v, commands_from, radar_columns,
                                       radar_detections, radar_targets, set_commands, state_columns, v2v_entries,
                                       vehicle_states)
from rampgame_wire.enums import NO_LANE_CHANGE, Origin, Role, V2VKind
from rampgame_wire.protocol import TOPIC_CAV_STATES, TOPIC_LEGACY_STATES
from rampgame_wire.records import Command


def _step() -> SimpleNamespace:
    """Three vehicles, two of them CAVs; ramp.1 sees main.1 (front) and main.2 sees nothing."""
    radar = SimpleNamespace(first=np.array([0, 1]), count=np.array([1, 0]), target=np.array([0]),
                            sensor=np.array([0], dtype=np.uint8), distance=np.array([3.5]), range_rate=np.array([4.0]))
    return SimpleNamespace(
        step=7, time=0.14, ids=("main.1", "ramp.1", "main.2"), origin=np.array([0, 1, 0], dtype=np.uint8),
        lane=np.array([0, -1, 1], dtype=np.int8), s=np.array([12.0, 3.5, -40.0]), speed=np.array([15.0, 11.0, 20.0]),
        acceleration=np.array([0.5, 1.0, -0.25]), length=np.array([5.0, 4.5, 6.0]), x=np.zeros(3), y=np.zeros(3),
        heading=np.zeros(3), controlled=np.array([False, True, True]), radar=radar, active_cavs=("ramp.1", "main.2"),
        entered=(), left=(), deliveries=())


def test_a_command_batch_gives_back_its_commands_and_declarations():
    sent = [Command(7, "ramp.1", 1.25, None, int(Role.LEADER), signal_lane=0),
            Command(7, "main.2", -3.0, 0, int(Role.FOLLOWER))]
    batch = CavCommands(step=7, host="/fleet")
    set_commands(batch, sent)
    append_declared(batch, "ramp.1", "main.2", V2VKind.INVITATION)
    assert list(batch.target_lane) == [NO_LANE_CHANGE, 0] and list(batch.signal_lane) == [0, NO_LANE_CHANGE]
    commands, declared = commands_from(batch)
    assert commands == [Command(7, "ramp.1", 1.25, None, 1, "/fleet", 0), Command(7, "main.2", -3.0, 0, 2, "/fleet")]
    assert declared == [("ramp.1", "main.2", int(V2VKind.INVITATION))]


def test_states_and_radar_messages_give_the_agent_columns_of_the_step():
    data = _step()
    states = vehicle_states(data, np.array([False, True, True]))
    assert list(states.id) == ["ramp.1", "main.2"] and states.header.stamp.nanosec == 140_000_000
    origin, lane, s, speed, acceleration, length = state_columns(states, ["main.2", "ramp.1"])
    assert origin.tolist() == [0, 1] and lane.tolist() == [1, -1] and s.tolist() == [-40.0, 3.5]
    assert speed.tolist() == [20.0, 11.0] and acceleration.tolist() == [-0.25, 1.0] and length.tolist() == [6.0, 4.5]
    radar = radar_detections(data)
    first, count, track_id, lane, distance, range_rate, length = radar_columns(radar, ["main.2", "ramp.1"])
    assert first.tolist() == [1, 0] and count.tolist() == [0, 1]
    assert (list(track_id), lane.tolist(), distance.tolist(), range_rate.tolist(), length.tolist()) == \
        (["main.1"], [0], [3.5], [4.0], [5.0])
    assert radar_targets(data)[0] == ["main.1"]  # direct mode's join is the message's


@dataclass
class Message:
    sender: str = "ramp.1"
    recipient: str = "main.2"
    sent_step: int = 7
    s: float = 3.5
    speed: float = 11.0
    acceleration: float = 1.0
    length: float = 4.5
    origin: Origin = Origin.RAMP
    lane: int = -1
    cost_lead: float = 0.25
    cost_follow: float = float("nan")


def test_v2v_batches_give_back_their_entries_and_count_ragged_ones():
    invitations, responses = GameInvitations(step=7), GameResponses(step=7)
    append_v2v(invitations, Message())
    append_v2v(responses, Message())
    assert list(responses.invitation_step) == [6]
    entries, ragged = v2v_entries(invitations)
    assert ragged == 0 and entries[0][:9] == ("ramp.1", "main.2", 3.5, 11.0, 1.0, 4.5, 1, -1, 0.25)
    invitations.s.append(1.0)  # one array longer than the others
    assert v2v_entries(invitations)[1] == 1


def test_the_two_state_topics_pair_by_step():
    pairs = StatePairs()
    legacy7, cavs7, legacy8 = VehicleStates(step=7), VehicleStates(step=7), VehicleStates(step=8)
    assert pairs.add(TOPIC_LEGACY_STATES, legacy7) is None
    assert pairs.add(TOPIC_LEGACY_STATES, legacy8) is None
    assert pairs.add(TOPIC_CAV_STATES, cavs7) == (legacy7, cavs7)
    pairs.drop_before(9)
    assert pairs.add(TOPIC_CAV_STATES, VehicleStates(step=8)) is None  # its legacy half was dropped
