"""Typed configuration trees: frozen dataclasses built from mappings, YAML files and ROS parameters, one way.

A configuration is a tree of frozen dataclasses whose fields carry their types (float, int,
bool, str, tuples, nested sections) and whose ``__post_init__`` checks ranges. :func:`build`
makes one from nested mappings, converting and checking every leaf by its type hint and
naming the offending path; :func:`load_section` reads a YAML file, plain or a ROS 2 parameter
file (``/**: ros__parameters:`` holding the section nested or as dotted names); and
:func:`flatten` / :func:`unflatten` give the dotted-path view that ROS parameters use
(:mod:`rampgame_wire.parameters`). Pure Python: the strategy library uses it without ROS.
"""

from __future__ import annotations

import dataclasses
import typing
from pathlib import Path
from typing import Any, TypeVar

import yaml

T = TypeVar("T")


def build(cls: type[T], data: Any, where: str) -> T:
    """An instance of dataclass ``cls`` from nested mappings; unknown keys and bad values raise ``ValueError``
    naming their path under ``where``."""
    if not isinstance(data, dict):
        raise ValueError(f"{where} must be a mapping, got {data!r}")
    hints = typing.get_type_hints(cls)
    known = {f.name for f in dataclasses.fields(cls)}
    unknown = sorted(set(data) - known)
    if unknown:
        raise ValueError(f"unknown key(s) {unknown} in {where}; known: {sorted(known)}")
    values = {name: _convert(hints[name], raw, f"{where}.{name}") for name, raw in data.items()}
    try:
        return cls(**values)
    except TypeError as error:
        raise ValueError(f"{where}: {error}") from error


def _convert(hint: Any, raw: Any, where: str) -> Any:
    if dataclasses.is_dataclass(hint):
        return build(hint, raw, where)
    if typing.get_origin(hint) is tuple:
        if not isinstance(raw, (list, tuple)):
            raise ValueError(f"{where} must be a list, got {raw!r}")
        args = typing.get_args(hint)
        if len(args) == 2 and args[1] is Ellipsis:
            return tuple(_convert(args[0], v, where) for v in raw)
        if len(raw) != len(args):
            raise ValueError(f"{where} must have {len(args)} items, got {raw!r}")
        return tuple(_convert(a, v, where) for a, v in zip(args, raw))
    if hint is float:
        if isinstance(raw, bool) or not isinstance(raw, (int, float)):
            raise ValueError(f"{where} must be a number, got {raw!r}")
        return float(raw)  # YAML writes 3 for 3.0
    if hint is int:
        if isinstance(raw, bool) or not isinstance(raw, int):
            raise ValueError(f"{where} must be an integer, got {raw!r}")
        return raw
    if hint is bool:
        if not isinstance(raw, bool):
            raise ValueError(f"{where} must be true or false, got {raw!r}")
        return raw
    if hint is str:
        if not isinstance(raw, str):
            raise ValueError(f"{where} must be a string, got {raw!r}")
        return raw
    raise ValueError(f"{where}: unsupported type {hint!r}")


def load_section(path: Path | str, section: str) -> dict[str, Any]:
    """The nested mapping of ``section`` in a YAML file: the whole file if it is a plain mapping, or, in a
    ROS 2 parameter file, ``/**: ros__parameters:`` ``section:`` (nested) and ``section.*`` (dotted) merged."""
    try:
        data = yaml.safe_load(Path(path).read_text()) or {}
    except OSError as error:
        raise ValueError(f"cannot read {section} file {path}: {error.strerror}") from error
    except yaml.YAMLError as error:
        raise ValueError(f"malformed {section} file {path}: {error}") from error
    if not isinstance(data, dict):
        raise ValueError(f"{section} file {path} must hold a mapping")
    if "/**" not in data:
        return data
    params = (data["/**"] or {}).get("ros__parameters", {}) or {}
    prefix = section + "."
    dotted = {k[len(prefix):]: v for k, v in params.items() if k.startswith(prefix)}
    nested = params.get(section, {})
    if not isinstance(nested, dict):
        raise ValueError(f"{section} in {path} must be a mapping, got {nested!r}")
    return {**nested, **unflatten(dotted)}


def flatten(config: Any, prefix: str = "") -> dict[str, Any]:
    """Leaf path -> value (tuples become lists) of a dataclass tree."""
    flat: dict[str, Any] = {}
    for f in dataclasses.fields(config):
        value = getattr(config, f.name)
        path = f"{prefix}{f.name}"
        if dataclasses.is_dataclass(value):
            flat.update(flatten(value, path + "."))
        else:
            flat[path] = list(value) if isinstance(value, tuple) else value
    return flat


def unflatten(flat: dict[str, Any]) -> dict[str, Any]:
    """Inverse of :func:`flatten` into nested mappings."""
    nested: dict[str, Any] = {}
    for path, value in flat.items():
        *parents, leaf = path.split(".")
        node = nested
        for name in parents:
            node = node.setdefault(name, {})
        node[leaf] = value
    return nested
