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


def leader_ahead_of(detections: tuple[Detection, ...], lane: int, distance: float,
                    excluded: str) -> Detection | None:
    """The nearest detection in ``lane`` ahead of both the ego and a competitor ``distance`` m ahead of it (< 0:
    behind), other than the competitor's own track ``excluded``: the vehicle the ego follows once it leads the
    competitor."""
    leader = None
    for d in detections:
        if d.lane == lane and d.distance >= 0 and d.distance > distance and d.track_id != excluded \
                and (leader is None or d.distance < leader.distance):
            leader = d
    return leader


def time_to_collision(gap: float, closing_speed: float) -> float:
    """Gap over closing speed; +inf when the gap is not closing."""
    return gap / closing_speed if closing_speed > 0 else math.inf


def is_gap_acceptable(config: StrategyConfig, gap: float, follower_speed: float, closing_speed: float) -> bool:
    """A bumper-to-bumper ``gap`` is safe for a follower at ``follower_speed`` closing at ``closing_speed``."""
    required = max(config.lane_change_min_gap, config.lane_change_time_gap * follower_speed)
    return gap >= required and time_to_collision(gap, closing_speed) >= config.lane_change_min_ttc


def is_clear_of_entry(config: StrategyConfig, ego: EgoState, entry_s: float) -> bool:
    """The road's upstream end, where a vehicle can appear that no sensor saw coming, is far enough behind
    the ego that such a vehicle, arriving at the desired speed, would be an acceptable follower in any lane.

    A lane-change test on the radar alone cannot cover it: a car inserted beside the ego in the very frame
    a confirmed gap completes, and missed by the radar in that frame, has no track to be remembered by."""
    arriving = max(config.desired_speed, ego.speed)
    return is_gap_acceptable(config, ego.s - ego.length - entry_s, arriving, arriving - ego.speed)


def comfortable_braking_room(config: StrategyConfig, speed: float, to_speed: float = 0.0) -> float:
    """Distance to slow from ``speed`` down to ``to_speed`` braking at ``comfortable_decel``: ``(v^2 - u^2) / 2b``
    (0 when not faster)."""
    return max(0.0, speed ** 2 - to_speed ** 2) / (2.0 * config.comfortable_decel)


def can_stop_behind(config: StrategyConfig, gap: float, follower_speed: float, ego_speed: float) -> bool:
    """A follower ``gap`` m behind (bumper to bumper) can come down to the ego's speed braking at no more
    than ``comfortable_decel`` and still keep ``lane_change_min_gap``: ``gap >= min_gap + (v_f^2 - v^2) / 2b``."""
    return gap >= config.lane_change_min_gap + comfortable_braking_room(config, follower_speed, ego_speed)


def can_fall_in_behind(config: StrategyConfig, gap: float, follower_speed: float, ego_speed: float,
                       pull_away: float) -> bool:
    """A follower ``gap`` m behind (bumper to bumper), braking at ``comfortable_decel``, and the ego, pulling away
    from ``ego_speed`` at ``pull_away`` m/s^2 (>= 0), keep ``lane_change_min_gap`` when their speeds meet:
    ``gap >= min_gap + (v_f - v)^2 / 2(a + b)`` (the closing speed falls at a + b). Two moving vehicles, where
    :func:`can_stop_behind` has the ego come to a standstill (docs/algorithm.md #21)."""
    closing = max(0.0, follower_speed - ego_speed)
    return gap >= config.lane_change_min_gap + closing ** 2 / (2.0 * (max(0.0, pull_away) + config.comfortable_decel))


def fits_behind(config: StrategyConfig, front: float, speed: float, predicted_front: float, leader_length: float,
                last_front: float) -> bool:
    """Whether a lane-0 vehicle (front ``front``, ``speed``) can still be ``min_gap`` behind a ramp vehicle
    (``leader_length`` long) whose front is at most at ``last_front``: at its front predicted for its follow
    action, or where braking at ``comfortable_decel`` from now stops it (docs/algorithm.md #19). A follower
    closing in on that spot at walking pace is predicted a fraction of a metre past it within the cost
    horizon, but can stop there: that order is not a stand-off."""
    stop_front = front + comfortable_braking_room(config, speed)
    return min(predicted_front, stop_front) + leader_length + config.min_gap <= last_front


def is_lane_change_safe(config: StrategyConfig, ego: EgoState, detections: tuple[Detection, ...],
                        target_lane: int, committing: bool = False, pull_away: float | None = None) -> bool:
    """Gap and TTC to the target lane's leader and follower both acceptable (Module 2's test).

    ``committing`` (a ramp vehicle that must otherwise stop at the end of the merging zone): the
    follower need only be able to brake comfortably behind the ego instead of meeting the TTC bound, as
    a human merging from a standstill expects the car behind to let it in: behind the ego pulling away
    at ``pull_away`` m/s^2 once in the lane (:func:`can_fall_in_behind`), or, with ``pull_away`` None,
    behind the ego come to a standstill (:func:`can_stop_behind`)."""
    leader, follower = neighbours(detections, target_lane)
    if leader is not None:
        gap = leader.distance - leader.length
        if not is_gap_acceptable(config, gap, ego.speed, -leader.range_rate):
            return False
    if follower is not None:
        gap = -follower.distance - ego.length
        follower_speed = max(0.0, ego.speed + follower.range_rate)
        if committing:
            if pull_away is None:
                return can_stop_behind(config, gap, follower_speed, ego.speed)
            return can_fall_in_behind(config, gap, follower_speed, ego.speed, pull_away)
        if not is_gap_acceptable(config, gap, follower_speed, follower.range_rate):
            return False
    return True
