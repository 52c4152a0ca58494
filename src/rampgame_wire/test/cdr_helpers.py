"""Test helpers of the CDR codec: a typed message's fields in the codec's form, and a comparison of two
serializations that ignores padding (Fast CDR leaves its padding bytes uninitialised)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from rampgame_wire.cdr import _U32, Codec


def _aligned(pos: int, size: int) -> int:
    return pos + (-(pos - 4) % size)


def message_values(message: Any, codec: Codec) -> dict[str, Any]:
    """A typed message's fields in the codec's form (a test and conversion helper, not the fast path)."""
    values = {}
    for name, kind, _ in codec.fields:
        value = getattr(message, name)
        if kind == "header":
            value = (value.stamp.sec, value.stamp.nanosec, value.frame_id)
        values[name] = value
    return values


def same_except_padding(ours: bytes, theirs: bytes, codec: Codec) -> bool:
    """Whether two serializations of one message agree at every byte that is not padding: Fast CDR leaves its
    padding bytes uninitialised, and rclpy's buffer may run on past the payload's end (uninitialised too)."""
    values = _payload_bytes(ours, codec)
    return len(theirs) >= len(ours) and all(ours[i] == theirs[i] for i in values)


def _payload_bytes(data: bytes, codec: Codec) -> Sequence[int]:
    """The indices of the bytes that carry values (not padding) in a serialization made by ``codec``."""
    indices = list(range(4))
    pos = 4

    def take(start: int, size: int) -> int:
        indices.extend(range(start, start + size))
        return start + size

    def string(position: int) -> int:
        position = _aligned(position, 4)
        (size,) = _U32.unpack_from(data, position)
        return take(position, 4 + size)

    for _, kind, dtype in codec.fields:
        if kind == "header":
            pos = string(take(_aligned(pos, 4), 8))
        elif kind == "string":
            pos = string(pos)
        elif kind == "strings":
            pos = _aligned(pos, 4)
            (count,) = _U32.unpack_from(data, pos)
            pos = take(pos, 4)
            for _ in range(count):
                pos = string(pos)
        elif kind == "scalar":
            size = dtype.itemsize
            pos = take(_aligned(pos, size), size)
        else:
            size = dtype.itemsize
            pos = _aligned(pos, 4)
            (count,) = _U32.unpack_from(data, pos)
            pos = take(pos, 4)
            if count:
                pos = take(_aligned(pos, size), count * size)
    return indices
