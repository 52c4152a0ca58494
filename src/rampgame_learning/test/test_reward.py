"""The learning environment's reward on hand-built steps: TTC by hand, each term, the collision, bad weights."""

from __future__ import annotations

import math

import numpy as np
import pytest

from rampgame_learning.reward import RewardConfig, step_rewards, time_to_collision_ahead
from rampgame_fuel import FuelModel
from rampgame_wire.records import RadarReturns, StepData

DT = 0.02
MOVES = FuelModel.load()


def _data(ids, lane, s, speed, accel=None, length=5.0) -> StepData:
    n, empty = len(ids), np.zeros(0)
    radar = RadarReturns(np.zeros(0, np.int64), np.zeros(0, np.int64), np.zeros(0, np.int64), np.zeros(0, np.int8),
                         empty, empty)
    return StepData(1, DT, tuple(ids), np.zeros(n, np.uint8), np.array(lane, np.int8), np.array(s, float),
                    np.array(speed, float), np.zeros(n) if accel is None else np.array(accel, float),
                    np.full(n, length), np.zeros(n), np.zeros(n), np.zeros(n), np.ones(n, bool), np.ones(n, bool),
                    radar, tuple(ids), (), ())


def test_ttc_is_the_bumper_gap_over_the_closing_speed_to_the_leader_in_the_same_lane():
    data = _data(["a", "b", "c", "d", "e"], [0, 0, 0, 1, -1], [0.0, 25.0, 100.0, 10.0, 3.0],
                 [20.0, 10.0, 30.0, 20.0, 5.0])
    ttc = time_to_collision_ahead(data)
    assert ttc[0] == pytest.approx((25.0 - 5.0 - 0.0) / (20.0 - 10.0))  # a behind b: 20 m at 10 m/s closing
    assert ttc[1] == math.inf  # b behind c, which pulls away
    assert ttc[2] == math.inf and ttc[3] == math.inf and ttc[4] == math.inf  # no leader in their lanes
    overlap = _data(["a", "b"], [0, 0], [0.0, 4.0], [10.0, 10.0])
    assert time_to_collision_ahead(overlap)[0] == 0.0


def test_the_reward_is_each_terms_rate_times_the_step():
    config = RewardConfig()
    data = _data(["a", "b"], [0, 0], [0.0, 25.0], [20.0, 10.0], accel=[0.0, 1.0])
    rewards = step_rewards(config, MOVES, data, ["a", "b"], (), DT)
    fuel = MOVES.fuel_rate(np.array([20.0, 10.0]), np.array([0.0, 1.0]))
    # a: TTC 2 s against a 3 s threshold -> penalty 1 - 2/3; b: free
    assert rewards["a"] == pytest.approx(DT * (20.0 / 20.0 - 0.5 * fuel[0] - (1.0 - 2.0 / 3.0)))
    assert rewards["b"] == pytest.approx(DT * (10.0 / 20.0 - 0.5 * fuel[1]))
    assert fuel[0] > 0 and fuel[1] > 0


def test_a_collision_costs_its_weight_once_and_a_departed_agent_only_that():
    config = RewardConfig(speed_weight=0.0, fuel_weight=0.0, ttc_weight=0.0, collision_weight=50.0)
    data = _data(["a"], [0], [0.0], [20.0])
    rewards = step_rewards(config, MOVES, data, ["a", "gone"], ("a", "human.3", "gone"), DT)
    assert rewards == {"a": -50.0, "gone": -50.0}
    assert step_rewards(config, MOVES, data, ["gone"], (), DT) == {"gone": 0.0}


@pytest.mark.parametrize("field, value", [("speed_weight", -1.0), ("fuel_weight", math.nan),
                                          ("ttc_threshold", 0.0), ("desired_speed", math.inf)])
def test_a_bad_weight_is_refused(field, value):
    with pytest.raises(ValueError, match=f"reward.{field}"):
        RewardConfig(**{field: value})


def test_the_merge_reward_is_the_windows_lost_time_fuel_and_close_calls_shared_by_every_cav():
    config = RewardConfig(kind="merge", window_before=50.0, window_after=20.0)
    # zone 89 m: the window is -50 .. 109 m; "far" (s = -60) and "past" (s = 120) are outside it
    data = _data(["a", "b", "far", "past"], [0, 0, 0, 0], [0.0, 25.0, -60.0, 120.0], [20.0, 10.0, 0.0, 0.0],
                 accel=[0.0, 1.0, 0.0, 0.0])
    rewards = step_rewards(config, MOVES, data, ["a", "x"], (), DT, zone_length=89.0, waiting=3)
    fuel = MOVES.fuel_rate(np.array([20.0, 10.0]), np.array([0.0, 1.0]))
    # lost: a 0, b 1 - 10/20 = 0.5, and the 3 waiting at the entries; close calls: a at TTC 2 s, 1 - 2/3
    expected = -DT * ((0.5 + 3) + 0.5 * fuel.sum() + (1.0 - 2.0 / 3.0))
    assert rewards == {"a": pytest.approx(expected), "x": pytest.approx(expected)}
    # one collision (its two vehicles) costs its weight once, to everybody
    collided = step_rewards(config, MOVES, data, ["a"], ("a", "b"), DT, zone_length=89.0, waiting=3)
    assert collided["a"] == pytest.approx(expected - 100.0)
    with pytest.raises(ValueError, match="merging zone's length"):
        step_rewards(config, MOVES, data, ["a"], (), DT)
    with pytest.raises(ValueError, match="reward.kind must be one of"):
        RewardConfig(kind="team")
