"""Eq. 2's conflict list and the lane-change gap tests with several vehicles in several lanes, by hand.

Defaults: D_safe = 5 m + 1 s * v_ego, a 2 s horizon, lengths included (the leader's on its side); gap
acceptance max(5 m, 0.5 s * v_follower) and a 4 s TTC. The ego is 4 m long and the others 6 m, so that a test
taking the wrong vehicle's length fails.
"""

from __future__ import annotations

import pytest

from rampgame_cav.strategy import LANE_RAMP, Detection, EgoState, Geometry, Origin, StrategyConfig
from rampgame_cav.strategy.conflict import (ZONE_END_REACH, find_conflicts, halts_near_zone_end, is_game_pair,
                                            is_potential_conflict, plays_merging_games, stands_at_zone_end)
from rampgame_cav.strategy.lanes import (fits_behind, is_clear_of_entry, is_lane_change_safe, leader_ahead_of,
                                         neighbours, time_to_collision)

CFG = StrategyConfig()
GEOMETRY = Geometry()  # 89 m zone, two mainline lanes


def _ramp_ego(s: float = -50.0, speed: float = 10.0) -> EgoState:
    return EgoState("ego", Origin.RAMP, LANE_RAMP, s, speed, 0.0, 4.0)


def _other(track: str, lane: int, distance: float, range_rate: float = 0.0) -> Detection:
    return Detection(track, lane, distance, range_rate, 6.0)


@pytest.mark.parametrize("distance, range_rate, conflict", [
    # ahead at the ego's speed: the band ends D_safe = 15 m plus the other's 6 m ahead of the ego's front
    (21.0, 0.0, False), (20.99, 0.0, True),
    # behind: it ends 15 m plus the ego's own 4 m behind
    (-19.0, 0.0, False), (-18.99, 0.0, True),
    # closing from ahead at 5 m/s: at 2 s it is 30 - 10 = 20 m ahead, inside the band; at 4.5 m/s 21 m: outside
    (30.0, -5.0, True), (30.0, -4.5, False),
    # a much faster vehicle passing through the band within the horizon: -30 m now, +30 m at 2 s
    (-30.0, 30.0, True),
    # a stopped vehicle 45 m ahead (radar range rate -15 at an ego speed of 10: its speed is 0, not -5): at 2 s
    # it is 45 - 20 = 25 m ahead, outside; read as -5 m/s it would be 15 m ahead, inside
    (45.0, -15.0, False),
    # stopped 40.5 m ahead: at 2 s 20.5 m ahead, inside (were it creeping at 1 m/s: 22.5 m, outside)
    (40.5, -10.0, True),
])
def test_eq2_band_over_the_horizon(distance, range_rate, conflict):
    ego = _ramp_ego()
    assert bool(find_conflicts(CFG, ego, (_other("x", 0, distance, range_rate),), GEOMETRY)) == conflict
    speed = max(0.0, ego.speed + range_rate)
    assert is_potential_conflict(CFG, ego.speed, ego.length, distance, speed, 6.0) == conflict


def test_the_papers_literal_band_is_front_to_front():
    # conflict_include_lengths false: D_safe = 15 m on either side, no vehicle's length added
    literal = StrategyConfig(conflict_include_lengths=False)
    for distance, conflict in ((15.0, False), (14.99, True), (-15.0, False), (-14.99, True)):
        assert is_potential_conflict(literal, 10.0, 4.0, distance, 10.0, 6.0) == conflict


def test_halting_near_the_zone_end_by_hand():
    # the 89 m zone, the 10 m reach: an unmerged ramp vehicle below 0.1 m/s with its front at 79 m up to 89 m
    zone = GEOMETRY.merge_zone_length
    assert ZONE_END_REACH == 10.0
    for lane, s, speed, halts in ((LANE_RAMP, zone - 10.0, 0.0, True), (LANE_RAMP, zone - 10.01, 0.0, False),
                                  (LANE_RAMP, zone - 0.01, 0.099, True), (LANE_RAMP, zone - 0.01, 0.1, False),
                                  (LANE_RAMP, zone, 0.0, False), (LANE_RAMP, 50.0, 5.0, False),
                                  (0, zone - 4.0, 0.0, False), (0, zone - 4.0, 5.0, False)):
        assert halts_near_zone_end(lane, s, speed, GEOMETRY) == halts, (lane, s, speed)
    assert halts_near_zone_end(LANE_RAMP, zone - 15.0, 0.0, GEOMETRY, reach=15.0)
    assert not halts_near_zone_end(LANE_RAMP, zone - 15.0, 0.0, GEOMETRY, reach=14.0)


def test_where_merging_games_are_played():
    zone = GEOMETRY.merge_zone_length
    for lane, s, plays in ((LANE_RAMP, -100.0, True), (LANE_RAMP, zone - 0.01, True), (LANE_RAMP, zone, False),
                           (0, zone - 0.01, True), (0, zone, False), (1, 0.0, False)):
        assert plays_merging_games(EgoState("e", Origin.RAMP, lane, s, 10.0, 0.0, 4.0), GEOMETRY) == plays
    ramp, main = _ramp_ego(10.0), EgoState("m", Origin.MAINLINE, 0, 10.0, 10.0, 0.0, 4.0)
    assert is_game_pair(ramp, 0, 50.0, GEOMETRY) and not is_game_pair(ramp, 0, zone, GEOMETRY)
    assert not is_game_pair(ramp, LANE_RAMP, 50.0, GEOMETRY) and not is_game_pair(ramp, 1, 50.0, GEOMETRY)
    assert is_game_pair(main, LANE_RAMP, -30.0, GEOMETRY) and not is_game_pair(main, LANE_RAMP, zone, GEOMETRY)
    assert not is_game_pair(main, 0, 20.0, GEOMETRY)
    left = EgoState("l", Origin.MAINLINE, 1, 10.0, 10.0, 0.0, 4.0)
    assert not is_game_pair(left, LANE_RAMP, 10.0, GEOMETRY)


def test_who_competes_with_whom():
    # a ramp ego in the acceleration lane (s = 80): lane-0 vehicles upstream of the zone end compete; one whose
    # front is past the end (80 + 10 = 90 > 89) does not, nor do lane 1 or ramp vehicles
    ego = _ramp_ego(80.0, 10.0)
    detections = (_other("past_end", 0, 10.0), _other("lane_1", 1, 0.0), _other("ramp", LANE_RAMP, -8.0),
                  _other("in_zone", 0, 8.0))
    assert [d.track_id for d in find_conflicts(CFG, ego, detections, GEOMETRY)] == ["in_zone"]
    # a right-lane mainline ego competes with unmerged ramp vehicles only (not merged ones, not lane 1)
    main = EgoState("main", Origin.MAINLINE, 0, 20.0, 10.0, 0.0, 4.0)
    detections = (_other("ramp", LANE_RAMP, 2.0), _other("merged", 0, 12.0), _other("left", 1, -3.0),
                  _other("ramp_past_end", LANE_RAMP, 70.0))
    assert [d.track_id for d in find_conflicts(CFG, main, detections, GEOMETRY)] == ["ramp"]
    # a left-lane ego plays no merging game
    left = EgoState("left", Origin.MAINLINE, 1, 20.0, 10.0, 0.0, 4.0)
    assert find_conflicts(CFG, left, (_other("ramp", LANE_RAMP, 2.0),), GEOMETRY) == []


def test_the_conflict_list_is_nearest_first_by_absolute_distance_then_track():
    ego = _ramp_ego()
    detections = (_other("b", 0, -8.0), _other("c", 0, 5.0), _other("a", 0, 12.0), _other("d", 0, -5.0))
    assert [d.track_id for d in find_conflicts(CFG, ego, detections, GEOMETRY)] == ["c", "d", "b", "a"]
    assert [d.track_id for d in find_conflicts(CFG, ego, detections[:2], GEOMETRY)] == ["c", "b"]


def test_the_target_lanes_leader_gap_counts_its_length_and_its_closing_speed():
    ego = EgoState("ego", Origin.MAINLINE, 0, 20.0, 10.0, 0.0, 4.0)
    # 10.5 m ahead, 6 m long: a 4.5 m gap, below the 5 m minimum (without its length: 10.5, enough)
    assert not is_lane_change_safe(CFG, ego, (_other("l", 1, 10.5),), 1)
    assert is_lane_change_safe(CFG, ego, (_other("l", 1, 11.0),), 1)
    # a 7 m gap to a leader 2 m/s slower: TTC 3.5 s < 4 s (a leader pulling away at 2 m/s: no TTC at all)
    assert not is_lane_change_safe(CFG, ego, (_other("l", 1, 13.0, -2.0),), 1)
    assert is_lane_change_safe(CFG, ego, (_other("l", 1, 13.0, 2.0),), 1)
    # only the target lane counts
    assert is_lane_change_safe(CFG, ego, (_other("l", 0, 6.5, -5.0), _other("r", 2, 6.5, -5.0)), 1)


def test_the_target_lanes_follower_gap_is_behind_the_egos_rear_at_the_followers_speed():
    ego = EgoState("ego", Origin.MAINLINE, 0, 20.0, 14.0, 0.0, 4.0)
    # 11 m behind the front: 11 - 4 (the ego's length) = 7 m; the follower at 14.01 m/s asks 0.5 s * 14.01 = 7.005
    assert not is_lane_change_safe(CFG, ego, (_other("f", 1, -11.0, 0.01),), 1)
    # 7.01 m at 0.01 m/s closing: TTC 701 s, and 7.01 >= 7.005
    assert is_lane_change_safe(CFG, ego, (_other("f", 1, -11.01, 0.01),), 1)
    # a follower as fast as the ego 9.5 m behind the front: 5.5 m (with its own 6 m length it would be 3.5 m)
    slow = EgoState("ego", Origin.MAINLINE, 0, 20.0, 8.0, 0.0, 4.0)
    assert is_lane_change_safe(CFG, slow, (_other("f", 1, -9.5),), 1)
    # closing at 2 m/s from 10 m: TTC 5 s, safe; from 7.5 m: 3.75 s, not
    assert is_lane_change_safe(CFG, slow, (_other("f", 1, -14.0, 2.0),), 1)
    assert not is_lane_change_safe(CFG, slow, (_other("f", 1, -11.5, 2.0),), 1)


def test_both_neighbours_must_pass_and_the_nearest_in_each_direction_is_the_one_tested():
    ego = EgoState("ego", Origin.MAINLINE, 0, 20.0, 10.0, 0.0, 4.0)
    far_leader, near_leader = _other("L2", 1, 40.0), _other("L1", 1, 12.0)
    near_follower, far_follower = _other("F1", 1, -10.0), _other("F2", 1, -40.0)
    assert neighbours((far_leader, near_follower, near_leader, far_follower), 1) == (near_leader, near_follower)
    assert neighbours((far_leader,), 0) == (None, None)
    assert is_lane_change_safe(CFG, ego, (far_leader, near_leader, near_follower, far_follower), 1)
    too_close = _other("F0", 1, -8.0)  # 4 m gap
    assert not is_lane_change_safe(CFG, ego, (far_leader, near_leader, too_close, far_follower), 1)
    assert not is_lane_change_safe(CFG, ego, (_other("L0", 1, 9.0), near_follower), 1)  # a 3 m leader gap


def test_time_to_collision_of_any_closing_speed():
    assert time_to_collision(1.9, 0.5) == pytest.approx(3.8)
    assert time_to_collision(1.9, 0.0) == float("inf") and time_to_collision(1.9, -2.0) == float("inf")


def test_a_committing_egos_standing_follower_needs_the_min_gap_exactly():
    ego = EgoState("ego", Origin.RAMP, LANE_RAMP, 85.0, 0.0, 0.0, 4.0)
    standing = (_other("f", 0, -9.0, 0.0),)  # 9 - 4 = 5 m behind, at 0 m/s: nothing to close
    assert is_lane_change_safe(CFG, ego, standing, 0, committing=True, pull_away=3.0)
    assert not is_lane_change_safe(CFG, ego, (_other("f", 0, -8.99, 0.0),), 0, committing=True, pull_away=3.0)


def test_fits_behind_at_exactly_min_gap():
    # a standing lane-0 vehicle at 77 m behind a 5 m ramp vehicle whose front may reach 87 m: 77 + 5 + 5 = 87
    assert fits_behind(CFG, 77.0, 0.0, 77.0, 5.0, 87.0) and not fits_behind(CFG, 77.01, 0.0, 77.01, 5.0, 87.0)


def test_the_leader_a_leading_ramp_ego_follows_is_ahead_of_both_and_never_the_competitor():
    # the competitor's state shared over V2V puts it 2.5 m ahead of the ego; its own radar track reads 3.0 m
    detections = (_other("comp", 0, 3.0), _other("next", 0, 20.0), _other("lane_1", 1, 6.0), _other("back", 0, -4.0))
    assert leader_ahead_of(detections, 0, 2.5, "comp").track_id == "next"
    assert leader_ahead_of(detections, 0, 25.0, "comp") is None
    # a competitor behind the ego: the first lane-0 vehicle ahead of the ego itself, half a metre ahead too
    assert leader_ahead_of(detections, 0, -4.0, "back").track_id == "comp"
    assert leader_ahead_of((_other("close", 0, 0.5), *detections), 0, -4.0, "back").track_id == "close"
    assert neighbours((_other("close", 1, 0.5), _other("far", 1, 9.0)), 1)[0].track_id == "close"
    # exactly beside (distance 0, the rear sensor's return: docs/scenario.md) counts as the leader
    beside = _other("beside", 1, 0.0)
    assert neighbours((beside, _other("behind", 1, -9.0)), 1) == (beside, _other("behind", 1, -9.0))
    assert leader_ahead_of((beside,), 1, -4.0, "other") == beside


def test_the_road_entry_must_be_an_acceptable_follower_behind_the_ego():
    # a vehicle entering at 20 m/s behind an ego at 10 m/s: gap >= max(5, 0.5 * 20) = 10 m and TTC >= 4 s: 40 m
    ego = EgoState("ego", Origin.MAINLINE, 0, -200.0, 10.0, 0.0, 4.0)
    assert is_clear_of_entry(CFG, ego, -244.0) and not is_clear_of_entry(CFG, ego, -243.9)
    # at 20 m/s there is no closing speed: the 10 m gap alone
    fast = EgoState("ego", Origin.MAINLINE, 0, -200.0, 20.0, 0.0, 4.0)
    assert is_clear_of_entry(CFG, fast, -214.0) and not is_clear_of_entry(CFG, fast, -213.9)


@pytest.mark.parametrize("lane, s, speed, standing", [
    (LANE_RAMP, 87.0, 0.0, True),      # halted at the zone-end stop: 89 m zone, 2 m margin
    (LANE_RAMP, 82.0, 0.09, True),     # the stop point minus min_gap (5 m), below the 0.1 m/s halting speed
    (LANE_RAMP, 81.99, 0.0, False),    # the next one of a queue: further back
    (LANE_RAMP, 87.0, 0.1, False),     # still rolling
    (LANE_RAMP, 89.0, 0.0, False),     # the zone's end reached: merged or beyond, not unmerged
    (0, 87.0, 0.0, False),             # lane 0 does not wait to merge
])
def test_a_vehicle_stands_at_the_zone_end_when_it_halts_within_min_gap_of_the_zone_end_stop(lane, s, speed, standing):
    geometry = Geometry()
    assert geometry.merge_zone_length - StrategyConfig().zone_end_margin == 87.0
    assert stands_at_zone_end(StrategyConfig(), lane, s, speed, geometry) is standing
