"""The run metrics against SUMO's own tripinfo and by hand."""

from __future__ import annotations

import pytest

from rampgame_bringup.report import mean_ci
from rampgame_moves import MovesModel
from sumo_bridge.core import BridgeCore
from sumo_bridge.metrics import MetricsCollector, tripinfo_summary
from sumo_bridge.scenario import ScenarioConfig

MOVES = MovesModel.load()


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
