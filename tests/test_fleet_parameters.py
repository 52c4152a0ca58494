"""The fleet's strategy parameters are ROS parameters: typed defaults, overrides, a bad value refused, fixed once up."""

from __future__ import annotations

import pytest
from rclpy.parameter import Parameter

from rampgame_cav.fleet_node import CavFleetNode
from rampgame_cav.strategy import StrategyConfig


def _fleet(context, **values) -> CavFleetNode:
    return CavFleetNode(context=context,
                        parameter_overrides=[Parameter(k, value=v) for k, v in values.items()])


def test_every_strategy_field_is_a_parameter_and_an_override_reaches_the_strategy(ros_context):
    fleet = _fleet(ros_context, **{"strategy.time_gap": 1.5, "strategy_name": "game_theory"})
    try:
        defaults = StrategyConfig().as_dict()
        assert {n[len("strategy."):] for n in fleet._parameters if n.startswith("strategy.")} == set(defaults)
        assert fleet.get_parameter("strategy.desired_speed").value == 20.0
        assert fleet.strategy_config == StrategyConfig(time_gap=1.5)
        refused = fleet.set_parameters([Parameter("strategy.time_gap", value=2.0)])[0]
        assert not refused.successful and "read once" in refused.reason
        assert fleet.get_parameter("strategy.time_gap").value == 1.5
    finally:
        fleet.destroy_node()


def test_a_bad_strategy_value_is_refused_with_its_name(ros_context):
    with pytest.raises(ValueError, match="strategy.accel_min must be < 0"):
        _fleet(ros_context, **{"strategy.accel_min": 1.0})
