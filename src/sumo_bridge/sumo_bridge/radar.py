"""Simulated radar: what each CAV's front and rear sensors return at one step.

Model (docs/scenario.md, "Radar"): per CAV a front and a rear sensor with their own range,
covering the ego's lane and ``lanes_covered`` lanes to each side (the ramp lane is beside
mainline lane 0). In every covered lane a sensor sees only the nearest vehicle in its
direction: the ones behind it are occluded. Each true target is detected with probability
``detection_probability``; distance and range rate carry independent Gaussian noise. The
random stream is seeded, so the same seed gives the same returns. Works on plain arrays of
the step's ground truth (the bridge's records), never on SUMO.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from rampgame_wire.enums import Sensor
from rampgame_wire.records import RadarReturns


@dataclass(frozen=True)
class RadarConfig:
    """Sensor parameters (m, m/s, probability)."""

    front_range: float = 150.0
    rear_range: float = 100.0
    lanes_covered: int = 1
    range_noise_std: float = 0.2
    range_rate_noise_std: float = 0.1
    detection_probability: float = 0.99

    def __post_init__(self) -> None:
        for name in ("front_range", "rear_range", "range_noise_std", "range_rate_noise_std",
                     "detection_probability"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
                raise ValueError(f"radar.{name} must be a finite number, got {value!r}")
        if self.front_range <= 0 or self.rear_range < 0:
            raise ValueError(f"radar ranges must be front > 0, rear >= 0, got {self.front_range}, {self.rear_range}")
        if not 0 <= self.lanes_covered <= 3:
            raise ValueError(f"radar.lanes_covered must be in [0, 3], got {self.lanes_covered}")
        if self.range_noise_std < 0 or self.range_rate_noise_std < 0:
            raise ValueError("radar noise standard deviations must be >= 0")
        if not 0.0 <= self.detection_probability <= 1.0:
            raise ValueError(f"radar.detection_probability must lie in [0, 1], got {self.detection_probability}")


class Radar:
    """The radars of all CAVs, with one seeded noise stream."""

    def __init__(self, config: RadarConfig, seed: int) -> None:
        self.config = config
        self._rng = np.random.default_rng(np.random.SeedSequence([seed, 17]))

    def scan(self, s: np.ndarray, lane: np.ndarray, speed: np.ndarray, cav_index: np.ndarray) -> RadarReturns:
        """Detections of the CAVs ``cav_index`` among all vehicles (front bumpers ``s``, logical lanes).

        Vectorised over CAVs: vehicles are sorted by (lane, s) once; for each covered lane
        offset the nearest vehicle ahead and behind every CAV comes from one ``searchsorted``.
        Detections are ordered per CAV, by lane offset (right to left), front before rear.
        """
        cfg = self.config
        cav_index = np.asarray(cav_index, dtype=np.int64)
        n_cav = len(cav_index)
        offsets = np.arange(-cfg.lanes_covered, cfg.lanes_covered + 1)
        if n_cav == 0 or len(s) < 2:
            return _empty(n_cav)
        # one sorted key per vehicle: lanes far apart, position within the lane
        stride = 4.0 * (np.abs(s).max() + cfg.front_range + cfg.rear_range + 1.0)
        key = lane.astype(np.float64) * stride + s
        order = np.argsort(key, kind="stable")
        sorted_key = key[order]
        ego_s = s[cav_index]
        query = (lane[cav_index][:, None] + offsets[None, :]) * stride + ego_s[:, None]   # (n_cav, lanes)
        ahead = np.searchsorted(sorted_key, query, side="right")
        # behind: in the ego's lane the vehicle before it; in other lanes also one exactly
        # beside it (same s), which the rear sensor covers: no blind spot alongside
        behind = np.where(offsets[None, :] == 0, np.searchsorted(sorted_key, query, side="left"), ahead) - 1
        ahead_ok = ahead < len(order)
        behind_ok = behind >= 0
        ahead_target = order[np.minimum(ahead, len(order) - 1)]
        behind_target = order[np.maximum(behind, 0)]
        target_lane = lane[cav_index][:, None] + offsets[None, :]
        ahead_ok &= (lane[ahead_target] == target_lane) & (s[ahead_target] - ego_s[:, None] <= cfg.front_range)
        behind_ok &= (lane[behind_target] == target_lane) & (ego_s[:, None] - s[behind_target] <= cfg.rear_range)
        ahead_ok &= ahead_target != cav_index[:, None]
        behind_ok &= behind_target != cav_index[:, None]
        # (n_cav, lanes, 2): front then rear per lane; the valid ones in row-major order
        targets = np.empty((n_cav, len(offsets), 2), dtype=np.int64)
        targets[:, :, 0], targets[:, :, 1] = ahead_target, behind_target
        valid = np.empty(targets.shape, dtype=bool)
        valid[:, :, 0], valid[:, :, 1] = ahead_ok, behind_ok
        slot, column = np.nonzero(valid.reshape(n_cav, -1))
        target = targets.reshape(n_cav, -1)[slot, column]
        sensor = np.where(column % 2 == 0, Sensor.FRONT, Sensor.REAR).astype(np.uint8)
        owner = cav_index[slot]
        # misses and noise drawn for every true target in a fixed order: deterministic per seed
        n = len(target)
        detected = self._rng.random(n) < cfg.detection_probability
        distance = s[target] - s[owner] + self._rng.normal(0.0, cfg.range_noise_std, n)
        range_rate = speed[target] - speed[owner] + self._rng.normal(0.0, cfg.range_rate_noise_std, n)
        kept_counts = np.bincount(slot[detected], minlength=n_cav)
        first = np.cumsum(kept_counts) - kept_counts
        return RadarReturns(first.astype(np.uint32), kept_counts.astype(np.uint32), target[detected],
                            sensor[detected], distance[detected], range_rate[detected])


def _empty(n_cav: int) -> RadarReturns:
    zeros = np.zeros(n_cav, dtype=np.uint32)
    nothing = np.zeros(0)
    return RadarReturns(zeros, zeros.copy(), np.zeros(0, dtype=np.int64), np.zeros(0, dtype=np.uint8),
                        nothing, nothing.copy())
