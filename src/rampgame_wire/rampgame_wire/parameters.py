"""ROS parameters from a typed config tree (:mod:`rampgame_wire.config`), and the tree back from them.

Every leaf of a config (e.g. ``ScenarioConfig.demand.flow_veh_per_h``) becomes a parameter
named by its path under a prefix (``scenario.demand.flow_veh_per_h``) with the dataclass
default as its typed default, so a ROS parameter file keyed ``/**: ros__parameters:
scenario: ...`` and the plain YAML of :func:`rampgame_wire.config.load_section` are one format.
The bridge exposes ``scenario.*`` this way and the fleets ``strategy.*``.
"""

from __future__ import annotations

from collections.abc import Callable, Collection
from typing import Any

from rcl_interfaces.msg import FloatingPointRange, ParameterDescriptor, SetParametersResult
from rclpy.node import Node
from rclpy.parameter import Parameter

from rampgame_wire.config import flatten, unflatten


def declare_config_parameters(node: Node, prefix: str, defaults: Any, unit_ranges: Collection[str] = ()) -> list[str]:
    """Declare one typed parameter per leaf of ``defaults`` (those in ``unit_ranges`` limited to [0, 1]);
    return their full names."""
    names = []
    for path, value in flatten(defaults).items():
        name = f"{prefix}.{path}"
        descriptor = ParameterDescriptor(description=f"{prefix} parameter {path}")
        if path in unit_ranges:
            descriptor.floating_point_range = [FloatingPointRange(from_value=0.0, to_value=1.0, step=0.0)]
        node.declare_parameter(name, value, descriptor)
        names.append(name)
    return names


def config_mapping_from_parameters(node: Node, prefix: str, names: list[str]) -> dict[str, Any]:
    """The nested mapping of the current values of ``names`` (without the prefix)."""
    start = len(prefix) + 1
    flat = {}
    for name in names:
        value = node.get_parameter(name).value
        flat[name[start:]] = value if isinstance(value, (str, bool, int, float)) else list(value)
    return unflatten(flat)


def reject_changes_of(fixed: Callable[[str], bool], why: str) -> Callable[[list[Parameter]], SetParametersResult]:
    """A set-parameters callback that refuses every parameter ``fixed(name)`` holds for, saying ``why``."""
    def callback(params: list[Parameter]) -> SetParametersResult:
        changed = [p.name for p in params if fixed(p.name)]
        if changed:
            return SetParametersResult(successful=False, reason=f"{changed} {why}")
        return SetParametersResult(successful=True)
    return callback
