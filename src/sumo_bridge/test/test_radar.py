"""The radar model against ground truth: noise statistics, misses, occlusion, determinism."""

from __future__ import annotations

import numpy as np
import pytest

from rampgame_wire.enums import LANE_RAMP, Sensor
from sumo_bridge.radar import Radar, RadarConfig


def _traffic(rng: np.random.Generator, n: int = 80):
    lane = rng.integers(-1, 2, size=n)
    s = rng.uniform(-300.0, 400.0, size=n)
    speed = rng.uniform(5.0, 25.0, size=n)
    return s, lane, speed


def test_noise_and_detection_rate_match_the_configuration():
    cfg = RadarConfig(range_noise_std=0.5, range_rate_noise_std=0.2, detection_probability=0.9)
    radar, exact = Radar(cfg, seed=3), Radar(RadarConfig(range_noise_std=0.0, range_rate_noise_std=0.0,
                                                         detection_probability=1.0), seed=3)
    rng = np.random.default_rng(0)
    errors_d, errors_v, seen, possible = [], [], 0, 0
    for _ in range(200):
        s, lane, speed = _traffic(rng)
        cavs = np.arange(0, 80, 4)
        truth, noisy = exact.scan(s, lane, speed, cavs), radar.scan(s, lane, speed, cavs)
        possible += len(truth.target)
        seen += len(noisy.target)
        owner = np.repeat(cavs, noisy.count)
        errors_d.append(noisy.distance - (s[noisy.target] - s[owner]))
        errors_v.append(noisy.range_rate - (speed[noisy.target] - speed[owner]))
    errors_d, errors_v = np.concatenate(errors_d), np.concatenate(errors_v)
    assert len(errors_d) > 10000
    assert abs(errors_d.mean()) < 0.02 and errors_d.std() == pytest.approx(0.5, rel=0.05)
    assert abs(errors_v.mean()) < 0.01 and errors_v.std() == pytest.approx(0.2, rel=0.05)
    assert seen / possible == pytest.approx(0.9, abs=0.01)


def test_occlusion_range_and_lane_coverage():
    cfg = RadarConfig(range_noise_std=0.0, range_rate_noise_std=0.0, detection_probability=1.0)
    s = np.array([0.0, 30.0, 60.0, -40.0, 10.0, 20.0, 149.0, 0.0])
    lane = np.array([0, 0, 0, 0, LANE_RAMP, 2, 1, 1])
    speed = np.full(8, 20.0)
    returns = Radar(cfg, seed=1).scan(s, lane, speed, np.array([0]))
    seen = dict(zip(returns.target.tolist(), returns.sensor.tolist()))
    # 2 is occluded by 1; 5 is two lanes away; 7, exactly beside the ego, is seen by the rear sensor
    assert seen == {1: Sensor.FRONT, 3: Sensor.REAR, 4: Sensor.FRONT, 6: Sensor.FRONT, 7: Sensor.REAR}
    assert returns.distance[returns.target.tolist().index(7)] == 0.0


def test_rear_range_limits_detection():
    cfg = RadarConfig(rear_range=30.0, range_noise_std=0.0, range_rate_noise_std=0.0, detection_probability=1.0)
    s, lane, speed = np.array([0.0, -35.0]), np.array([0, 0]), np.array([20.0, 20.0])
    assert len(Radar(cfg, seed=1).scan(s, lane, speed, np.array([0])).target) == 0


def test_same_seed_same_returns():
    rng = np.random.default_rng(5)
    s, lane, speed = _traffic(rng)
    a = Radar(RadarConfig(), seed=9).scan(s, lane, speed, np.arange(10))
    b = Radar(RadarConfig(), seed=9).scan(s, lane, speed, np.arange(10))
    c = Radar(RadarConfig(), seed=10).scan(s, lane, speed, np.arange(10))
    assert np.array_equal(a.distance, b.distance) and np.array_equal(a.target, b.target)
    assert not np.array_equal(a.distance, c.distance)


@pytest.mark.parametrize("field,value", [("front_range", 0.0), ("detection_probability", 1.5),
                                         ("range_noise_std", -1.0), ("lanes_covered", 9)])
def test_bad_radar_parameters(field, value):
    with pytest.raises(ValueError):
        RadarConfig(**{field: value})


EXACT = RadarConfig(range_noise_std=0.0, range_rate_noise_std=0.0, detection_probability=1.0)


def _seen(returns, owner: int = 0) -> dict[int, tuple[int, float]]:
    start, count = int(returns.first[owner]), int(returns.count[owner])
    return {int(t): (int(k), float(d)) for t, k, d in zip(returns.target[start:start + count],
                                                          returns.sensor[start:start + count],
                                                          returns.distance[start:start + count])}


def test_targets_at_both_ends_of_the_sorted_order_and_at_the_exact_range_edges():
    # the ego (0) in lane 0 at s = 200; 1: the ramp's only vehicle, 50 m behind (the first of the lane-sorted order);
    # 2: lane 1, 80 m behind; 3: lane 1, exactly 150 m ahead (the front range; the last of the order); 4: lane 0,
    # 60 m ahead; 5: lane 0, exactly 100 m behind (the rear range); 6: lane 0, beyond the rear range
    s = np.array([200.0, 150.0, 120.0, 350.0, 260.0, 100.0, 99.0])
    lane = np.array([0, LANE_RAMP, 1, 1, 0, 0, 0])
    speed = np.array([20.0, 15.0, 18.0, 22.0, 19.0, 21.0, 20.0])
    returns = Radar(EXACT, seed=1).scan(s, lane, speed, np.array([0]))
    assert _seen(returns) == {1: (Sensor.REAR, -50.0), 2: (Sensor.REAR, -80.0), 3: (Sensor.FRONT, 150.0),
                              4: (Sensor.FRONT, 60.0), 5: (Sensor.REAR, -100.0)}
    rate = dict(zip(returns.target.tolist(), returns.range_rate.tolist()))
    assert rate == {1: -5.0, 2: -2.0, 3: 2.0, 4: -1.0, 5: 1.0}


def test_a_vehicle_behind_in_the_top_lane_is_never_seen_ahead():
    # the ego in lane 1; the top lane's (2) only vehicle 30 m behind it is the last of the sorted order: the front
    # sensor's search for lane 2 runs past every vehicle and must find none
    s, lane, speed = np.array([50.0, 20.0, 10.0]), np.array([1, 2, 0]), np.full(3, 20.0)
    seen = _seen(Radar(EXACT, seed=1).scan(s, lane, speed, np.array([0])))
    assert seen == {1: (Sensor.REAR, -30.0), 2: (Sensor.REAR, -40.0)}


def test_lanes_stay_apart_when_every_vehicle_is_near_the_merge_point():
    # positions within +-40 m: the lanes' sort keys must not interleave whatever the ranges
    s = np.array([0.0, 10.0, -10.0, 30.0, -30.0, 40.0])
    lane = np.array([0, 1, 1, LANE_RAMP, LANE_RAMP, 0])
    returns = Radar(EXACT, seed=1).scan(s, lane, np.full(6, 20.0), np.array([0]))
    assert _seen(returns) == {1: (Sensor.FRONT, 10.0), 2: (Sensor.REAR, -10.0), 3: (Sensor.FRONT, 30.0),
                              4: (Sensor.REAR, -30.0), 5: (Sensor.FRONT, 40.0)}


def test_two_vehicles_are_enough_and_a_lone_cav_sees_nothing():
    two = Radar(EXACT, seed=1).scan(np.array([0.0, 25.0]), np.array([0, 0]), np.array([20.0, 15.0]), np.array([0]))
    assert _seen(two) == {1: (Sensor.FRONT, 25.0)}
    lone = Radar(EXACT, seed=1).scan(np.array([5.0]), np.array([0]), np.array([20.0]), np.array([0]))
    assert lone.count.tolist() == [0] and lone.first.tolist() == [0] and len(lone.target) == 0


def test_each_cav_owns_its_block_and_the_layout_is_the_messages():
    # CAVs 0 (sees 2 ahead), 3 (none: 4500 m from anyone) and 1 (sees 4 beside-behind in lane 1; 2 is 480 m
    # behind, out of range): blocks in the CAVs' order
    s = np.array([0.0, 500.0, 20.0, 5000.0, 480.0])
    lane = np.array([0, 0, 0, 0, 1])
    returns = Radar(EXACT, seed=1).scan(s, lane, np.full(5, 20.0), np.array([0, 3, 1]))
    assert returns.count.tolist() == [1, 0, 1] and returns.first.tolist() == [0, 1, 1]
    assert returns.target.tolist() == [2, 4]
    assert returns.first.dtype == np.uint32 and returns.count.dtype == np.uint32 and returns.sensor.dtype == np.uint8
    last_empty = Radar(EXACT, seed=1).scan(s, lane, np.full(5, 20.0), np.array([0, 3]))
    assert last_empty.count.tolist() == [1, 0] and last_empty.first.tolist() == [0, 1]


def test_the_noise_is_the_seeded_streams_draw_added_to_the_truth():
    # the radar's stream is SeedSequence([seed, 17]) (docs/scenario.md): per scan one uniform per true target for
    # the miss, then one normal per target for the distance and one for the range rate, added to the truth
    cfg = RadarConfig(range_noise_std=0.5, range_rate_noise_std=0.2, detection_probability=1.0)
    s, lane, speed = np.array([0.0, 30.0, -20.0]), np.array([0, 0, 0]), np.array([20.0, 15.0, 25.0])
    returns = Radar(cfg, seed=4).scan(s, lane, speed, np.array([0]))
    stream = np.random.default_rng(np.random.SeedSequence([4, 17]))
    stream.random(2)
    distance_noise, rate_noise = stream.normal(0.0, 0.5, 2), stream.normal(0.0, 0.2, 2)
    assert returns.target.tolist() == [1, 2]  # front, then rear
    assert returns.distance.tolist() == (np.array([30.0, -20.0]) + distance_noise).tolist()
    assert returns.range_rate.tolist() == (np.array([-5.0, 5.0]) + rate_noise).tolist()


@pytest.mark.parametrize("field,value,message", [
    ("front_range", True, r"radar.front_range must be a finite number, got True"),
    ("rear_range", float("nan"), r"radar.rear_range must be a finite number, got nan"),
    ("range_noise_std", "0.2", r"radar.range_noise_std must be a finite number, got '0.2'"),
    ("front_range", 0.0, r"radar ranges must be front > 0, rear >= 0, got 0.0, 100.0"),
    ("rear_range", -1.0, r"radar ranges must be front > 0, rear >= 0, got 150.0, -1.0"),
    ("lanes_covered", 4, r"radar.lanes_covered must be in \[0, 3\], got 4"),
    ("lanes_covered", -1, r"radar.lanes_covered must be in \[0, 3\], got -1"),
    ("range_rate_noise_std", -0.1, r"^radar noise standard deviations must be >= 0$"),
    ("detection_probability", -0.1, r"radar.detection_probability must lie in \[0, 1\], got -0.1"),
])
def test_bad_radar_parameters_are_named_with_their_limits(field, value, message):
    with pytest.raises(ValueError, match=message):
        RadarConfig(**{field: value})


def test_the_edges_of_the_radar_parameters_are_allowed():
    for field, value in (("front_range", 0.5), ("rear_range", 0.0), ("rear_range", 0.5), ("lanes_covered", 0),
                         ("lanes_covered", 3), ("detection_probability", 0.0), ("detection_probability", 1.0),
                         ("range_noise_std", 0.0)):
        RadarConfig(**{field: value})


def _assert_empty_layout(returns, n_cav: int) -> None:
    assert returns.first.tolist() == [0] * n_cav == returns.count.tolist()
    assert returns.first.dtype == returns.count.dtype == np.uint32
    assert returns.target.dtype == np.int64 and returns.sensor.dtype == np.uint8
    for column in (returns.target, returns.sensor, returns.distance, returns.range_rate):
        assert column.shape == (0,)
    assert returns.distance.dtype == returns.range_rate.dtype == np.float64


def test_no_cav_or_a_lone_vehicle_gives_the_empty_layout():
    _assert_empty_layout(Radar(EXACT, seed=1).scan(np.array([5.0]), np.array([0]), np.array([20.0]), np.array([0])), 1)
    s, lane, speed = np.array([0.0, 30.0, 60.0]), np.array([0, 0, 1]), np.full(3, 20.0)
    _assert_empty_layout(Radar(EXACT, seed=1).scan(s, lane, speed, np.array([], dtype=np.int64)), 0)


@pytest.mark.parametrize("front,rear,s", [
    # a rear range of front + max|s| + 1 (31 m): any stride built with the ranges' difference is 0 here
    (10.0, 31.0, [0.0, 8.0, 5.0, -20.0]),
    # ranges below a metre with every vehicle within one
    (0.3, 0.0, [0.0, 0.25, -0.95, 0.2]),
])
def test_lanes_stay_apart_whatever_the_ranges(front, rear, s):
    cfg = RadarConfig(front_range=front, rear_range=rear, range_noise_std=0.0, range_rate_noise_std=0.0,
                      detection_probability=1.0)
    s, lane = np.array(s), np.array([0, 0, 1, LANE_RAMP])
    seen = _seen(Radar(cfg, seed=1).scan(s, lane, np.full(4, 20.0), np.array([0])))
    expected = {j: (Sensor.FRONT if s[j] > 0 else Sensor.REAR, float(s[j])) for j in range(1, 4)
                if 0 < s[j] <= front or -rear <= s[j] <= 0}
    assert seen == expected and 1 in seen  # the vehicle ahead in the ego's own lane is always there
