"""ROS parameters from a typed config dataclass tree, and the tree back from parameters.

Every leaf of the config (e.g. ``ScenarioConfig.demand.flow_veh_per_h``) becomes a
parameter named by its path under a prefix (``scenario.demand.flow_veh_per_h``) with the
dataclass default as its typed default, so a ROS parameter file keyed
``/**: ros__parameters: scenario: ...`` and the plain YAML of ``from_yaml`` are one format.
"""

from __future__ import annotations

from typing import Any

from rcl_interfaces.msg import FloatingPointRange, ParameterDescriptor
from rclpy.node import Node

from sumo_bridge.config_tree import flatten, unflatten

UNIT_RANGES = {"demand.penetration", "demand.ramp_share", "v2v.loss", "radar.detection_probability"}


def declare_config_parameters(node: Node, prefix: str, defaults: Any) -> list[str]:
    """Declare one typed parameter per leaf of ``defaults``; return their full names."""
    names = []
    for path, value in flatten(defaults).items():
        name = f"{prefix}.{path}"
        descriptor = ParameterDescriptor(description=f"{prefix} parameter {path}")
        if path in UNIT_RANGES:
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
