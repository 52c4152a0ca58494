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
from numba import njit

from rampgame_wire.enums import Sensor
from rampgame_wire.records import RadarReturns

SENSOR_FRONT, SENSOR_REAR = int(Sensor.FRONT), int(Sensor.REAR)  # plain integers, for the compiled kernel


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
        _load_kernels()

    def scan(self, s: np.ndarray, lane: np.ndarray, speed: np.ndarray, cav_index: np.ndarray) -> RadarReturns:
        """Detections of the CAVs ``cav_index`` among all vehicles (front bumpers ``s``, logical lanes).

        The true targets come from the compiled :func:`true_targets`; then misses and noise are drawn for every
        true target at once, in that fixed order: deterministic per seed. Detections are ordered per CAV, by
        lane offset (right to left), front before rear.
        """
        cfg = self.config
        cav_index = np.asarray(cav_index, dtype=np.int64)
        n_cav = len(cav_index)
        if n_cav == 0 or len(s) < 2:
            return _empty(n_cav)
        slot, target, sensor = true_targets(np.asarray(s, dtype=np.float64), np.asarray(lane, dtype=np.int64),
                                            cav_index, cfg.lanes_covered, float(cfg.front_range),
                                            float(cfg.rear_range))
        n = len(target)
        uniform = self._rng.random(n)
        range_noise = self._rng.normal(0.0, cfg.range_noise_std, n)
        range_rate_noise = self._rng.normal(0.0, cfg.range_rate_noise_std, n)
        return RadarReturns(*detected_returns(np.asarray(s, dtype=np.float64), np.asarray(speed, dtype=np.float64),
                                              cav_index, slot, target, sensor, uniform < cfg.detection_probability,
                                              range_noise, range_rate_noise))


@njit(cache=True)
def true_targets(s: np.ndarray, lane: np.ndarray, cav_index: np.ndarray, lanes_covered: int, front_range: float,
                 rear_range: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Every CAV's true targets before misses and noise: (the CAV's slot in ``cav_index``, the target's vehicle
    index, its sensor), per CAV by lane offset (right to left), front before rear.

    The vehicles are sorted by (lane, s) once, lanes far apart on one key; in every covered lane the front sensor
    sees the nearest vehicle ahead of the ego's front (the first key above it) within ``front_range``, the rear
    one the nearest behind within ``rear_range``: in the ego's lane the vehicle before it, in another lane also
    one exactly beside it (same s): no blind spot alongside. Needs two vehicles or more."""
    n, n_cav, width = len(s), len(cav_index), 2 * lanes_covered + 1
    stride = 4.0 * (np.abs(s).max() + front_range + rear_range + 1.0)
    key = lane.astype(np.float64) * stride + s
    order = np.argsort(key, kind="mergesort")
    sorted_key = key[order]
    slot = np.empty(2 * width * n_cav, dtype=np.int64)
    target = np.empty(2 * width * n_cav, dtype=np.int64)
    sensor = np.empty(2 * width * n_cav, dtype=np.uint8)
    found = 0
    for i in range(n_cav):
        ego = cav_index[i]
        ego_s = s[ego]
        for offset in range(-lanes_covered, lanes_covered + 1):
            target_lane = lane[ego] + offset
            query = float(target_lane) * stride + ego_s
            ahead = np.searchsorted(sorted_key, query, side="right")
            behind = (np.searchsorted(sorted_key, query, side="left") if offset == 0 else ahead) - 1
            if ahead < n:
                t = order[ahead]
                if lane[t] == target_lane and s[t] - ego_s <= front_range and t != ego:
                    slot[found], target[found], sensor[found] = i, t, SENSOR_FRONT
                    found += 1
            if behind >= 0:
                t = order[behind]
                if lane[t] == target_lane and ego_s - s[t] <= rear_range and t != ego:
                    slot[found], target[found], sensor[found] = i, t, SENSOR_REAR
                    found += 1
    return slot[:found], target[:found], sensor[:found]


@njit(cache=True)
def detected_returns(s: np.ndarray, speed: np.ndarray, cav_index: np.ndarray, slot: np.ndarray, target: np.ndarray,
                     sensor: np.ndarray, detected: np.ndarray, range_noise: np.ndarray, range_rate_noise: np.ndarray
                     ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The returns of the true targets that were ``detected``, with their noisy distance and range rate, as the
    fields of :class:`~rampgame_wire.records.RadarReturns` (CAV i's returns: ``first[i] .. first[i] + count[i]``)."""
    kept = np.flatnonzero(detected)
    count = np.zeros(len(cav_index), dtype=np.uint32)
    distance = np.empty(len(kept))
    range_rate = np.empty(len(kept))
    for k in range(len(kept)):
        j = kept[k]
        owner, t = cav_index[slot[j]], target[j]
        count[slot[j]] += 1
        distance[k] = s[t] - s[owner] + range_noise[j]
        range_rate[k] = speed[t] - speed[owner] + range_rate_noise[j]
    first = np.zeros(len(cav_index), dtype=np.uint32)
    for i in range(1, len(cav_index)):
        first[i] = first[i - 1] + count[i - 1]
    return first, count, target[kept], sensor[kept], distance, range_rate


def _load_kernels() -> None:
    """Call the kernels once on the argument types :meth:`Radar.scan` passes: they are loaded from numba's disk
    cache (or compiled) before the run, not inside its first step."""
    s, lane, cav_index = np.array([0.0, 1.0]), np.zeros(2, dtype=np.int64), np.zeros(1, dtype=np.int64)
    slot, target, sensor = true_targets(s, lane, cav_index, 1, 1.0, 1.0)
    noise = np.zeros(len(slot))
    detected_returns(s, s, cav_index, slot, target, sensor, noise < 1.0, noise, noise)


def _empty(n_cav: int) -> RadarReturns:
    zeros = np.zeros(n_cav, dtype=np.uint32)
    nothing = np.zeros(0)
    return RadarReturns(zeros, zeros.copy(), np.zeros(0, dtype=np.int64), np.zeros(0, dtype=np.uint8),
                        nothing, nothing.copy())
