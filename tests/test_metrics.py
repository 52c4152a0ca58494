"""MOVES fuel by hand, and the run metrics against SUMO's own tripinfo."""

from __future__ import annotations

import numpy as np
import pytest

from sumo_bridge.metrics import MetricsCollector, tripinfo_summary
from sumo_bridge.moves import FUEL_PER_CO2, METERS_PER_MILE, MovesModel
from rampgame_bringup.report import mean_ci
from sumo_bridge.core import BridgeCore
from sumo_bridge.scenario import ScenarioConfig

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


def test_collector_and_tripinfo_agree_within_one_percent(tmp_path):
    scenario = ScenarioConfig().replace("demand", flow_veh_per_h=3400.0, duration=120.0, penetration=0.0, seed=6)
    core = BridgeCore(scenario, tmp_path)
    collector = MetricsCollector(0.02, core.frame.merge_zone_length)
    while not core.finished:
        d = core.current
        collector.observe_data(d)
        core.advance([])
    core.close()
    ours = collector.result(MOVES)
    sumo = tripinfo_summary(core.tripinfo_file, lambda v: 1 if core.is_ramp_vehicle(v) else 0)
    for cls in ("ramp", "mainline"):
        assert ours[cls]["vehicles"] == sumo[cls].vehicles > 0
        assert ours[cls]["avg_speed_mps"] == pytest.approx(sumo[cls].avg_speed_mps, rel=0.01)
        # both fuel models agree on the order of magnitude (they are different models)
        assert 0.5 < ours[cls]["fuel_g_per_mile"] / sumo[cls].hbefa_fuel_g_per_mile < 2.0
    assert ours["merge"]["merged"] == ours["ramp"]["vehicles"]


def test_zone_end_waits_of_any_vehicle_and_of_cavs():
    # a human stands at the end of a 200 m zone for steps 0..100 (2 s), a CAV beside it for steps 10..60 (1 s)
    collector = MetricsCollector(0.02, 200.0)
    for step in range(120):
        human_speed = 0.0 if step <= 100 else 2.0
        cav_speed = 0.0 if 10 <= step <= 60 else 2.0
        collector.observe(step, ["ramp.1", "ramp.2"], [1, 1], [-1, -1], [199.0, 190.0], [human_speed, cav_speed],
                          [False, True])
    safety = collector.result(MOVES)["safety"]
    assert safety["max_zone_end_wait_s"] == pytest.approx(2.0)
    assert safety["cav_max_zone_end_wait_s"] == pytest.approx(1.0)


def test_confidence_interval():
    mean, half = mean_ci([10.0, 12.0, 14.0])
    # mean 12, s = 2, t(0.975, 2) = 4.303: 4.303 * 2 / sqrt(3) = 4.969
    assert mean == 12.0 and half == pytest.approx(4.969, abs=1e-3)
    assert mean_ci([5.0]) == (5.0, 0.0)
