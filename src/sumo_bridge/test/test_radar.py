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
