"""Every message <-> record translation of the wire, written once.

The bridge turns its step arrays into messages (:func:`vehicle_states`, :func:`radar_detections`,
:func:`step_info`) and command batches back into :class:`~rampgame_wire.records.Command`
records (:func:`commands_from`); an agent host turns the messages into columns
(:func:`state_columns`, :func:`radar_columns`, :func:`v2v_messages`) and its decisions into a
batch (:func:`set_commands`, :func:`append_v2v`). Direct mode joins the radar with the step's
arrays exactly as the messages do (:func:`radar_targets`). Readers of both state topics pair
them by step (:class:`StatePairs`).
"""

from __future__ import annotations

import array
from collections.abc import Sequence

import numpy as np
from rampgame_msgs.msg import (CavCommands, GameInvitations, GameResponses, RadarDetections, RunStatus, StepInfo,
                               VehicleStates)

from rampgame_wire.enums import NO_LANE_CHANGE, Origin, V2VKind
from rampgame_wire.protocol import TOPIC_CAV_STATES, TOPIC_LEGACY_STATES, stamp
from rampgame_wire.records import Command, StepData, V2VMessage

AGENT_STATE_FIELDS = ("origin", "lane", "s", "speed", "acceleration", "length")  # what an agent reads of a CAV
_STATE_ARRAYS = (("origin", "B"), ("lane", "b"), ("s", "d"), ("speed", "d"), ("acceleration", "d"), ("length", "d"),
                 ("x", "d"), ("y", "d"), ("heading", "d"))
_DTYPES = {"B": np.uint8, "b": np.int8, "I": np.uint32, "d": np.float64}


# -- bridge -> agents and observers ---------------------------------------------------------------
def _typed(code: str, values: np.ndarray) -> array.array:
    """A numeric array field (array type ``code``) from numpy values in one copy: ``tolist()`` first would make
    a Python object of every value."""
    return array.array(code, np.ascontiguousarray(values, _DTYPES[code]).tobytes())


def vehicle_states(data: StepData, mask: np.ndarray, frame_id: str = "merge") -> VehicleStates:
    """The VehicleStates message of the vehicles selected by boolean ``mask``."""
    msg = VehicleStates()
    msg.header.stamp = stamp(data.time)
    msg.header.frame_id = frame_id
    msg.step = data.step
    msg.id = [vid for vid, keep in zip(data.ids, mask) if keep]
    for name, code in _STATE_ARRAYS:
        setattr(msg, name, _typed(code, getattr(data, name)[mask]))
    msg.controlled = data.controlled[mask].tolist()  # bool[] is a list in rclpy
    return msg


def radar_targets(data: StepData) -> tuple[list[str], np.ndarray, np.ndarray]:
    """Each detection's target id, logical lane and length: the radar joined with the step's arrays."""
    target = data.radar.target
    return [data.ids[i] for i in target.tolist()], data.lane[target], data.length[target]


def radar_detections(data: StepData) -> RadarDetections:
    """The RadarDetections message of every active CAV."""
    r = data.radar
    track_id, lane, length = radar_targets(data)
    msg = RadarDetections()
    msg.header.stamp = stamp(data.time)
    msg.header.frame_id = "merge"
    msg.step = data.step
    msg.cav_id = list(data.active_cavs)
    msg.first = _typed("I", r.first)
    msg.count = _typed("I", r.count)
    msg.track_id = track_id
    msg.sensor = _typed("B", r.sensor)
    msg.lane = _typed("b", lane)
    msg.distance = _typed("d", r.distance)
    msg.range_rate = _typed("d", r.range_rate)
    msg.length = _typed("d", length)
    return msg


def step_info(data: StepData, step_length: float) -> StepInfo:
    """The StepInfo tick of a step."""
    msg = StepInfo()
    msg.header.stamp = stamp(data.time)
    msg.step = data.step
    msg.sim_time = data.time
    msg.step_length = step_length
    msg.active_cavs = list(data.active_cavs)
    msg.entered = list(data.entered)
    msg.left = list(data.left)
    msg.v2v_recipient = [d.recipient for d in data.deliveries]
    msg.v2v_sender = [d.sender for d in data.deliveries]
    msg.v2v_kind = [d.kind for d in data.deliveries]
    msg.v2v_sent_step = [d.sent_step for d in data.deliveries]
    return msg


def deliveries(msg: StepInfo) -> list[tuple[str, str, int, int]]:
    """The V2V messages due this step, as (recipient, sender, kind, sent step)."""
    return [(msg.v2v_recipient[i], msg.v2v_sender[i], int(msg.v2v_kind[i]), int(msg.v2v_sent_step[i]))
            for i in range(len(msg.v2v_recipient))]


def status_counts(msg: RunStatus) -> tuple[int, ...]:
    """What a RunStatus reports, without its step: /run_status goes out when this changes."""
    return (msg.vehicles_in_network, msg.cavs_controlled, msg.collisions, msg.fallback_steps, msg.orphaned_cavs,
            msg.rejected_commands, msg.clamped_commands, msg.finished)


# -- agents -> bridge ------------------------------------------------------------------------------
def _lane_or_none(lane: int) -> int | None:
    return None if lane == NO_LANE_CHANGE else int(lane)


def _lane_or_sentinel(lane: int | None) -> int:
    return NO_LANE_CHANGE if lane is None else lane


def set_commands(batch: CavCommands, commands: Sequence[Command]) -> None:
    """Fill a CavCommands batch's command arrays with one command per CAV, in order."""
    batch.vehicle_id = [c.vehicle_id for c in commands]
    batch.acceleration = [c.acceleration for c in commands]
    batch.target_lane = [_lane_or_sentinel(c.target_lane) for c in commands]
    batch.role = [int(c.role) for c in commands]
    batch.signal_lane = [_lane_or_sentinel(c.signal_lane) for c in commands]


def append_declared(batch: CavCommands, sender: str, recipient: str, kind: int) -> None:
    """Declare in a CavCommands batch a V2V message sent this step (the bridge's channel delivers it)."""
    batch.v2v_sender.append(sender)
    batch.v2v_recipient.append(recipient)
    batch.v2v_kind.append(int(kind))


def commands_from(msg: CavCommands) -> tuple[list[Command], list[tuple[str, str, int]]]:
    """Commands and V2V declarations of one CavCommands batch (ragged arrays are cut short)."""
    n = min(len(msg.vehicle_id), len(msg.acceleration), len(msg.target_lane), len(msg.role))
    signals = [_lane_or_none(lane) for lane in msg.signal_lane[:n]]
    signals += [None] * (n - len(signals))
    commands = [Command(msg.step, msg.vehicle_id[i], float(msg.acceleration[i]), _lane_or_none(msg.target_lane[i]),
                        int(msg.role[i]), msg.host, signals[i])
                for i in range(n)]
    m = min(len(msg.v2v_sender), len(msg.v2v_recipient), len(msg.v2v_kind))
    declared = [(msg.v2v_sender[i], msg.v2v_recipient[i], int(msg.v2v_kind[i])) for i in range(m)]
    return commands, declared


# -- V2V -------------------------------------------------------------------------------------------
_V2V_FIELDS = ("sender", "recipient", "s", "speed", "acceleration", "length", "origin", "lane", "cost_lead",
               "cost_follow")


def append_v2v(batch: GameInvitations | GameResponses, m: V2VMessage) -> None:
    """Add one V2V message to an invitation or response batch."""
    for name in _V2V_FIELDS:
        getattr(batch, name).append(int(getattr(m, name)) if name in ("origin", "lane") else getattr(m, name))
    if isinstance(batch, GameResponses):
        batch.invitation_step.append(max(0, m.sent_step - 1))


def v2v_entries(msg: GameInvitations | GameResponses) -> tuple[list[tuple], int]:
    """The batch's entries as (sender, recipient, s, speed, acceleration, length, origin, lane, cost_lead,
    cost_follow) tuples, and how many entries past its shortest array were cut (ragged arrays)."""
    columns = [getattr(msg, name) for name in _V2V_FIELDS]
    lengths = [len(c) for c in columns]
    n = min(lengths)
    entries = [(columns[0][i], columns[1][i], *(float(c[i]) for c in columns[2:6]), int(columns[6][i]),
                int(columns[7][i]), float(columns[8][i]), float(columns[9][i])) for i in range(n)]
    return entries, max(lengths) - n


def v2v_messages(msg: GameInvitations | GameResponses, kind: V2VKind
                 ) -> tuple[list[tuple[tuple[str, str, int, int], V2VMessage | None]], int]:
    """The batch's messages by key (recipient, sender, kind, sent step), None for a malformed one (a non-finite
    or negative value, an unknown origin: a CAV cannot trust it), and how many entries of ragged arrays were
    cut (past the shortest array)."""
    entries, ragged = v2v_entries(msg)
    messages = []
    for sender, recipient, s, speed, acceleration, length, origin, lane, cost_lead, cost_follow in entries:
        key = (recipient, sender, int(kind), msg.step)
        try:
            messages.append((key, V2VMessage(kind, sender, recipient, msg.step, s, speed, acceleration, length,
                                             Origin(origin), lane, cost_lead, cost_follow)))
        except ValueError:
            messages.append((key, None))
    return messages, ragged


# -- messages -> agent columns ---------------------------------------------------------------------
def state_columns(msg: VehicleStates, vehicle_ids: Sequence[str]) -> list[np.ndarray]:
    """The AGENT_STATE_FIELDS columns of the named vehicles of a VehicleStates message, in that order."""
    row = {vid: i for i, vid in enumerate(msg.id)}
    rows = np.array([row[v] for v in vehicle_ids], dtype=np.int64)
    return [np.asarray(getattr(msg, name))[rows] for name in AGENT_STATE_FIELDS]


def radar_columns(msg: RadarDetections, cav_ids: Sequence[str]) -> tuple:
    """(first, count) of the named CAVs' blocks, then the detections' track ids, lanes, distances, range rates
    and lengths: the layout of :func:`radar_detections` and :func:`radar_targets`."""
    block = {vid: i for i, vid in enumerate(msg.cav_id)}
    blocks = np.array([block[v] for v in cav_ids], dtype=np.int64)
    return (np.asarray(msg.first)[blocks], np.asarray(msg.count)[blocks], msg.track_id, np.asarray(msg.lane),
            np.asarray(msg.distance), np.asarray(msg.range_rate), np.asarray(msg.length))


class StatePairs:
    """Pairs /legacy_states and /cav_states by step (each step has one of each)."""

    def __init__(self) -> None:
        self._pending: dict[int, dict[str, VehicleStates]] = {}

    def add(self, topic: str, msg: VehicleStates) -> tuple[VehicleStates, VehicleStates] | None:
        """(legacy, cavs) of ``msg.step`` once both have come, else None."""
        parts = self._pending.setdefault(msg.step, {})
        parts[topic] = msg
        if len(parts) < 2:
            return None
        del self._pending[msg.step]
        return parts[TOPIC_LEGACY_STATES], parts[TOPIC_CAV_STATES]

    def drop_before(self, step: int) -> None:
        """Forget the unpaired halves of steps before ``step`` (their other half was lost)."""
        for k in [k for k in self._pending if k < step]:
            del self._pending[k]
