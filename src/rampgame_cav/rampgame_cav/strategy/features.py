"""A CAV's observation as a fixed-size vector for a learned policy: the inputs a strategy gets, normalised.

The vector is built from what :meth:`~rampgame_cav.strategy.model.Observation` holds and nothing else: the
ego's own state, its radar tracks (this step's returns and the coasted ones, as the game sees them) and the V2V
delivered to it this step. Every entry is scaled to about [-1, 1] (clipped), so one network serves every CAV.
:data:`FEATURE_NAMES` is the layout, entry by entry; docs/learning.md explains each.
"""

from __future__ import annotations

import math

import numpy as np

from rampgame_cav.strategy.config import StrategyConfig
from rampgame_cav.strategy.model import Detection, EgoState, Geometry, V2VMessage
from rampgame_wire.enums import LANE_RAMP

DISTANCE_SCALE = 100.0   # m: a track 100 m away is at +-1
SPEED_SCALE = 10.0       # m/s: a range rate of 10 m/s is at +-1
ACCELERATION_SCALE = 5.0  # m/s^2: the strongest braking of Table 3 is at -1
RADAR_LANES = (LANE_RAMP, 0, 1)  # the lanes of the merge whose nearest tracks are observed

EGO_FEATURES = ("on_ramp", "lane", "s", "to_zone_end", "in_zone", "speed", "acceleration", "follow_bound",
                "zone_end_bound")
TRACK_FEATURES = ("present", "distance", "range_rate")
V2V_FEATURES = ("v2v_present", "v2v_distance", "v2v_range_rate", "v2v_on_ramp")
FEATURE_NAMES: tuple[str, ...] = EGO_FEATURES + tuple(
    f"lane{lane}_{side}_{name}" for lane in RADAR_LANES for side in ("ahead", "behind")
    for name in TRACK_FEATURES) + V2V_FEATURES
FEATURE_SIZE = len(FEATURE_NAMES)


def _clip(value: float, low: float = -1.0, high: float = 1.0) -> float:
    return low if value < low else high if value > high else value


def nearest_tracks(tracks: tuple[Detection, ...]) -> list[Detection | None]:
    """The nearest track ahead (distance >= 0) and behind of each lane of :data:`RADAR_LANES`, in that order
    (lane by lane, ahead before behind; None where there is none), as :func:`~rampgame_cav.strategy.lanes.neighbours`
    picks them."""
    slots: list[Detection | None] = [None] * (2 * len(RADAR_LANES))
    for d in tracks:
        if d.lane not in _LANE_SLOT:
            continue
        if d.distance >= 0:
            slot = _LANE_SLOT[d.lane]
            if slots[slot] is None or d.distance < slots[slot].distance:
                slots[slot] = d
        else:
            slot = _LANE_SLOT[d.lane] + 1
            if slots[slot] is None or d.distance > slots[slot].distance:
                slots[slot] = d
    return slots


_LANE_SLOT = {lane: 2 * i for i, lane in enumerate(RADAR_LANES)}


def v2v_features(ego: EgoState, v2v: tuple[V2VMessage, ...]) -> tuple[float, float, float, float]:
    """The sender nearest to the ego among this step's delivered V2V: presence, its distance and speed relative
    to the ego at sending, whether it is on the ramp (zeros when nothing was delivered)."""
    if not v2v:
        return 0.0, 0.0, 0.0, 0.0
    nearest = min(v2v, key=lambda m: (abs(m.s - ego.s), m.sender))
    return (1.0, _clip((nearest.s - ego.s) / DISTANCE_SCALE),
            _clip((nearest.speed - ego.speed) / SPEED_SCALE, -2.0, 2.0), float(nearest.lane == LANE_RAMP))


def observation_vector(config: StrategyConfig, ego: EgoState, tracks: tuple[Detection, ...],
                       v2v: tuple[V2VMessage, ...], geometry: Geometry, follow_bound: float,
                       zone_end_bound: float) -> np.ndarray:
    """The policy's input (:data:`FEATURE_NAMES`): ``follow_bound`` is the safety filter's car-following bound
    (Eq. 1 behind the own lane's leader, clamped), ``zone_end_bound`` the braking that stops before the end of
    the zone (+inf: none needed). Tracks: presence, distance / 100 m in [-1, 1], range rate / 10 m/s in [-2, 2]."""
    zone = geometry.merge_zone_length
    zone_end = config.accel_max if math.isinf(zone_end_bound) else zone_end_bound
    values = [float(ego.lane == LANE_RAMP), ego.lane / geometry.mainline_lanes,
              _clip(ego.s / DISTANCE_SCALE, -3.0, 3.0), _clip((zone - ego.s) / zone, -1.0, 3.0),
              float(0.0 <= ego.s < zone), ego.speed / config.desired_speed,
              _clip(ego.acceleration / ACCELERATION_SCALE), follow_bound / ACCELERATION_SCALE,
              _clip(zone_end / ACCELERATION_SCALE)]
    for track in nearest_tracks(tracks):
        if track is None:
            values += (0.0, 0.0, 0.0)
        else:
            values += (1.0, _clip(track.distance / DISTANCE_SCALE), _clip(track.range_rate / SPEED_SCALE, -2.0, 2.0))
    values += v2v_features(ego, v2v)
    return np.array(values, dtype=np.float64)
