"""The strategy's parameters: Table 3 defaults, validation with the field's name, YAML."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from rampgame_cav.strategy import Geometry, StrategyConfig


def test_table3_defaults():
    cfg = StrategyConfig()
    assert (cfg.desired_speed, cfg.accel_min, cfg.accel_max, cfg.time_gap, cfg.min_gap,
            cfg.headway_threshold) == (20.0, -5.0, 3.0, 1.0, 5.0, 3.0)


@pytest.mark.parametrize("field,value", [
    ("desired_speed", 0.0), ("accel_min", 1.0), ("accel_max", -1.0), ("time_gap", -0.1),
    ("conflict_horizon", 0.0), ("cost_horizon", math.nan), ("d2e_mode", "sometimes"),
    ("legacy_competitor_model", "psychic"), ("identification_timeout_steps", 0),
    ("conflict_include_lengths", "yes"), ("consensus_k", math.inf), ("comfortable_decel", 6.0),
])
def test_bad_values_name_the_field(field, value):
    with pytest.raises(ValueError, match=field):
        StrategyConfig(**{field: value})


def test_unknown_keys_are_rejected():
    with pytest.raises(ValueError, match=r"unknown key\(s\) \['desired_sped'\] in strategy"):
        StrategyConfig.from_mapping({"desired_sped": 20.0})
    with pytest.raises(ValueError, match="strategy.time_gap must be a number"):
        StrategyConfig.from_mapping({"time_gap": "1 s"})


def test_plain_and_ros_yaml(tmp_path):
    plain = tmp_path / "plain.yaml"
    plain.write_text("conflict_horizon: 3\nd2e_mode: current\n")
    cfg = StrategyConfig.from_yaml(plain)
    assert cfg.conflict_horizon == 3.0 and isinstance(cfg.conflict_horizon, float)
    assert cfg.d2e_mode == "current"
    ros = tmp_path / "ros.yaml"
    ros.write_text("/**:\n  ros__parameters:\n    strategy:\n      time_gap: 1.5\n    strategy.min_gap: 4\n")
    assert (StrategyConfig.from_yaml(ros).time_gap, StrategyConfig.from_yaml(ros).min_gap) == (1.5, 4.0)


def test_unreadable_and_malformed_yaml(tmp_path):
    with pytest.raises(ValueError, match="cannot read"):
        StrategyConfig.from_yaml(tmp_path / "missing.yaml")
    bad = tmp_path / "bad.yaml"
    bad.write_text("a: [1, 2\n")
    with pytest.raises(ValueError, match="malformed"):
        StrategyConfig.from_yaml(bad)


def test_shipped_config_file_loads():
    cfg = StrategyConfig.from_yaml(Path(__file__).resolve().parents[1] / "config" / "strategy.yaml")
    assert cfg == StrategyConfig()


@pytest.mark.parametrize("entry", [0.0, 10.0, math.nan])
def test_a_road_entry_must_lie_upstream_of_the_merge_point(entry):
    with pytest.raises(ValueError, match="geometry.mainline_entry_s"):
        Geometry(mainline_entry_s=entry)
