"""The wire's conversions: what goes into a message comes back out as the same record or columns, decoded by the
codec or deserialized by rclpy as every other reader does."""

from __future__ import annotations

from dataclasses import dataclass
from types import SimpleNamespace

import numpy as np
import pytest
from rampgame_msgs.msg import (CavCommands, GameInvitations, GameResponses, RadarDetections, StepInfo,
                               VehicleStates)
from rclpy.serialization import deserialize_message

from rampgame_wire.conversions import (StatePairs, command_batch, commands_from, decode, deliveries, radar_columns,
                                       radar_detections, radar_targets, state_columns, step_info, v2v_batch,
                                       v2v_entries, v2v_messages, vehicle_states)
from rampgame_wire.enums import NO_LANE_CHANGE, Origin, Role, V2VKind
from rampgame_wire.protocol import TOPIC_CAV_STATES, TOPIC_LEGACY_STATES
from rampgame_wire.records import Command, Delivery

READERS = {"codec": decode, "rclpy": lambda message_type, data: deserialize_message(data, message_type)}


def _step() -> SimpleNamespace:
    """Three vehicles, two of them CAVs; ramp.1 sees main.1 (front) and main.2 sees nothing."""
    radar = SimpleNamespace(first=np.array([0, 1]), count=np.array([1, 0]), target=np.array([0]),
                            sensor=np.array([0], dtype=np.uint8), distance=np.array([3.5]), range_rate=np.array([4.0]))
    return SimpleNamespace(
        step=7, time=0.14, ids=("main.1", "ramp.1", "main.2"), origin=np.array([0, 1, 0], dtype=np.uint8),
        lane=np.array([0, -1, 1], dtype=np.int8), s=np.array([12.0, 3.5, -40.0]), speed=np.array([15.0, 11.0, 20.0]),
        acceleration=np.array([0.5, 1.0, -0.25]), length=np.array([5.0, 4.5, 6.0]), x=np.zeros(3), y=np.zeros(3),
        heading=np.zeros(3), controlled=np.array([False, True, True]), radar=radar, active_cavs=("ramp.1", "main.2"),
        entered=(), left=(), deliveries=(Delivery("main.2", "ramp.1", 0, 6), Delivery("ramp.1", "main.2", 1, 5)))


@pytest.mark.parametrize("read", READERS.values(), ids=READERS.keys())
def test_a_command_batch_gives_back_its_commands_and_declarations(read):
    sent = [Command(7, "ramp.1", 1.25, None, Role.LEADER, signal_lane=0),
            Command(7, "main.2", -3.0, 0, Role.FOLLOWER)]
    declared = [("ramp.1", "main.2", V2VKind.INVITATION)]
    batch = read(CavCommands, command_batch(7, 0.14, "/fleet", (1, 2), sent, declared))
    assert list(batch.target_lane) == [NO_LANE_CHANGE, 0] and list(batch.signal_lane) == [0, NO_LANE_CHANGE]
    assert (batch.partition_index, batch.partition_count) == (1, 2)
    commands, declared = commands_from(batch)
    assert commands == [Command(7, "ramp.1", 1.25, None, 1, "/fleet", 0), Command(7, "main.2", -3.0, 0, 2, "/fleet")]
    assert declared == [("ramp.1", "main.2", int(V2VKind.INVITATION))]
    assert commands_from(read(CavCommands, command_batch(8, 0.16, "/fleet", (0, 1), []))) == ([], [])


def test_a_typed_batch_with_ragged_arrays_is_cut_to_its_complete_entries():
    batch = CavCommands(step=3, host="/h", vehicle_id=["a", "b"], acceleration=[1.0], target_lane=[0, 1], role=[0, 0],
                        v2v_sender=["a"], v2v_recipient=[], v2v_kind=[0])
    commands, declared = commands_from(batch)
    assert commands == [Command(3, "a", 1.0, 0, 0, "/h")] and declared == []


@pytest.mark.parametrize("read", READERS.values(), ids=READERS.keys())
def test_states_and_radar_messages_give_the_agent_columns_of_the_step(read):
    data = _step()
    states = read(VehicleStates, vehicle_states(data, np.array([False, True, True])))
    assert list(states.id) == ["ramp.1", "main.2"] and list(states.controlled) == [True, True]
    origin, lane, s, speed, acceleration, length = state_columns(states, ["main.2", "ramp.1"])
    assert origin.tolist() == [0, 1] and lane.tolist() == [1, -1] and s.tolist() == [-40.0, 3.5]
    assert speed.tolist() == [20.0, 11.0] and acceleration.tolist() == [-0.25, 1.0] and length.tolist() == [6.0, 4.5]
    radar = read(RadarDetections, radar_detections(data))
    first, count, track_id, lane, distance, range_rate, length = radar_columns(radar, ["main.2", "ramp.1"])
    assert first.tolist() == [1, 0] and count.tolist() == [0, 1]
    assert (list(track_id), lane.tolist(), distance.tolist(), range_rate.tolist(), length.tolist()) == \
        (["main.1"], [0], [3.5], [4.0], [5.0])
    assert radar_targets(data)[0] == ["main.1"]  # direct mode's join is the message's


@pytest.mark.parametrize("read", READERS.values(), ids=READERS.keys())
def test_a_step_tick_gives_back_its_cavs_and_deliveries(read):
    tick = read(StepInfo, step_info(_step(), 0.02))
    assert (tick.step, tick.sim_time, tick.step_length, list(tick.active_cavs)) == (7, 0.14, 0.02, ["ramp.1", "main.2"])
    assert deliveries(tick) == [("main.2", "ramp.1", 0, 6), ("ramp.1", "main.2", 1, 5)]


def test_every_message_is_stamped_with_its_step_time_and_frame():
    data = _step()
    stamped = [(VehicleStates, vehicle_states(data, data.controlled), "merge"),
               (RadarDetections, radar_detections(data), "merge"), (StepInfo, step_info(data, 0.02), ""),
               (CavCommands, command_batch(7, 0.14, "/f", (0, 1), []), ""),
               (GameInvitations, v2v_batch(V2VKind.INVITATION, 7, 0.14, [Message()]), "")]
    for message_type, data_bytes, frame in stamped:
        header = deserialize_message(data_bytes, message_type).header
        assert (header.stamp.sec, header.stamp.nanosec, header.frame_id) == (0, 140_000_000, frame)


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


@pytest.mark.parametrize("read", READERS.values(), ids=READERS.keys())
def test_v2v_batches_give_back_their_entries_and_messages(read):
    invitations = read(GameInvitations, v2v_batch(V2VKind.INVITATION, 7, 0.14, [Message()]))
    responses = read(GameResponses, v2v_batch(V2VKind.RESPONSE, 7, 0.14, [Message(), Message(s=-1.0)]))
    assert list(responses.invitation_step) == [6, 6]
    entries, ragged = v2v_entries(invitations)
    assert ragged == 0 and entries[0][:9] == ("ramp.1", "main.2", 3.5, 11.0, 1.0, 4.5, 1, -1, 0.25)
    assert np.isnan(entries[0][9])
    (key, message), = v2v_messages(invitations, V2VKind.INVITATION)[0]
    assert key == ("main.2", "ramp.1", int(V2VKind.INVITATION), 7)
    assert (message.sender, message.sent_step, message.origin, message.s) == ("ramp.1", 7, Origin.RAMP, 3.5)
    assert [m.s for _, m in v2v_messages(responses, V2VKind.RESPONSE)[0]] == [3.5, -1.0]


def test_a_ragged_typed_v2v_batch_counts_its_cut_entries():
    invitations = deserialize_message(v2v_batch(V2VKind.INVITATION, 7, 0.14, [Message()]), GameInvitations)
    invitations.s.append(1.0)  # one array longer than the others
    assert v2v_entries(invitations)[1] == 1 and len(v2v_entries(invitations)[0]) == 1


def test_the_two_state_topics_pair_by_step():
    pairs = StatePairs()
    legacy7, cavs7, legacy8 = VehicleStates(step=7), VehicleStates(step=7), VehicleStates(step=8)
    assert pairs.add(TOPIC_LEGACY_STATES, legacy7) is None
    assert pairs.add(TOPIC_LEGACY_STATES, legacy8) is None
    assert pairs.add(TOPIC_CAV_STATES, cavs7) == (legacy7, cavs7)
    pairs.drop_before(9)
    assert pairs.add(TOPIC_CAV_STATES, VehicleStates(step=8)) is None  # its legacy half was dropped
