"""The per-step messages encoded and decoded as whole arrays: CDR bytes straight from and into numpy.

rclpy converts a message field by field through Python objects, one element of a ``float64[]`` at a time.
Our per-step messages are flat and column-wise (a header, scalars, strings and primitive sequences), and
their CDR layout (XCDR1, little endian, as Fast DDS writes it for ROS 2) is a few fixed rules: a 4-byte
encapsulation header, each primitive aligned to its size from the payload's start, a ``uint32`` count
before a sequence, a string as ``uint32`` length (with its NUL), its bytes and a NUL. :class:`Codec` builds
the layout of a message type from the type itself (``get_fields_and_field_types``, which rosidl generates
from the ``.msg`` definition), so a field added to a message is in the codec too, and refuses a type it
cannot lay out flat. ``encode`` takes each field's value (a number, a string, a numpy array or a list of
strings) and returns the bytes rclpy publishes as they are; ``decode`` returns the fields, numeric
sequences as numpy arrays, from the bytes a raw subscription delivers, and raises ValueError on bytes that
are not such a message. Every other reader keeps the typed message: the bytes are the message's. Plain
Python and numpy (it reads the type, imports no ROS).
"""

from __future__ import annotations

import struct
from collections.abc import Mapping
from typing import Any

import numpy as np

ENCAPSULATION = b"\x00\x01\x00\x00"  # CDR, little endian
_NUMERIC = {"double": "<f8", "float": "<f4", "uint64": "<u8", "int64": "<i8", "uint32": "<u4", "int32": "<i4",
            "uint16": "<u2", "int16": "<i2", "uint8": "u1", "int8": "i1", "boolean": "?", "octet": "u1"}
_U32 = struct.Struct("<I")
_STAMP = struct.Struct("<iI")
_STRUCT = {"double": "d", "float": "f", "uint64": "Q", "int64": "q", "uint32": "I", "int32": "i", "uint16": "H",
           "int16": "h", "uint8": "B", "int8": "b", "boolean": "?", "octet": "B"}  # the same types for struct
_PADDING = [bytes(n) for n in range(8)]  # the zeros that align the next field
# strings a codec caches each way, cleared when full: more than the vehicle ids of a network at once, so the ids
# that recur every step stay cached and those of the vehicles a long run has seen leave do not pile up
CACHED_STRINGS = 4096
_HEADER = "std_msgs/Header"


class Codec:
    """The CDR layout of one flat message type, and its encoder and decoder."""

    def __init__(self, message_type: type) -> None:
        self.message_type = message_type
        self.fields: list[tuple[str, str, np.dtype | None]] = []  # (name, kind, numpy dtype)
        self._scalars: dict[str, struct.Struct] = {}                # a scalar field's packing
        for name, type_name in message_type.get_fields_and_field_types().items():
            if type_name == _HEADER:
                self.fields.append((name, "header", None))
            elif type_name == "string":
                self.fields.append((name, "string", None))
            elif type_name == "sequence<string>":
                self.fields.append((name, "strings", None))
            elif type_name in _NUMERIC:
                self.fields.append((name, "scalar", np.dtype(_NUMERIC[type_name])))
                self._scalars[name] = struct.Struct("<" + _STRUCT[type_name])
            elif type_name.startswith("sequence<") and type_name[9:-1] in _NUMERIC:
                self.fields.append((name, "array", np.dtype(_NUMERIC[type_name[9:-1]])))
            else:
                raise ValueError(f"{message_type.__name__}.{name}: {type_name} has no flat CDR layout here")
        self._fragments: dict[str, bytes] = {}  # a string's CDR, padded to 4 bytes, cached: ids recur each step
        self._trailing: dict[str, int] = {}     # its padding
        self._texts: dict[bytes, str] = {}      # and back
        # a string sequence's last block (count, then each string padded to 4 bytes but the last), by field: the
        # same ids come step after step, and a block starts 4-aligned, so its bytes do not depend on where it is
        self._blocks: dict[str, tuple[tuple[str, ...], bytes]] = {}
        self._read_blocks: dict[str, tuple[bytes, tuple[str, ...]]] = {}

    # -- encoding ------------------------------------------------------------------------------------------
    def encode(self, values: Mapping[str, Any]) -> bytes:
        """The serialized message of these field values (a header as ``(sec, nanosec, frame_id)``)."""
        out = bytearray(ENCAPSULATION)
        for name, kind, dtype in self.fields:
            value = values[name]
            if kind == "array":
                array = np.ascontiguousarray(value, dtype)
                size = dtype.itemsize
                out += _PADDING[-len(out) % 4]  # aligned from the payload's start, byte 4 of ``out``
                out += _U32.pack(len(array))
                if len(array):
                    out += _PADDING[(4 - len(out)) % size]
                    out += array.tobytes()
            elif kind == "strings":
                out += _PADDING[-len(out) % 4]
                out += self._string_block(name, tuple(value))
            elif kind == "scalar":
                out += _PADDING[(4 - len(out)) % dtype.itemsize]
                out += self._scalars[name].pack(value)
            elif kind == "string":
                self._put_string(out, value)
            else:
                sec, nanosec, frame_id = value
                out += _PADDING[-len(out) % 4]
                out += _STAMP.pack(sec, nanosec)
                self._put_string(out, frame_id)
        return bytes(out)

    def _string_block(self, name: str, texts: tuple[str, ...]) -> bytes:
        last = self._blocks.get(name)
        if last is not None and last[0] == texts:
            return last[1]
        parts = [self._fragments.get(text) or self._fragment(text) for text in texts]
        block = b"".join([_U32.pack(len(texts)), *parts])
        if texts:  # each string padded to 4 bytes for the next, but the last: what follows aligns itself
            block = block[:len(block) - self._trailing[texts[-1]]]
        self._blocks[name] = (texts, block)
        return block

    def _fragment(self, text: str) -> bytes:
        """A string's CDR (length with the NUL, bytes, NUL) padded to a multiple of 4 bytes, cached."""
        raw = text.encode()
        cdr = _U32.pack(len(raw) + 1) + raw + b"\x00"
        if len(self._fragments) >= CACHED_STRINGS:
            self._fragments.clear()
            self._trailing.clear()
        self._trailing[text] = -len(cdr) % 4
        self._fragments[text] = cdr + bytes(self._trailing[text])
        return self._fragments[text]

    def _put_string(self, out: bytearray, text: str) -> None:
        out += _PADDING[-len(out) % 4]
        fragment = self._fragments.get(text) or self._fragment(text)
        out += fragment[:len(fragment) - self._trailing[text]]

    # -- decoding ------------------------------------------------------------------------------------------
    def decode(self, data: bytes) -> dict[str, Any]:
        """The field values of a serialized message (numeric sequences as numpy arrays, read-only views).
        Raises ValueError for bytes that are not one (another encoding, cut short, a string not UTF-8)."""
        if data[:2] != ENCAPSULATION[:2]:
            raise ValueError(f"{self.message_type.__name__}: not little-endian CDR (encapsulation {data[:4]!r})")
        try:
            return self._decode(data)
        except (struct.error, ValueError) as error:  # UnicodeDecodeError is a ValueError
            raise ValueError(f"{self.message_type.__name__}: malformed CDR ({error})") from None

    def _decode(self, data: bytes) -> dict[str, Any]:
        data = bytes(data)
        pos, values = 4, {}
        for name, kind, dtype in self.fields:
            if kind == "array":
                pos += -pos % 4  # aligned from the payload's start, byte 4 of ``data``
                (count,) = _U32.unpack_from(data, pos)
                pos += 4
                if count:
                    pos += (4 - pos) % dtype.itemsize
                values[name] = np.frombuffer(data, dtype, count, pos)
                pos += count * dtype.itemsize
            elif kind == "strings":
                values[name], pos = self._get_string_block(name, data, pos + -pos % 4)
            elif kind == "scalar":
                pos += (4 - pos) % dtype.itemsize
                (values[name],) = self._scalars[name].unpack_from(data, pos)
                pos += dtype.itemsize
            elif kind == "string":
                values[name], pos = self._get_string(data, pos)
            else:
                pos += -pos % 4
                sec, nanosec = _STAMP.unpack_from(data, pos)
                text, pos = self._get_string(data, pos + 8)
                values[name] = (sec, nanosec, text)
        return values

    def _get_string_block(self, name: str, data: bytes, pos: int) -> tuple[tuple[str, ...], int]:
        """A string sequence at ``pos`` and the position after it; the last block's strings again when the bytes
        are the last block's (read the same way, they give the same strings)."""
        last = self._read_blocks.get(name)
        if last is not None and data[pos:pos + len(last[0])] == last[0]:
            return last[1], pos + len(last[0])
        (count,) = _U32.unpack_from(data, pos)
        end, texts, known, unpack = pos + 4, [], self._texts, _U32.unpack_from
        for _ in range(count):
            end += -end % 4  # 4-aligned from the payload's start, itself 4-aligned
            (size,) = unpack(data, end)
            stop = end + 3 + size  # the NUL
            if size == 0 or stop >= len(data) or data[stop]:
                raise ValueError(f"a string at byte {end} is not NUL-terminated within the message")
            raw = data[end + 4:stop]
            text = known.get(raw)
            if text is None:
                if len(known) >= CACHED_STRINGS:
                    known.clear()
                text = known[raw] = raw.decode()
            texts.append(text)
            end = stop + 1
        self._read_blocks[name] = (data[pos:end], tuple(texts))
        return self._read_blocks[name][1], end

    def _get_string(self, data: bytes, pos: int) -> tuple[str, int]:
        pos += -pos % 4
        (size,) = _U32.unpack_from(data, pos)
        stop = pos + 3 + size
        if size == 0 or stop >= len(data) or data[stop]:
            raise ValueError(f"a string at byte {pos} is not NUL-terminated within the message")
        raw = data[pos + 4:stop]
        text = self._texts.get(raw)
        if text is None:
            text = self._texts[raw] = raw.decode()
        return text, stop + 1
