"""Module 1, conflict prediction (paper, Eq. 2 and Figure 2).

Ramp vehicles and mainline right-lane vehicles are already on one longitudinal axis (the
merge frame). The ego and each detected vehicle are projected forward at constant speed
over the horizon; a vehicle that comes within the safe distance of the ego at any time in
the horizon is a potential conflict.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from numba.extending import register_jitable

from rampgame_cav.strategy.config import StrategyConfig
from rampgame_cav.strategy.model import Detection, EgoState, Geometry
from rampgame_wire.enums import LANE_RAMP

HALTING_SPEED = 0.1  # m/s: below it a vehicle halts (SUMO's threshold in its queue and summary outputs)
# m: an unmerged ramp vehicle this close to the end of the zone is at its end (the bridge's zone-end wait counts the
# same reach, sumo_bridge.metrics.ZONE_END_REACH: a test holds them equal)
ZONE_END_REACH = 10.0

if TYPE_CHECKING:
    import numpy as np

    Values = float | np.ndarray


def safe_distance(config: StrategyConfig, ego_speed: float) -> float:
    """D_safe of Eq. 2: ``safe_distance`` plus ``safe_distance_time_gap`` times the ego speed."""
    return config.safe_distance + config.safe_distance_time_gap * ego_speed


def is_potential_conflict(config: StrategyConfig, ego_speed: float, ego_length: float,
                          other_distance: float, other_speed: float, other_length: float) -> bool:
    """Eq. 2 over the horizon ``config.conflict_horizon`` (the negation of :func:`stays_clear`)."""
    return not stays_clear(config, ego_speed, ego_length, other_distance, other_speed, other_length)


def stays_clear(config: StrategyConfig, ego_speed: Values, ego_length: Values, other_distance: Values,
                other_speed: Values, other_length: Values) -> bool | np.ndarray:
    """Whether the other vehicle stays out of the band around the ego for the whole horizon: floats, or numpy
    arrays element by element (the batched decide screens all tracks at once with the same operations).

    The paper's test at the end of the horizon, ``v_i dt + D <= v_j dt + d_ij`` (other stays
    ahead) or ``v_i dt - D >= v_j dt + d_ij`` (other stays behind), is applied at both ends of
    the horizon: with constant speeds the relative position is linear in time, so the other
    vehicle avoids the band around the ego for the whole horizon exactly when it is on the same
    side of the band at both ends. With ``conflict_include_lengths`` the band is measured bumper
    to bumper (the leader's length is added on the side it occupies).
    """
    d_safe = safe_distance(config, ego_speed)
    ahead_bound = d_safe + (other_length if config.conflict_include_lengths else 0.0)
    behind_bound = -d_safe - (ego_length if config.conflict_include_lengths else 0.0)
    later = other_distance + (other_speed - ego_speed) * config.conflict_horizon
    stays_ahead = (other_distance >= ahead_bound) & (later >= ahead_bound)
    stays_behind = (other_distance <= behind_bound) & (later <= behind_bound)
    return stays_ahead | stays_behind


def is_unmerged_ramp(lane: int, s: float, geometry: Geometry) -> bool:
    """A vehicle on the ramp or the acceleration lane that still has to merge."""
    return lane == LANE_RAMP and s < geometry.merge_zone_length


def stands_at_zone_end(config: StrategyConfig, lane: int, s: float, speed: float, geometry: Geometry) -> bool:
    """An unmerged ramp vehicle halting where the zone-end braking stops it: its front within ``min_gap`` of the
    point ``zone_end_margin`` short of the end of the merging zone (the first of a queue there, not the next)."""
    return is_unmerged_ramp(lane, s, geometry) and speed < HALTING_SPEED \
        and s >= geometry.merge_zone_length - config.zone_end_margin - config.min_gap


def halts_near_zone_end(lane: int, s: float, speed: float, geometry: Geometry, reach: float = ZONE_END_REACH) -> bool:
    """An unmerged ramp vehicle halting with its front within ``reach`` of the end of the merging zone (by default
    ``ZONE_END_REACH``: what the bridge counts as a zone-end wait)."""
    return is_unmerged_ramp(lane, s, geometry) and speed < HALTING_SPEED \
        and s >= geometry.merge_zone_length - reach


def is_mainline_right(lane: int, s: float, geometry: Geometry) -> bool:
    """A vehicle in the mainline's right lane upstream of the end of the merging zone."""
    return lane == 0 and s < geometry.merge_zone_length


def plays_merging_games(ego: EgoState, geometry: Geometry) -> bool:
    """Whether the ego is where merging games happen (unmerged ramp, or mainline right lane)."""
    return is_unmerged_ramp(ego.lane, ego.s, geometry) or is_mainline_right(ego.lane, ego.s, geometry)


def is_game_pair(ego: EgoState, other_lane: int, other_s: float, geometry: Geometry) -> bool:
    """Whether the ego and another vehicle compete for the same merge (one ramp, one mainline)."""
    if is_unmerged_ramp(ego.lane, ego.s, geometry):
        return is_mainline_right(other_lane, other_s, geometry)
    if is_mainline_right(ego.lane, ego.s, geometry):
        return is_unmerged_ramp(other_lane, other_s, geometry)
    return False


def find_conflicts(config: StrategyConfig, ego: EgoState, detections: tuple[Detection, ...],
                   geometry: Geometry) -> list[Detection]:
    """The conflict list: detected competitors (Eq. 2) of the ego's merge, nearest first."""
    if is_unmerged_ramp(ego.lane, ego.s, geometry):
        competes = is_mainline_right
    elif is_mainline_right(ego.lane, ego.s, geometry):
        competes = is_unmerged_ramp
    else:
        return []
    conflicts = [d for d in detections
                 if competes(d.lane, ego.s + d.distance, geometry)
                 and is_potential_conflict(config, ego.speed, ego.length, d.distance,
                                           max(0.0, ego.speed + d.range_rate), d.length)]
    if len(conflicts) > 1:
        conflicts.sort(key=_nearest_first)
    return conflicts


def _nearest_first(d: Detection) -> tuple[float, str]:
    return abs(d.distance), d.track_id


# Eq. 2 for the batch's kernels, registered by a call as consensus.py's laws are (so that mutmut reaches it)
register_jitable(safe_distance)
register_jitable(stays_clear)
