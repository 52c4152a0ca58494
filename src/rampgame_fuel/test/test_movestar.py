"""MOVESTAR's fuel by its own example and by hand, for traces (run metrics) and for states (the eco term)."""

from __future__ import annotations

import numpy as np
import pytest

from rampgame_fuel import FUEL_PER_CO2, METERS_PER_MILE, MPS_TO_MPH, FuelModel
from rampgame_fuel.movestar import data_dir, movestar_acceleration

MOVES = FuelModel.load()

# MOVESTAR's shipped example (MOVESTAR_MATLAB_v1.1/test.csv, ziranw/MOVESTAR-Fuel-and-Emission-Model): a 30 s,
# 1 Hz speed trace in m/s, and what `MOVESTAR(1, "test.csv")` wrote for it (test.csv_ER.csv, test.csv_EF.csv,
# printed with %g: six significant digits).
MOVESTAR_EXAMPLE = np.array([31, 31.5, 31.8, 32, 32.1, 32.2, 32.3, 32.1, 31.9, 31.7, 31.5, 30, 28.5, 27, 28.3, 28.8,
                             29.3, 29.8, 30.3, 30.8, 31.3, 30.8, 31.1, 30.6, 30.2, 29.8, 29.4, 30, 30.2, 30.5])
MOVESTAR_CO2_G, MOVESTAR_FUEL_G, MOVESTAR_FUEL_G_PER_MILE, MOVESTAR_MILES = 181.041, 56.6988, 99.5283, 0.5696745


def per_second(mode: int) -> float:
    """Fuel (g) of one second in ``mode``."""
    return MOVES.co2_g_per_h[mode] / 3600 * FUEL_PER_CO2


def test_movestars_own_example_to_its_published_totals():
    assert MOVES.co2_grams(MOVESTAR_EXAMPLE) == pytest.approx(MOVESTAR_CO2_G, rel=1e-4)
    assert MOVES.fuel_grams(MOVESTAR_EXAMPLE) == pytest.approx(MOVESTAR_FUEL_G, rel=1e-4)
    assert MOVES.fuel_g_per_mile([MOVESTAR_EXAMPLE]) == pytest.approx(MOVESTAR_FUEL_G_PER_MILE, rel=1e-4)
    assert MOVESTAR_EXAMPLE.sum() / METERS_PER_MILE == pytest.approx(MOVESTAR_MILES, rel=1e-6)
    # seconds 12-14 (index 11-13) fall 1.5 m/s per second: 3.36 mph/s, braking by the instantaneous rule
    assert MOVES.operating_modes(MOVESTAR_EXAMPLE)[11:14].tolist() == [0, 0, 0]


def test_cruise_at_20_mps_is_mode_23_and_66_g_per_mile():
    # VSP = (0.156461*20 + 0.002002*400 + 0.000493*8000) / 1.4788 = 5.32 kW/t; 44.7 mph -> mode 23
    assert MOVES.vsp(np.array([20.0]), np.array([0.0]))[0] == pytest.approx(5.325, abs=0.01)
    speed = np.full(60, 20.0)
    assert set(MOVES.operating_modes(speed)) == {23}
    # 60 s in mode 23 over 60 * 20 m = 1200 m: 9442.477968 g CO2/h -> 0.8209 g fuel/s -> 49.25 g over 0.7456 mi
    assert MOVES.fuel_g_per_mile([speed]) == pytest.approx(60 * per_second(23) / (1200 / 1609.34))
    assert MOVES.fuel_g_per_mile([speed]) == pytest.approx(66.10, abs=0.01)  # the data README's sanity figure


def test_acceleration_is_the_central_difference_and_zero_at_both_ends():
    assert movestar_acceleration(np.array([10.0, 12.0, 16.0, 17.0])).tolist() == [0.0, 3.0, 2.5, 0.0]
    assert movestar_acceleration(np.array([5.0])).tolist() == [0.0]
    assert movestar_acceleration(np.array([5.0, 9.0])).tolist() == [0.0, 0.0]


def test_a_trace_that_starts_and_ends_accelerating_has_no_acceleration_at_its_ends():
    # +1 m/s^2 from 15 to 20 m/s. Ends: a = 0, VSP = (0.156461*15 + 0.002002*225 + 0.000493*3375) / 1.4788
    # = 3.017 kW/t at 33.6 mph -> 23; at 20 m/s 5.325 -> 23. Inside, a = 1: VSP += 1.4788*1*v / 1.4788 = v:
    # 16 m/s -> 19.4 (28), 17 -> 20.8 (28), 18 -> 22.3 (28), 19 -> 23.8 (28). np.gradient would give the ends
    # a = 1 too (15 m/s: 18.0, mode 28; 20 m/s: 25.3, mode 29).
    speed = np.array([15.0, 16.0, 17.0, 18.0, 19.0, 20.0])
    assert MOVES.operating_modes(speed).tolist() == [23, 28, 28, 28, 28, 23]


def test_braking_is_this_second_at_minus_two_mph_per_s_or_the_two_previous_below_minus_one():
    # 20 m/s, then -0.5 m/s^2 (-1.12 mph/s: below -1, above -2) for a few seconds. Accelerations by Spd2Acc:
    # [0, -0.5, -0.5, -0.5, -0.5, 0] (ends 0). Mode 0 needs the two *previous* seconds below -1 mph/s:
    # seconds 3, 4 and 5 (index 3, 4, 5), the last one although its own acceleration is 0 (MOVES' own
    # definition, three seconds in a row, would leave it out). Before: 20 m/s at a = 0 is 23; 19.5 m/s at
    # a = -0.5: VSP = (0.156461*19.5 + 0.002002*380.25 + 0.000493*7414.9 - 1.4788*0.5*19.5) / 1.4788 = -4.7 -> 21.
    speed = np.array([20.0, 19.5, 19.0, 18.5, 18.0, 17.5])
    assert MOVES.operating_modes(speed).tolist() == [23, 21, 21, 0, 0, 0]
    # one second below -1 mph/s is not enough, and neither is a single one before the current second
    speed = np.array([20.0, 20.0, 19.5, 19.0, 19.0, 19.0])  # a = [0, -0.25, -0.5, -0.25, 0, 0]
    assert 0 not in MOVES.operating_modes(speed).tolist()
    # at -2 mph/s or below a second is braking at once, above it not (second 2: no history yet)
    mph = MPS_TO_MPH
    for mphps, braking in ((-2.05, True), (-1.95, False)):
        speed = np.array([20.0, 20.0, 20.0 + 2 * mphps / mph])  # a = [0, mphps / mph, 0]
        assert (MOVES.operating_modes(speed)[1] == 0) == braking


def test_operating_mode_bins():
    assert MOVES.operating_modes(np.zeros(5)).tolist() == [1] * 5  # idle
    braking = np.array([20.0, 18.0, 16.0, 14.0])  # a = [0, -2, -2, 0] m/s^2: -4.5 mph/s inside
    assert MOVES.operating_modes(braking).tolist() == [23, 0, 0, 0]  # the last by the two seconds before it
    assert MOVES.operating_modes(np.full(3, 8.0)).tolist()[1] in (12, 13)   # 17.9 mph, VSP 1.5
    assert MOVES.operating_modes(np.full(3, 25.0)).tolist()[1] == 35        # 55.9 mph, VSP 8.9


def test_g_per_mile_of_several_traces_is_their_fuel_over_their_samples_distance():
    cruise, idle = np.full(10, 20.0), np.zeros(5)
    # 10 s in 23 + 5 s idle (1) over 200 m
    expected = (10 * per_second(23) + 5 * per_second(1)) / (200 / 1609.34)
    assert MOVES.fuel_g_per_mile([cruise, idle]) == pytest.approx(expected)
    assert np.isnan(MOVES.fuel_g_per_mile([idle]))
    assert np.isnan(MOVES.fuel_g_per_mile([]))


def test_a_state_takes_the_mode_of_its_speed_and_acceleration_without_braking_history():
    # 20 m/s: VSP 5.325 at a = 0 (mode 23); a = +1: VSP += 1.4788 * 1 * 20 / 1.4788 = 20 -> 25.3 (mode 29);
    # a = -0.5 (-1.1 mph/s): a trace would brake (mode 0) after two such seconds, a state never does;
    # a = -1 (-2.24 mph/s): braking at once (mode 0)
    rates = MOVES.fuel_rate(np.array([20.0, 20.0, 20.0, 20.0, 0.0]), np.array([0.0, 1.0, -0.5, -1.0, 0.0]))
    assert rates.tolist() == pytest.approx([per_second(23), per_second(29), per_second(21), per_second(0),
                                            per_second(1)])
    assert per_second(23) == pytest.approx(9442.477968 / 3600 * 12 / 44 * 13.78 / 12)  # 0.821 g/s


def test_a_trace_and_its_states_agree_away_from_braking():
    speed = np.linspace(5.0, 25.0, 21)  # +1 m/s^2 for 20 s
    grams = MOVES.fuel_grams(speed)
    states = MOVES.fuel_rate(speed, movestar_acceleration(speed)).sum()
    assert grams == pytest.approx(states)


def _middle_mode(speed: float, vsp: float) -> int:
    """The mode of the middle second of [v - a, v, v + a], a chosen so that VSP(v, a) = ``vsp``."""
    a = (vsp * MOVES.fixed_mass - MOVES.a * speed - MOVES.b * speed ** 2 - MOVES.c * speed ** 3) / (MOVES.mass * speed)
    return int(MOVES.operating_modes(np.array([speed - a, speed, speed + a]))[1])


@pytest.mark.parametrize("mph, edges, modes", [
    # below 25 mph: VSP < 0, 0-3, 3-6, 6-9, 9-12, >= 12
    (15.0, (0, 3, 6, 9, 12), (11, 12, 13, 14, 15, 16)),
    # 25-50 mph: < 0, 0-3, 3-6, 6-9, 9-12, 12-18, 18-24, 24-30, >= 30
    (35.0, (0, 3, 6, 9, 12, 18, 24, 30), (21, 22, 23, 24, 25, 27, 28, 29, 30)),
    # 50 mph and above: < 6, 6-12, 12-18, 18-24, 24-30, >= 30
    (55.0, (6, 12, 18, 24, 30), (33, 35, 37, 38, 39, 40)),
])
def test_each_vsp_edge_separates_its_two_bins(mph, edges, modes):
    # (a VSP exactly on an edge is not reachable through floating-point speeds: 0.001 kW/t either side)
    speed = mph / MPS_TO_MPH
    for edge, below, above in zip(edges, modes, modes[1:]):
        assert (_middle_mode(speed, edge - 0.001), _middle_mode(speed, edge + 0.001)) == (below, above)


@pytest.mark.parametrize("mph, mode", [(0.99, 1), (1.01, 12), (24.99, 12), (25.01, 22), (49.99, 24), (50.01, 35)])
def test_the_speed_edges_at_1_25_and_50_mph(mph, mode):
    # a cruise of 3 s at mph: VSP 1.8 kW/t at 25 mph (bins 12 / 22), 6.8 at 50 mph (24 / 35)
    speed = mph / MPS_TO_MPH
    assert int(MOVES.operating_modes(np.full(3, speed))[1]) == mode


def test_the_shipped_tables_are_movestars_car_and_truck():
    # MOVESTAR.m's road-load coefficients and EmsRateCal.m's CO2 rates (g/h), typed here from its MATLAB code
    car, truck = FuelModel.load(), FuelModel.load(31)
    assert (car.a, car.b, car.c, car.mass, car.fixed_mass) == (0.156461, 0.002002, 0.000493, 1.4788, 1.4788)
    assert (truck.a, truck.b, truck.c, truck.mass, truck.fixed_mass) == (0.22112, 0.002838, 0.000698, 1.86686,
                                                                         1.86686)
    assert sorted(car.co2_g_per_h) == sorted(truck.co2_g_per_h) == [0, 1, 11, 12, 13, 14, 15, 16, 21, 22, 23, 24,
                                                                    25, 27, 28, 29, 30, 33, 35, 37, 38, 39, 40]
    assert (car.co2_g_per_h[0], car.co2_g_per_h[23], car.co2_g_per_h[40]) == (3441.528367, 9442.477968, 44877.45478)
    assert (truck.co2_g_per_h[1], truck.co2_g_per_h[23], truck.co2_g_per_h[30]) == (4053.963236, 11624.58713,
                                                                                    57416.79174)
    assert FuelModel.load(folder=data_dir()) == car and (data_dir() / "road_load_coefficients.csv").is_file()
    assert MPS_TO_MPH == 2.23693629 and FUEL_PER_CO2 == pytest.approx(12 / 44 * 13.78 / 12)


def test_the_exact_edges_of_speed_and_braking():
    # MOVESTAR's c1 makes these floats land exactly on the edges: x mph is x / c1 m/s, exactly
    c1 = MPS_TO_MPH
    assert [int(MOVES.operating_modes(np.full(3, mph / c1))[1]) for mph in (1.0, 25.0, 50.0)] == [12, 22, 35]
    # below 1 mph idles; a state braking at exactly -2 mph/s is braking, a hair less is not
    assert int(MOVES.operating_modes(np.full(3, 0.999 / c1))[1]) == 1
    modes = [MOVES.fuel_rate(np.array([20.0]), np.array([a])) for a in (-2.0 / c1, -1.999 / c1)]
    assert modes[0][0] == pytest.approx(per_second(0)) and modes[1][0] != pytest.approx(per_second(0))
    # two seconds at exactly -1 mph/s before it do not make a second braking (the rule asks below -1)
    d = 1.0 / c1
    exactly = MOVES.operating_modes(np.array([2 * d, 2 * d, 0.0, 0.0, 0.0]))  # a = [0, -d, -d, 0, 0]
    steeper = MOVES.operating_modes(np.array([2.002 * d, 2.002 * d, 0.0, 0.0, 0.0]))
    assert (int(exactly[3]), int(steeper[3])) == (1, 0)


def test_the_shortest_traces():
    assert MOVES.co2_grams(np.array([])) == 0.0 and MOVES.fuel_grams([]) == 0.0
    assert MOVES.co2_grams(np.array([20.0])) == pytest.approx(9442.477968 / 3600)  # one second in mode 23
    # half a metre in all: still a fuel per mile
    assert MOVES.fuel_g_per_mile([[0.5]]) == pytest.approx(per_second(12) / (0.5 / METERS_PER_MILE))
