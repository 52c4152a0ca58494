"""Every rampgame_msgs type crosses DDS between two nodes of one process unchanged."""

from __future__ import annotations

import inspect
import math

import pytest
import rampgame_msgs.msg as rampgame_msgs
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.qos import QoSProfile, ReliabilityPolicy, DurabilityPolicy

from ros_helpers import spin_until

MESSAGE_TYPES = [cls for _, cls in inspect.getmembers(rampgame_msgs, inspect.isclass)
                 if hasattr(cls, "get_fields_and_field_types")]

_SCALARS = {
    "string": lambda i: f"veh.{i}",
    "double": lambda i: 1.25 * i - 0.5,
    "float": lambda i: 0.5 * i,
    "boolean": lambda i: i % 2 == 1,
    "int8": lambda i: -i,
    "uint8": lambda i: i,
    "int32": lambda i: -7 * i,
    "uint32": lambda i: 7 * i,
    "int64": lambda i: -(2 ** 40) * i,
    "uint64": lambda i: (2 ** 40) * i + 3,
}


def _message_class(type_name: str):
    package, name = type_name.split("/")
    module = __import__(f"{package}.msg", fromlist=[name])
    return getattr(module, name)


def _value(type_name: str, i: int):
    if type_name.startswith("sequence<"):
        inner = type_name[len("sequence<"):-1]
        return [_value(inner, i + k) for k in range(3)]
    if type_name in _SCALARS:
        return _SCALARS[type_name](i)
    return filled(_message_class(type_name), i)


def filled(cls, i: int = 1):
    """An instance of ``cls`` whose every field holds a distinct non-default value."""
    msg = cls()
    for k, (field, type_name) in enumerate(cls.get_fields_and_field_types().items()):
        setattr(msg, field, _value(type_name, i + k + 1))
    return msg


def test_every_message_type_is_covered():
    names = {cls.__name__ for cls in MESSAGE_TYPES}
    assert {"VehicleStates", "RadarDetections", "GameInvitations", "GameResponses", "CavCommands",
            "StepInfo", "GameDecision", "GameDecisions", "ScenarioInfo", "RunStatus"} <= names


def test_per_step_messages_carry_a_step_id():
    for cls in MESSAGE_TYPES:
        fields = cls.get_fields_and_field_types()
        # ScenarioInfo is latched once; DriverInput is a person's key press, on the wall clock
        if "header" in fields and cls.__name__ not in ("ScenarioInfo", "DriverInput"):
            assert fields.get("step") == "uint64", cls.__name__


@pytest.mark.parametrize("cls", MESSAGE_TYPES, ids=lambda c: c.__name__)
def test_round_trip_over_dds(ros_context, cls):
    qos = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.VOLATILE)
    sender = Node("roundtrip_sender", context=ros_context)
    receiver = Node("roundtrip_receiver", context=ros_context)
    executor = SingleThreadedExecutor(context=ros_context)
    executor.add_node(sender)
    executor.add_node(receiver)
    try:
        received = []
        receiver.create_subscription(cls, "/roundtrip", received.append, qos)
        publisher = sender.create_publisher(cls, "/roundtrip", qos)
        original = filled(cls)
        assert spin_until(executor, lambda: publisher.get_subscription_count() > 0), "no discovery"
        publisher.publish(original)
        assert spin_until(executor, lambda: bool(received)), f"{cls.__name__} never arrived"
        assert received[0] == original
    finally:
        executor.shutdown()
        sender.destroy_node()
        receiver.destroy_node()


def test_filled_messages_differ_from_defaults():
    # the round trip above would pass trivially if filled() left fields at their defaults
    for cls in MESSAGE_TYPES:
        assert filled(cls) != cls(), cls.__name__
    assert not math.isnan(filled(rampgame_msgs.GameDecision).ego_cost_lead)
