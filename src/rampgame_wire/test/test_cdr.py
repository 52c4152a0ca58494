"""The CDR codec against rclpy's own serialization, for random messages of every per-step type (hypothesis)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings, strategies as st
from rampgame_msgs.msg import (CavCommands, GameInvitations, GameResponses, RadarDetections, RunStatus, StepInfo,
                               VehicleStates)
from rclpy.serialization import deserialize_message, serialize_message

from cdr_helpers import message_values, same_except_padding
from rampgame_wire import cdr
from rampgame_wire.cdr import Codec

TYPES = (VehicleStates, RadarDetections, StepInfo, CavCommands, GameInvitations, GameResponses, RunStatus)
BOUNDS = {"uint8": (0, 255), "int8": (-128, 127), "uint32": (0, 2 ** 32 - 1), "int32": (-2 ** 31, 2 ** 31 - 1),
          "uint64": (0, 2 ** 64 - 1), "int64": (-2 ** 63, 2 ** 63 - 1), "uint16": (0, 2 ** 16 - 1)}
texts = st.text(st.characters(blacklist_categories=("Cs",), blacklist_characters="\x00"), max_size=12)
doubles = st.floats(allow_nan=True, allow_infinity=True, width=64)


def _value(type_name: str):
    """A hypothesis strategy for one field of a message."""
    if type_name.startswith("sequence<"):
        return st.lists(_value(type_name[9:-1]), max_size=6)
    if type_name == "string":
        return texts
    if type_name in ("double", "float"):
        return doubles if type_name == "double" else st.floats(width=32)
    if type_name == "boolean":
        return st.booleans()
    return st.integers(*BOUNDS[type_name])


@st.composite
def messages(draw, message_type):
    message = message_type()
    for name, type_name in message_type.get_fields_and_field_types().items():
        if type_name == "std_msgs/Header":
            message.header.stamp.sec = draw(st.integers(-2 ** 31, 2 ** 31 - 1))
            message.header.stamp.nanosec = draw(st.integers(0, 999_999_999))
            message.header.frame_id = draw(texts)
        else:
            setattr(message, name, draw(_value(type_name)))
    return message


def _same(ours, theirs) -> bool:
    if isinstance(theirs, np.ndarray) or isinstance(ours, np.ndarray):
        a, b = np.asarray(ours), np.asarray(theirs)
        return a.shape == b.shape and a.tobytes() == b.astype(a.dtype).tobytes()  # NaN-aware, bit for bit
    if isinstance(theirs, float):
        return np.float64(ours).tobytes() == np.float64(theirs).tobytes()
    return list(ours) == list(theirs) if isinstance(theirs, (list, tuple)) else ours == theirs


@pytest.mark.parametrize("message_type", TYPES, ids=lambda t: t.__name__)
def test_the_codec_writes_and_reads_rclpys_bytes(message_type):
    codec = Codec(message_type)

    @settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
    @given(messages(message_type))
    def check(message):
        theirs = serialize_message(message)
        ours = codec.encode(message_values(message, codec))
        # the same bytes but for the padding, which Fast CDR leaves uninitialised
        assert same_except_padding(ours, theirs, codec)
        # rclpy reads ours as the message (NaN compares unequal: compare the re-serialized bytes)
        again = deserialize_message(ours, message_type)
        assert same_except_padding(serialize_message(again), theirs, codec)
        # and ours reads theirs into the message's fields
        decoded = codec.decode(theirs)
        for name, value in message_values(message, codec).items():
            assert _same(decoded[name], value), name

    check()


def test_a_message_that_is_not_flat_is_refused():
    from rampgame_msgs.msg import GameDecisions

    with pytest.raises(ValueError, match="no flat CDR layout"):
        Codec(GameDecisions)


def test_big_endian_bytes_are_refused():
    with pytest.raises(ValueError, match="not little-endian"):
        Codec(StepInfo).decode(b"\x00\x00\x00\x00" + bytes(64))


def test_a_string_sequence_read_again_at_another_offset_or_changed_is_read_right():
    """The codec reuses a string sequence's last bytes and strings: where the block sits, and whether one id
    changed, must not matter."""
    codec = Codec(VehicleStates)
    for frame_id, ids in (("merge", ["main.1", "ramp.22"]), ("m", ["main.1", "ramp.22"]), ("m", ["main.1", "ramp.2"]),
                          ("merge!", ["main.1", "ramp.2", "é"]), ("merge!", [])):
        message = VehicleStates(id=ids, s=[1.0] * len(ids))
        message.header.frame_id = frame_id
        ours = codec.encode(message_values(message, codec))
        assert same_except_padding(ours, serialize_message(message), codec)
        assert list(codec.decode(ours)["id"]) == ids
        assert list(codec.decode(serialize_message(message))["id"]) == ids


def test_the_string_caches_stay_bounded_over_a_long_run_and_the_bytes_stay_right(monkeypatch):
    """A long run's vehicle ids come and go: the caches are cleared when full, every message still right."""
    monkeypatch.setattr(cdr, "CACHED_STRINGS", 8)
    codec = Codec(VehicleStates)
    for k in range(60):  # five vehicles in the network at each step, one new id a step: 64 ids in all
        ids = [f"main.{j}" for j in range(k, k + 5)]
        message = VehicleStates(id=ids, s=[float(j) for j in range(5)])
        message.header.frame_id = "merge"  # one string new per message: the caches reach their bound exactly
        ours = codec.encode(message_values(message, codec))
        assert same_except_padding(ours, serialize_message(message), codec)
        assert list(codec.decode(serialize_message(message))["id"]) == ids
        assert max(len(codec._fragments), len(codec._trailing), len(codec._texts)) <= 8


def _with_string(codec: Codec, marker: str) -> tuple[bytearray, int]:
    """A valid CavCommands serialization holding ``marker`` once, and the byte position of its length."""
    message = CavCommands(host=marker if marker.startswith("HOST") else "h", vehicle_id=["main.1", marker])
    data = bytearray(codec.encode(message_values(message, codec)))
    return data, bytes(data).index(marker.encode()) - 4


@pytest.mark.parametrize("marker", ["HOSTX", "RAMPX"])  # a string field, a string in a sequence
def test_a_malformed_string_is_a_clear_error_never_a_crash(marker):
    codec = Codec(CavCommands)
    data, at = _with_string(codec, marker)
    assert marker in str(codec.decode(bytes(data)))
    for name, corrupt in (("no length", lambda d: d.__setitem__(slice(at, at + 4), (0).to_bytes(4, "little"))),
                          ("its NUL at the message's end", lambda d: d.__setitem__(
                              slice(at, at + 4), (len(d) - at - 3).to_bytes(4, "little"))),
                          ("past the end", lambda d: d.__setitem__(slice(at, at + 4), (10 ** 6).to_bytes(4, "little"))),
                          ("not NUL-terminated", lambda d: d.__setitem__(at + 4 + len(marker), ord("!")))):
        broken = bytearray(data)
        corrupt(broken)
        with pytest.raises(ValueError, match=r"^CavCommands: malformed CDR \(a string at byte \d+ is not "
                                             r"NUL-terminated within the message\)$"):
            codec.decode(bytes(broken))


def test_bytes_of_another_encoding_are_named_with_their_encapsulation():
    expected = r"^StepInfo: not little-endian CDR \(encapsulation b'\\x00\\x00\\x00\\x00'\)$"
    with pytest.raises(ValueError, match=expected):
        Codec(StepInfo).decode(b"\x00\x00\x00\x00\x05" + bytes(64))
    with pytest.raises(ValueError, match=r"^StepInfo: malformed CDR \(.+\)$"):
        Codec(StepInfo).decode(b"\x00\x01\x00\x00\x05")  # cut short


def test_plain_python_values_are_written_as_the_fields_types():
    # a caller may give lists: each array is written as its field's type (uint8 as one byte, not as an int64)
    codec = Codec(VehicleStates)
    values = message_values(VehicleStates(id=["a", "b"], origin=[1, 0], lane=[-1, 2], s=[1.5, -2.0]), codec)
    plain = {name: (list(value) if hasattr(value, "__len__") and not isinstance(value, (str, tuple)) else value)
             for name, value in values.items()}
    assert codec.encode(plain) == codec.encode(values)
    decoded = codec.decode(codec.encode(plain))
    assert decoded["origin"].tolist() == [1, 0] and decoded["lane"].tolist() == [-1, 2]
    assert decoded["s"].tolist() == [1.5, -2.0]
