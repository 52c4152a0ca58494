"""MOVES operating modes and fuel by hand, for traces (run metrics) and for states (the eco term)."""

from __future__ import annotations

import numpy as np
import pytest

from rampgame_moves import FUEL_PER_CO2, METERS_PER_MILE, MovesModel

MOVES = MovesModel.load()


def test_cruise_at_20_mps_is_mode_23_and_66_g_per_mile():
    # VSP = (0.156461*20 + 0.002002*400 + 0.000493*8000) / 1.4788 = 5.32 kW/t; 44.7 mph -> mode 23
    assert MOVES.vsp(np.array([20.0]), np.array([0.0]))[0] == pytest.approx(5.325, abs=0.01)
    speed = np.full(60, 20.0)
    assert set(MOVES.operating_modes(speed)) == {23}
    grams_per_mile = MOVES.fuel_grams(speed) / (20.0 * 60 / METERS_PER_MILE)
    expected = MOVES.co2_g_per_h[23] / 3600 * FUEL_PER_CO2 * 60 / (1200 / METERS_PER_MILE)
    assert grams_per_mile == pytest.approx(expected)
    assert grams_per_mile == pytest.approx(66.1, abs=0.2)  # the data README's sanity figure


def test_operating_mode_bins():
    # idle, braking, low-speed and high-speed bins
    assert MOVES.operating_modes(np.zeros(5)).tolist() == [1] * 5
    braking = np.array([20.0, 18.0, 16.0, 14.0])  # -2 m/s^2 = -4.5 mph/s
    assert MOVES.operating_modes(braking).tolist() == [0, 0, 0, 0]
    assert MOVES.operating_modes(np.full(3, 8.0)).tolist()[1] in (12, 13)   # 17.9 mph, VSP 1.5
    assert MOVES.operating_modes(np.full(3, 25.0)).tolist()[1] == 35        # 55.9 mph, VSP 8.9


def test_a_state_takes_the_mode_of_its_speed_and_acceleration_without_braking_history():
    # 20 m/s: VSP 5.325 at a = 0 (mode 23); a = +1: VSP += 1.4788 * 1 * 20 / 1.4788 = 20 -> 25.3 (mode 29);
    # a = -0.5 (-1.1 mph/s): a trace would brake (mode 0) after three such seconds, a state never does;
    # a = -1 (-2.24 mph/s): braking at once (mode 0)
    rates = MOVES.fuel_rate(np.array([20.0, 20.0, 20.0, 20.0, 0.0]), np.array([0.0, 1.0, -0.5, -1.0, 0.0]))
    per_s = {m: MOVES.co2_g_per_h[m] / 3600 * FUEL_PER_CO2 for m in (23, 29, 21, 0, 1)}
    assert rates.tolist() == pytest.approx([per_s[23], per_s[29], per_s[21], per_s[0], per_s[1]])
    assert per_s[23] == pytest.approx(9442.477968 / 3600 * 12 / 44 * 13.78 / 12)  # 0.821 g/s


def test_a_trace_and_its_states_agree_away_from_braking():
    speed = np.linspace(5.0, 25.0, 21)  # +1 m/s^2 for 20 s
    grams = MOVES.fuel_grams(speed)
    states = MOVES.fuel_rate(speed, np.gradient(speed)).sum()
    assert grams == pytest.approx(states)
