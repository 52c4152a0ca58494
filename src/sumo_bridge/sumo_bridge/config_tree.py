"""Dotted-path views of nested config dataclasses (for ROS parameters and parameter files)."""

from __future__ import annotations

import dataclasses
from typing import Any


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
