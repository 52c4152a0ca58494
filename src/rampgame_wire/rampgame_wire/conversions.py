"""Every message <-> record translation of the wire, written once.

The lockstep's per-step messages travel as CDR bytes made and read by :mod:`rampgame_wire.cdr` straight
from and into arrays (rclpy publishes bytes as they are and hands a ``raw=True`` subscription the bytes),
so no message object is built on the critical path; every other reader (the recorder, the live view,
``ros2 topic echo``) gets the same bytes as a typed message. The bridge serializes its step arrays
(:func:`vehicle_states`, :func:`radar_detections`, :func:`step_info`) and reads command batches back
into :class:`~rampgame_wire.records.Command` records (:func:`commands_from`); an agent host reads the
messages into columns (:func:`state_columns`, :func:`radar_columns`, :func:`deliveries`,
:func:`v2v_messages`) and serializes its decisions (:func:`command_batch`, :func:`v2v_batch`). The readers
take a decoded message (:func:`decode`) or a typed one alike. Direct mode joins the radar with the step's
arrays exactly as the messages do (:func:`radar_targets`). Readers of both state topics pair them by
step (:class:`StatePairs`).
"""

from __future__ import annotations

from collections.abc import Sequence
from types import SimpleNamespace
from typing import Any

import numpy as np
from rampgame_msgs.msg import (CavCommands, GameInvitations, GameResponses, RadarDetections, RunStatus, StepInfo,
                               VehicleStates)

from rampgame_wire.cdr import Codec
from rampgame_wire.enums import NO_LANE_CHANGE, Origin, V2VKind
from rampgame_wire.protocol import TOPIC_CAV_STATES, TOPIC_LEGACY_STATES, stamp_fields
from rampgame_wire.records import Command, StepData, V2VMessage

AGENT_STATE_FIELDS = ("origin", "lane", "s", "speed", "acceleration", "length")  # what an agent reads of a CAV
_STATE_ARRAYS = ("origin", "lane", "s", "speed", "acceleration", "length", "x", "y", "heading", "controlled")
_CODECS: dict[type, Codec] = {}


def codec_of(message_type: type) -> Codec:
    """The CDR codec of a per-step message type (made once)."""
    codec = _CODECS.get(message_type)
    if codec is None:
        codec = _CODECS[message_type] = Codec(message_type)
    return codec


def decode(message_type: type, data: bytes) -> SimpleNamespace:
    """A serialized message's fields as attributes (numeric sequences as numpy arrays, the header as
    ``(sec, nanosec, frame_id)``); ValueError for bytes that are not such a message."""
    return SimpleNamespace(**codec_of(message_type).decode(data))


def _header(time_s: float, frame_id: str = "") -> tuple[int, int, str]:
    return (*stamp_fields(time_s), frame_id)


# -- bridge -> agents and observers ---------------------------------------------------------------
def vehicle_states(data: StepData, mask: np.ndarray, frame_id: str = "merge") -> bytes:
    """The serialized VehicleStates of the vehicles selected by boolean ``mask``."""
    values: dict[str, Any] = {name: getattr(data, name)[mask] for name in _STATE_ARRAYS}
    values.update(header=_header(data.time, frame_id), step=data.step,
                  id=[vid for vid, keep in zip(data.ids, mask.tolist()) if keep])
    return codec_of(VehicleStates).encode(values)


def radar_targets(data: StepData) -> tuple[list[str], np.ndarray, np.ndarray]:
    """Each detection's target id, logical lane and length: the radar joined with the step's arrays."""
    target = data.radar.target
    return [data.ids[i] for i in target.tolist()], data.lane[target], data.length[target]


def radar_detections(data: StepData) -> bytes:
    """The serialized RadarDetections of every active CAV."""
    r = data.radar
    track_id, lane, length = radar_targets(data)
    return codec_of(RadarDetections).encode({
        "header": _header(data.time, "merge"), "step": data.step, "cav_id": data.active_cavs, "first": r.first,
        "count": r.count, "track_id": track_id, "sensor": r.sensor, "lane": lane, "distance": r.distance,
        "range_rate": r.range_rate, "length": length})


def step_info(data: StepData, step_length: float) -> bytes:
    """The serialized StepInfo tick of a step."""
    due = data.deliveries
    return codec_of(StepInfo).encode({
        "header": _header(data.time), "step": data.step, "sim_time": data.time, "step_length": step_length,
        "active_cavs": data.active_cavs, "entered": data.entered, "left": data.left,
        "v2v_recipient": [d.recipient for d in due], "v2v_sender": [d.sender for d in due],
        "v2v_kind": [d.kind for d in due], "v2v_sent_step": [d.sent_step for d in due]})


def _values(column: Any) -> list:
    """A message's sequence as Python values (a numpy array, an array.array or a list alike), in one pass."""
    return column.tolist() if hasattr(column, "tolist") else list(column)


def deliveries(msg: Any) -> list[tuple[str, str, int, int]]:
    """The V2V messages due this step, as (recipient, sender, kind, sent step)."""
    return list(zip(msg.v2v_recipient, msg.v2v_sender, _values(msg.v2v_kind), _values(msg.v2v_sent_step)))


def status_counts(msg: RunStatus) -> tuple[int, ...]:
    """What a RunStatus reports, without its step: /run_status goes out when this changes."""
    return (msg.vehicles_in_network, msg.cavs_controlled, msg.collisions, msg.fallback_steps, msg.orphaned_cavs,
            msg.rejected_commands, msg.clamped_commands, msg.finished)


# -- agents -> bridge ------------------------------------------------------------------------------
def _lane_or_none(lane: int) -> int | None:
    return None if lane == NO_LANE_CHANGE else lane


def _lane_or_sentinel(lane: int | None) -> int:
    return NO_LANE_CHANGE if lane is None else lane


def command_batch(step: int, time_s: float, host: str, partition: tuple[int, int], commands: Sequence[Command],
                  declared: Sequence[tuple[str, str, int]] = ()) -> bytes:
    """The serialized CavCommands of one host's commands for step ``step`` at ``time_s`` (one per CAV, in
    order), its partition ``(index, count)``, the V2V messages it declares sent (sender, recipient, kind) and
    the games each CAV played (``Command.games``, flattened to the game_* arrays in the commands' order)."""
    sender, recipient, kind = zip(*declared) if declared else ((), (), ())
    games = [(c.vehicle_id, competitor, game_type) for c in commands for competitor, game_type in c.games]
    ego, competitor, game_type = zip(*games) if games else ((), (), ())
    return codec_of(CavCommands).encode({
        "header": _header(time_s), "step": step, "host": host, "partition_index": partition[0],
        "partition_count": partition[1], "vehicle_id": [c.vehicle_id for c in commands],
        "acceleration": [c.acceleration for c in commands],
        "target_lane": [_lane_or_sentinel(c.target_lane) for c in commands], "role": [c.role for c in commands],
        "signal_lane": [_lane_or_sentinel(c.signal_lane) for c in commands],
        "v2v_sender": sender, "v2v_recipient": recipient, "v2v_kind": kind,
        "game_ego": ego, "game_competitor": competitor, "game_type": game_type})


def commands_from(msg: Any) -> tuple[list[Command], list[tuple[str, str, int]]]:
    """Commands (each with its games) and V2V declarations of one CavCommands batch (ragged arrays are cut
    short; a game whose ego the batch does not command is dropped)."""
    ids, accelerations, lanes, roles = (msg.vehicle_id, _values(msg.acceleration), _values(msg.target_lane),
                                        _values(msg.role))
    n = min(len(ids), len(accelerations), len(lanes), len(roles))
    signals = [_lane_or_none(lane) for lane in _values(msg.signal_lane)[:n]]
    signals += [None] * (n - len(signals))
    played: dict[str, list[tuple[str, int]]] = {}
    for ego, competitor, game_type in zip(msg.game_ego, msg.game_competitor, _values(msg.game_type)):
        played.setdefault(ego, []).append((competitor, int(game_type)))
    commands = [Command(msg.step, ids[i], accelerations[i], _lane_or_none(lanes[i]), roles[i], msg.host, signals[i],
                        tuple(played.get(ids[i], ()))) for i in range(n)]
    declared = list(zip(msg.v2v_sender, msg.v2v_recipient, _values(msg.v2v_kind)))
    return commands, declared


# -- V2V -------------------------------------------------------------------------------------------
_V2V_FIELDS = ("sender", "recipient", "s", "speed", "acceleration", "length", "origin", "lane", "cost_lead",
               "cost_follow")


def v2v_batch(kind: V2VKind, step: int, time_s: float, messages: Sequence[V2VMessage]) -> bytes:
    """The serialized GameInvitations or GameResponses of the V2V messages a host sent at a step."""
    values: dict[str, Any] = {name: [getattr(m, name) for m in messages] for name in _V2V_FIELDS}
    values.update(header=_header(time_s), step=step)
    if kind == V2VKind.RESPONSE:
        values["invitation_step"] = [max(0, m.sent_step - 1) for m in messages]
        return codec_of(GameResponses).encode(values)
    return codec_of(GameInvitations).encode(values)


def v2v_entries(msg: Any) -> tuple[list[tuple], int]:
    """The batch's entries as (sender, recipient, s, speed, acceleration, length, origin, lane, cost_lead,
    cost_follow) tuples, and how many entries past its shortest array were cut (ragged arrays)."""
    columns = [_values(getattr(msg, name)) for name in _V2V_FIELDS]
    lengths = [len(c) for c in columns]
    return list(zip(*columns)), max(lengths) - min(lengths)


def v2v_messages(msg: Any, kind: V2VKind) -> tuple[list[tuple[tuple[str, str, int, int], V2VMessage | None]], int]:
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
def state_columns(msg: Any, vehicle_ids: Sequence[str]) -> list[np.ndarray]:
    """The AGENT_STATE_FIELDS columns of the named vehicles of a VehicleStates message, in that order."""
    row = {vid: i for i, vid in enumerate(msg.id)}
    rows = np.array([row[v] for v in vehicle_ids], dtype=np.int64)
    return [np.asarray(getattr(msg, name))[rows] for name in AGENT_STATE_FIELDS]


def radar_columns(msg: Any, cav_ids: Sequence[str]) -> tuple:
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
