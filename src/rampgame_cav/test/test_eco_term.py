"""The eco term of Eq. 7-8 (the paper's future work) against values computed by hand from the MOVES tables."""

from __future__ import annotations

import math

import pytest

from rampgame_cav.strategy import StrategyConfig
from rampgame_cav.strategy.costs import eco, passenger_car, predicted_fuel
from rampgame_cav.strategy.model import EgoState
from rampgame_cav.strategy.game_theory import Competitor, GameTheoryStrategy
from rampgame_fuel import FUEL_PER_CO2
from rampgame_wire.enums import LANE_RAMP, Origin

MOVES = passenger_car()


def _grams_per_s(mode: int) -> float:
    return MOVES.co2_g_per_h[mode] / 3600.0 * FUEL_PER_CO2


def test_holding_20_mps_for_one_second_burns_mode_23_for_one_second():
    # VSP 5.33 kW/t at 44.7 mph: mode 23, 9442.48 g CO2/h -> 0.8210 g of gasoline in 1 s
    assert predicted_fuel(MOVES, 20.0, 0.0, 1.0) == pytest.approx(_grams_per_s(23))
    assert _grams_per_s(23) == pytest.approx(9442.477968 / 3600 * (12 / 44) / (12 / 13.78))


def test_accelerating_at_20_mps_is_mode_29_all_the_way():
    # a = +1: VSP = 5.33 + M a v / f = 25.3 at 20 m/s, 26.9 at 21 m/s (M = f = 1.4788), below 50 mph: mode 29
    assert predicted_fuel(MOVES, 20.0, 1.0, 1.0) == pytest.approx(_grams_per_s(29))


def test_braking_to_a_stop_is_mode_0_then_idle():
    # 2 m/s at -5 m/s^2 stops after 0.4 s; samples at 0, 0.25 (0.75 m/s, braking: mode 0), 0.5, 0.75, 1 s (idle,
    # mode 1): trapezoid 0.25 * (r0 / 2 + r0 + r1 + r1 + r1 / 2)
    expected = 0.25 * (1.5 * _grams_per_s(0) + 2.5 * _grams_per_s(1))
    assert predicted_fuel(MOVES, 2.0, -5.0, 1.0) == pytest.approx(expected)


def test_a_car_stopping_exactly_at_a_sample_idles_there():
    # 2 m/s at -2 m/s^2: 2, 1.5, 1, 0.5 m/s braking (mode 0), then 0 m/s at 1 s, stopped: idle (mode 1), not braking
    expected = 0.25 * (3.5 * _grams_per_s(0) + 0.5 * _grams_per_s(1))
    assert predicted_fuel(MOVES, 2.0, -2.0, 1.0) == pytest.approx(expected, rel=1e-12)


def test_eco_is_one_half_for_steady_driving_and_grows_with_fuel():
    assert eco(0.82, 0.82) == pytest.approx(0.5)
    assert eco(2 * 0.82, 0.82) == pytest.approx((1 + math.tanh(1.0)) / 2)  # 0.8808
    assert 0.0 < eco(0.0, 0.82) < 0.5 < eco(5.0, 0.82) < 1.0


@pytest.mark.parametrize("lane", [LANE_RAMP, 0])
def test_the_weighted_eco_term_adds_to_each_action_cost(lane):
    # a ramp (Eq. 8) or mainline (Eq. 7) ego at 15 m/s, a competitor 10 m ahead in the other lane at 14 m/s;
    # over the 1 s horizon (the fuel of each action by hand, M = f = 1.4788 t, MOVES' A, B, C):
    # steady: VSP = (0.156461 * 15 + 0.002002 * 15^2 + 0.000493 * 15^3) / 1.4788 = 3.017 kW/t at 33.6 mph: mode 23
    # lead, +1 m/s^2: VSP = 3.017 + 15 = 18.0 at 15 m/s ... 19.4 at 16 m/s, 25-50 mph: mode 28 all the way
    # follow, -2 m/s^2 (-4.5 mph/s, braking): mode 0 all the way
    ego = EgoState("ego", Origin.RAMP if lane == LANE_RAMP else Origin.MAINLINE, lane, 20.0, 15.0, 0.0, 5.0)
    other = Competitor("other", 0 if lane == LANE_RAMP else LANE_RAMP, 30.0, 14.0, 0.0, 5.0)
    a_lead, a_follow, c_lead, c_follow = 1.0, -2.0, 0.5, -1.0
    paper = GameTheoryStrategy(StrategyConfig())._action_costs(ego, other, a_lead, a_follow, c_lead, c_follow, 300.0)
    w = 0.4
    with_eco = GameTheoryStrategy(StrategyConfig(eco_weight=w))._action_costs(ego, other, a_lead, a_follow, c_lead,
                                                                              c_follow, 300.0)
    steady, lead, follow = _grams_per_s(23), _grams_per_s(28), _grams_per_s(0)
    eco_lead = (1 + math.tanh(lead / steady - 1)) / 2
    eco_follow = (1 + math.tanh(follow / steady - 1)) / 2
    assert with_eco[0] == pytest.approx(paper[0] + w * eco_lead)
    assert with_eco[1] == pytest.approx(paper[1] + w * eco_follow)
    assert eco_lead > 0.5 > eco_follow  # accelerating burns more than steady driving, braking less


def test_eco_weight_must_not_be_negative():
    with pytest.raises(ValueError, match="eco_weight"):
        StrategyConfig(eco_weight=-0.1)
