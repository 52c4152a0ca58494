"""Gap acceptance for lane changes (module 2, conflict avoidance; module 6, merging)."""

from __future__ import annotations

import math

from rampgame_cav.strategy.config import StrategyConfig
from rampgame_cav.strategy.model import Detection, EgoState


def neighbours(detections: tuple[Detection, ...], lane: int) -> tuple[Detection | None, Detection | None]:
    """The nearest detected leader (distance >= 0) and follower (distance < 0) in ``lane``."""
    leader = follower = None
    for d in detections:
        if d.lane != lane:
            continue
        if d.distance >= 0:
            if leader is None or d.distance < leader.distance:
                leader = d
        elif follower is None or d.distance > follower.distance:
            follower = d
    return leader, follower


def time_to_collision(gap: float, closing_speed: float) -> float:
    """Gap over closing speed; +inf when the gap is not closing."""
    return gap / closing_speed if closing_speed > 0 else math.inf


def is_gap_acceptable(config: StrategyConfig, gap: float, follower_speed: float, closing_speed: float) -> bool:
    """A bumper-to-bumper ``gap`` is safe for a follower at ``follower_speed`` closing at ``closing_speed``."""
    required = max(config.lane_change_min_gap, config.lane_change_time_gap * follower_speed)
    return gap >= required and time_to_collision(gap, closing_speed) >= config.lane_change_min_ttc


def is_lane_change_safe(config: StrategyConfig, ego: EgoState, detections: tuple[Detection, ...],
                        target_lane: int) -> bool:
    """Gap and TTC to the target lane's leader and follower both acceptable (Module 2's test)."""
    leader, follower = neighbours(detections, target_lane)
    if leader is not None:
        gap = leader.distance - leader.length
        if not is_gap_acceptable(config, gap, ego.speed, -leader.range_rate):
            return False
    if follower is not None:
        gap = -follower.distance - ego.length
        follower_speed = max(0.0, ego.speed + follower.range_rate)
        if not is_gap_acceptable(config, gap, follower_speed, follower.range_rate):
            return False
    return True
