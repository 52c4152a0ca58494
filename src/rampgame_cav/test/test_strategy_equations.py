"""The paper's equations against values computed by hand (each test shows its arithmetic)."""

from __future__ import annotations

import math

import pytest

from rampgame_cav.strategy import StrategyConfig
from rampgame_cav.strategy.conflict import is_potential_conflict, safe_distance
from rampgame_cav.strategy.consensus import (clamp_acceleration, consensus_acceleration,
                                             speed_tracking_acceleration, stop_before_acceleration)
from rampgame_cav.strategy.costs import cost_mainline, cost_ramp, mobility, predicted, risk_1, risk_d2e, ttc_predict
from rampgame_cav.strategy.game import cost_table, solve_cooperative, solve_non_cooperative
from rampgame_cav.strategy.game_theory import Competitor, GameTheoryStrategy
from rampgame_cav.strategy.lanes import can_fall_in_behind, can_stop_behind, is_lane_change_safe
from rampgame_cav.strategy.model import Detection, EgoState
from rampgame_wire.enums import LANE_RAMP, Origin, Role

CFG = StrategyConfig()  # k = 0.5, gamma = 2.5, t_g = 1 s, min gap 5 m, t_h = 3 s, horizon 1 s


# -- Eq. 1, consensus car following --------------------------------------------------------
def test_eq1_at_the_desired_gap_and_speed_is_zero():
    # gap wanted = v (t_g + tau) = 20 * 1 = 20 m bumper to bumper; ego at -25 behind a 5 m leader at 0
    # spacing error = -25 - 0 + 5 + 20 = 0; speed error 0 -> a = 0
    assert consensus_acceleration(CFG, -25.0, 20.0, 0.0, 20.0, 5.0) == pytest.approx(0.0)


def test_eq1_too_far_and_slower_accelerates():
    # ego at -40, 20 m/s; leader at 0, 22 m/s, 5 m: error = -40 + 5 + 20 = -15, gamma*(20-22) = -5
    # a = -0.5 * (-15 - 5) = 10
    assert consensus_acceleration(CFG, -40.0, 20.0, 0.0, 22.0, 5.0) == pytest.approx(10.0)


def test_eq1_closing_in_brakes():
    # ego at -30, 20 m/s; leader at 0, 18 m/s: error = -30 + 5 + 20 = -5, gamma*2 = 5 -> a = -0.5 * 0 = 0
    assert consensus_acceleration(CFG, -30.0, 20.0, 0.0, 18.0, 5.0) == pytest.approx(0.0)
    # 10 m closer: error = 5 -> a = -0.5 * (5 + 5) = -5
    assert consensus_acceleration(CFG, -20.0, 20.0, 0.0, 18.0, 5.0) == pytest.approx(-5.0)


def test_eq1_delay_widens_the_gap_by_v_tau():
    # tau = 0.1 s: gap wanted = 20 * 1.1 = 22 m; ego at -27 with a 5 m leader: error = -27 + 5 + 22 = 0
    assert consensus_acceleration(CFG, -27.0, 20.0, 0.0, 20.0, 5.0, delay=0.1) == pytest.approx(0.0)


def test_eq1_low_speed_minimum_gap_is_5_m():
    # at 2 m/s, v * t_g = 2 m < 5 m: gap wanted 5 m; ego at -10 behind a 5 m leader: error = -10 + 5 + 5 = 0
    assert consensus_acceleration(CFG, -10.0, 2.0, 0.0, 2.0, 5.0) == pytest.approx(0.0)


def test_speed_tracking_and_clamp():
    assert speed_tracking_acceleration(CFG, 16.0) == pytest.approx(0.5 * 4.0)
    assert clamp_acceleration(CFG, 10.0) == 3.0
    assert clamp_acceleration(CFG, -10.0) == -5.0
    assert clamp_acceleration(CFG, -1.5) == -1.5


def test_stop_before_the_end_of_the_zone():
    # 15 m/s, 42 m to the end, margin 2 m: needs 225 / 80 = 2.81 m/s^2 < 3 -> no constraint yet
    assert stop_before_acceleration(CFG, 15.0, 42.0) == math.inf
    # 37.5 m + 2 m: 225 / 75 = 3.0 -> brake at -3
    assert stop_before_acceleration(CFG, 15.0, 39.5) == pytest.approx(-3.0)
    assert stop_before_acceleration(CFG, 15.0, 1.0) == CFG.accel_min
    # 0.5 m of room left: 1 m/s needs 1 / 1 = 1 m/s^2 < 3 -> still no constraint; 2 m/s needs 4 -> brake at -4
    assert stop_before_acceleration(CFG, 1.0, 2.5) == math.inf
    assert stop_before_acceleration(CFG, 2.0, 2.5) == pytest.approx(-4.0)
    # at the stop point itself (no room): the full braking, whatever the speed
    assert stop_before_acceleration(CFG, 0.5, 2.0) == CFG.accel_min


# -- Eq. 2, conflict prediction ---------------------------------------------------------
def test_eq2_literal_one_step_front_to_front():
    literal = CFG.replace(conflict_horizon=0.02, safe_distance=10.0, safe_distance_time_gap=0.0,
                          conflict_include_lengths=False)
    # other 12 m ahead, both 20 m/s: v_i dt + D = 0.4 + 10 <= 0.4 + 12 -> no conflict
    assert not is_potential_conflict(literal, 20.0, 5.0, 12.0, 20.0, 5.0)
    # other 9 m ahead: 10.4 > 9.4 and 0.4 - 10 < 9.4 -> conflict
    assert is_potential_conflict(literal, 20.0, 5.0, 9.0, 20.0, 5.0)
    # other 11 m behind: 0.4 - 10 = -9.6 >= 0.4 - 11 = -10.6 -> no conflict
    assert not is_potential_conflict(literal, 20.0, 5.0, -11.0, 20.0, 5.0)


def test_eq2_horizon_sees_a_closing_vehicle_early():
    # default D_safe = 5 + 1 s * 15 m/s = 20 m, plus the other's length (5 m) ahead
    assert safe_distance(CFG, 15.0) == pytest.approx(20.0)
    # ramp ego 15 m/s; mainline vehicle 40 m behind at 30 m/s; band behind = -(20 + 5) = -25 m
    # now: -40 (clear); after 2 s: -40 + 15 * 2 = -10 (inside) -> conflict
    assert is_potential_conflict(CFG, 15.0, 5.0, -40.0, 30.0, 5.0)
    # the literal one-step horizon misses it: -40 + 15 * 0.02 = -39.7 is still clear
    assert not is_potential_conflict(CFG.replace(conflict_horizon=0.02), 15.0, 5.0, -40.0, 30.0, 5.0)


def test_eq2_passing_through_the_band_is_a_conflict():
    # other 30 m behind going 30 m/s faster: after 2 s it is 30 m ahead; the band was crossed
    assert is_potential_conflict(CFG.replace(safe_distance_time_gap=0.0), 15.0, 5.0, -30.0, 45.0, 5.0)


# -- Eq. 3-4, safety risk -----------------------------------------------------------------
def test_eq3_ttc():
    assert ttc_predict(10.0, 20.0, 15.0) == pytest.approx(2.0)
    assert ttc_predict(10.0, 15.0, 20.0) == math.inf
    assert ttc_predict(10.0, 15.0, 15.0) == math.inf


def test_prediction_is_constant_acceleration_and_stops_at_zero():
    assert predicted(0.0, 10.0, 2.0, 1.0) == pytest.approx((11.0, 12.0))
    # 2 m/s braking at -5 stops after 0.4 s, 0.4 m further
    assert predicted(0.0, 2.0, -5.0, 1.0) == pytest.approx((0.4, 0.0))
    # braking that does not stop within the horizon: 1.5 m/s at -1 for 1 s ends at 0.5 m/s, 1.0 m further
    assert predicted(0.0, 1.5, -1.0, 1.0) == pytest.approx((1.0, 0.5))
    # a 3 s horizon: 5 m/s at -2 stops after 2.5 s, 25 / 4 = 6.25 m further (not 6 m at -1 m/s)
    assert predicted(0.0, 5.0, -2.0, 3.0) == pytest.approx((6.25, 0.0))


def test_eq4_faster_follower_branch():
    # predicted preceding at 15 (5 m long), 15 m/s; follower at -10, 20 m/s
    # gap' = 15 - 5 - (-10) = 20 m; TTC = 20 / 5 = 4 s; headway = 20 / 20 = 1 s
    # risk = (1 - tanh(4/3) + 1 - tanh(1/3)) / 2
    expected = (1 - math.tanh(4 / 3) + 1 - math.tanh(1 / 3)) / 2
    assert risk_1(CFG, 15.0, 15.0, 5.0, -10.0, 20.0) == pytest.approx(expected)
    assert expected == pytest.approx(0.4042, abs=1e-4)  # (0.1299 + 0.6785) / 2


def test_eq4_slower_follower_branch():
    # predicted preceding at 20, 20 m/s; follower at -15, 15 m/s; gap' = 20 - 5 + 15 = 30
    # headway = 30 / 15 = 2 s; risk = 1 - (1 + tanh(2/3)) / 2
    expected = 1 - (1 + math.tanh(2 / 3)) / 2
    assert risk_1(CFG, 20.0, 20.0, 5.0, -15.0, 15.0) == pytest.approx(expected)
    assert expected == pytest.approx(0.2086, abs=1e-4)


def test_eq4_accelerations_enter_the_prediction():
    # preceding 0, 15 m/s, +2 for 1 s -> s' = 16, v' = 17; follower -30, 20 m/s, -4 -> s' = -12, v' = 16
    # gap' = 16 - 5 + 12 = 23; follower slower after the horizon -> headway branch, h = 23 / 16
    expected = (1 - math.tanh((23 / 16) / 3)) / 2
    preceding, follower = predicted(0.0, 15.0, 2.0, 1.0), predicted(-30.0, 20.0, -4.0, 1.0)
    assert preceding == pytest.approx((16.0, 17.0)) and follower == pytest.approx((-12.0, 16.0))
    assert risk_1(CFG, *preceding, 5.0, *follower) == pytest.approx(expected)


# -- Eq. 5, distance to the end of the merging zone --------------------------------------------
def test_eq5_distance_to_the_end():
    # 30 m before the end at 15 m/s: h = 2 s -> (1 - tanh(2/3)) / 2
    assert risk_d2e(CFG, 59.0, 15.0, 89.0) == pytest.approx((1 - math.tanh(2 / 3)) / 2)


def test_eq5_at_and_near_the_end():
    assert risk_d2e(CFG, 89.0, 15.0, 89.0) == pytest.approx(0.5)
    assert risk_d2e(CFG, 95.0, 15.0, 89.0) == pytest.approx(0.5)
    # 1.5 m before the end at 15 m/s: h = 0.1 s -> (1 - tanh(0.1/3)) / 2 = 0.48334
    assert risk_d2e(CFG, 87.5, 15.0, 89.0) == pytest.approx(0.48334, abs=1e-5)
    # standing still 10 m before the end: v_ramp is held at the 1 m/s floor, h = 10 s
    assert risk_d2e(CFG, 79.0, 0.0, 89.0) == pytest.approx((1 - math.tanh(10 / 3)) / 2)


# -- Eq. 6-8, mobility and the two cost functions ----------------------------------------------
def test_eq6_mobility():
    # 20 -> 18 m/s (-2 m/s^2 for 1 s): dv / v = -0.1 -> (1 - tanh(-0.1)) / 2 = 0.549834
    assert mobility(CFG, 20.0, 18.0) == pytest.approx(0.549834, abs=1e-6)
    assert mobility(CFG, 20.0, 20.0) == pytest.approx(0.5)
    # accelerating costs less than decelerating
    assert mobility(CFG, 20.0, 22.0) < 0.5


def test_eq6_mobility_at_standstill_uses_the_speed_floor():
    # v = 0 -> 1 m/s: dv = 1 over v_floor = 1 -> (1 - tanh(1)) / 2
    assert mobility(CFG, 0.0, 1.0) == pytest.approx((1 - math.tanh(1.0)) / 2)


def test_eq7_and_eq8_compose_the_terms():
    assert cost_mainline(0.3, 0.55) == pytest.approx(0.85)
    assert cost_ramp(0.3, 0.1, 0.55) == pytest.approx((0.3 + 0.1) / 2 + 0.55)


# -- Tables 1-2, Eq. 9-10 -------------------------------------------------------------------
def test_tables_have_infinite_diagonal():
    table = cost_table(0.4, 0.7, 0.6, 0.5)
    assert table[Role.LEADER, Role.LEADER] == math.inf
    assert table[Role.FOLLOWER, Role.FOLLOWER] == math.inf
    assert table[Role.LEADER, Role.FOLLOWER] == pytest.approx(0.9)   # 0.4 + 0.5
    assert table[Role.FOLLOWER, Role.LEADER] == pytest.approx(1.3)   # 0.7 + 0.6
    table_1 = cost_table(0.4, 0.7)
    assert table_1[Role.LEADER, Role.FOLLOWER] == 0.4 and table_1[Role.FOLLOWER, Role.LEADER] == 0.7


def test_eq9_minimum_own_cost():
    assert solve_non_cooperative(0.4, 0.7) == Role.LEADER
    assert solve_non_cooperative(0.9, 0.7) == Role.FOLLOWER
    assert solve_non_cooperative(0.7, 0.7) == Role.FOLLOWER


def test_eq10_minimum_summed_cost_overrides_own_preference():
    # the ego prefers to lead (0.4 < 0.5), but the pair is better off with it following:
    # lead: 0.4 + 0.9 = 1.3, follow: 0.5 + 0.3 = 0.8
    assert solve_cooperative("a", "b", 0.0, -5.0, 0.4, 0.5, 0.3, 0.9) == Role.FOLLOWER
    # the competitor sees the same numbers from its side and leads
    assert solve_cooperative("b", "a", -5.0, 0.0, 0.3, 0.9, 0.4, 0.5) == Role.LEADER


def test_eq10_ties_go_downstream_then_by_id():
    assert solve_cooperative("a", "b", 10.0, 0.0, 0.5, 0.5, 0.5, 0.5) == Role.LEADER
    assert solve_cooperative("b", "a", 0.0, 10.0, 0.5, 0.5, 0.5, 0.5) == Role.FOLLOWER
    assert solve_cooperative("a", "b", 0.0, 0.0, 0.5, 0.5, 0.5, 0.5) == Role.LEADER
    assert solve_cooperative("b", "a", 0.0, 0.0, 0.5, 0.5, 0.5, 0.5) == Role.FOLLOWER


def test_a_follower_that_can_brake_comfortably_behind_the_ego():
    cfg = StrategyConfig()  # min gap 5 m, comfortable deceleration 3 m/s^2
    # 10 m/s behind a standing ego: 5 + 100 / 6 = 21.67 m
    assert can_stop_behind(cfg, 21.7, 10.0, 0.0) and not can_stop_behind(cfg, 21.6, 10.0, 0.0)
    # 10 m/s behind an ego at 8 m/s: 5 + (100 - 64) / 6 = 11 m; a slower follower needs only the min gap
    assert can_stop_behind(cfg, 11.0, 10.0, 8.0) and not can_stop_behind(cfg, 10.9, 10.0, 8.0)
    assert can_stop_behind(cfg, 5.0, 3.0, 8.0) and not can_stop_behind(cfg, 4.9, 3.0, 8.0)


def test_a_follower_that_can_fall_in_behind_an_ego_pulling_away():
    cfg = StrategyConfig()  # min gap 5 m, comfortable deceleration 3 m/s^2
    # 5 m/s behind a standing ego that pulls away at 3 m/s^2: the closing speed 5 m/s falls at 3 + 3 = 6 m/s^2,
    # closing 25 / 12 = 2.083 m: 7.083 m; behind an ego that stays put (pull-away <= 0: held at 0) 25 / 6: 9.167 m
    assert can_fall_in_behind(cfg, 7.09, 5.0, 0.0, 3.0) and not can_fall_in_behind(cfg, 7.08, 5.0, 0.0, 3.0)
    assert can_fall_in_behind(cfg, 9.17, 5.0, 0.0, -1.0) and not can_fall_in_behind(cfg, 9.16, 5.0, 0.0, -1.0)
    assert can_stop_behind(cfg, 9.17, 5.0, 0.0) and not can_stop_behind(cfg, 9.16, 5.0, 0.0)  # the same, standing
    # 10 m/s behind an ego at 4 m/s pulling away at 1 m/s^2: 5 + 36 / 8 = 9.5 m (standing still: 5 + 84 / 6 = 19)
    assert can_fall_in_behind(cfg, 9.5, 10.0, 4.0, 1.0) and not can_fall_in_behind(cfg, 9.49, 10.0, 4.0, 1.0)
    # a follower no faster than the ego needs the min gap only
    assert can_fall_in_behind(cfg, 5.0, 8.0, 8.0, 0.0) and not can_fall_in_behind(cfg, 4.99, 3.0, 8.0, 0.0)


def test_a_committing_ramp_vehicle_asks_the_follower_to_brake_not_for_a_ttc():
    cfg = StrategyConfig()
    ego = EgoState("ramp.1", Origin.RAMP, LANE_RAMP, 85.0, 0.0, 0.0, 5.0)
    follower = Detection("main.1", 0, -30.0, 10.0, 5.0)  # 25 m bumper gap, closing at 10 m/s: TTC 2.5 s < 4 s
    assert not is_lane_change_safe(cfg, ego, (follower,), 0)
    assert is_lane_change_safe(cfg, ego, (follower,), 0, committing=True)  # 25 >= 21.67
    closer = Detection("main.1", 0, -26.0, 10.0, 5.0)  # 21 m < 21.67
    assert not is_lane_change_safe(cfg, ego, (closer,), 0, committing=True)
    # pulling away at 3 m/s^2 once in the lane: 5 + 100 / 12 = 13.33 m
    assert is_lane_change_safe(cfg, ego, (closer,), 0, committing=True, pull_away=3.0)
    closest = Detection("main.1", 0, -18.3, 10.0, 5.0)  # 13.3 m < 13.33
    assert not is_lane_change_safe(cfg, ego, (closest,), 0, committing=True, pull_away=3.0)
    assert not is_lane_change_safe(cfg, ego, (closest,), 0, pull_away=3.0)  # not committing: TTC 1.3 s < 4 s


def test_d2e_mode_current_puts_the_present_distance_to_the_end_in_both_actions():
    # a ramp ego at s = 20 m, 15 m/s, the zone ending at 89 m, a lane-0 competitor 10 m ahead at 14 m/s; over 1 s
    # leading (+1 m/s^2) predicts s = 35.5 m at 16 m/s, following (-2 m/s^2) s = 34 m at 13 m/s. Eq. 5 with
    # t_h = 3 s: now (1 - tanh(69 / 15 / 3)) / 2, predicted (1 - tanh(53.5 / 16 / 3)) / 2 and
    # (1 - tanh(55 / 13 / 3)) / 2; Eq. 8 halves risk_d2e, so each cost moves by half the difference.
    ego = EgoState("ego", Origin.RAMP, LANE_RAMP, 20.0, 15.0, 0.0, 5.0)
    other = Competitor("other", 0, 30.0, 14.0, 0.0, 5.0)

    def costs(mode: str) -> tuple[float, float]:
        cfg = StrategyConfig(d2e_mode=mode, cost_horizon=1.0, headway_threshold=3.0)
        return GameTheoryStrategy(cfg)._action_costs(ego, other, 1.0, -2.0, 0.5, -1.0, 89.0)

    now = (1 - math.tanh(69 / 15 / 3)) / 2
    lead, follow = (1 - math.tanh(53.5 / 16 / 3)) / 2, (1 - math.tanh(55 / 13 / 3)) / 2
    predicted_costs, current_costs = costs("predicted"), costs("current")
    assert current_costs[0] - predicted_costs[0] == pytest.approx((now - lead) / 2)
    assert current_costs[1] - predicted_costs[1] == pytest.approx((now - follow) / 2)
