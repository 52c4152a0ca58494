"""The run metrics against SUMO's own tripinfo and by hand."""

from __future__ import annotations

import json

import numpy as np
import pytest

from rampgame_experiments.cells import mean_ci
from rampgame_run.direct import run_direct_mode
from rampgame_run.run_config import RunConfig
from rampgame_fuel import FuelModel
from sumo_bridge.scenario_run import ScenarioRun
from sumo_bridge.metrics import TRAJECTORIES_FILE, MetricsCollector, tripinfo_summary
from sumo_bridge.scenario import ScenarioConfig

MOVES = FuelModel.load()

# MOVESTAR's passenger-car CO2 rates (g/h) by operating mode, as typed in its EmsRateCal.m (MATLAB v1.1),
# and its conversions (MOVESTAR.m, OMCal.m): the reference computation below shares no code or file with ours.
MOVESTAR_CO2 = {0: 3441.528367, 1: 3183.808967, 11: 5006.471316, 12: 6913.024272, 13: 9607.541328,
                14: 12139.69865, 15: 14476.27012, 16: 17484.4787, 21: 6811.019384, 22: 7752.855264,
                23: 9442.477968, 24: 12114.08537, 25: 16166.31971, 27: 21311.88536, 28: 28726.78763,
                29: 39355.87194, 30: 49422.53131, 33: 9703.662276, 35: 15559.99645, 37: 20269.49602,
                38: 26430.27248, 39: 35204.59958, 40: 44877.45478}


def movestar_fuel(speed: list[float]) -> float:
    """Fuel (g) of a 1 Hz trace, second by second as MOVESTAR's MATLAB code does (Spd2Acc, OMCal, EmsRateCal)."""
    c1, n = 2.23693629, len(speed)
    acc = [0.0] + [(speed[i + 1] - speed[i - 1]) / 2 for i in range(1, n - 1)] + [0.0] if n > 1 else [0.0]
    co2 = 0.0
    for i, v in enumerate(speed):
        a = acc[i]
        vsp = (0.156461 * v + 0.002002 * v ** 2 + 0.000493 * v ** 3 + 1.4788 * a * v) / 1.4788
        if a * c1 <= -2 or (i >= 2 and acc[i - 2] * c1 < -1 and acc[i - 1] * c1 < -1):
            mode = 0
        elif v * c1 < 1:
            mode = 1
        elif v * c1 < 25:
            mode = 11 + sum(vsp >= edge for edge in (0, 3, 6, 9, 12))
        elif v * c1 < 50:
            mode = (21, 22, 23, 24, 25, 27, 28, 29, 30)[sum(vsp >= edge for edge in (0, 3, 6, 9, 12, 18, 24, 30))]
        else:
            mode = (33, 35, 37, 38, 39, 40)[sum(vsp >= edge for edge in (6, 12, 18, 24, 30))]
        co2 += MOVESTAR_CO2[mode] / 3600
    return co2 * 12 / 44 * 13.78 / 12


def test_collector_and_tripinfo_agree_within_one_percent(tmp_path):
    scenario = ScenarioConfig().replace("demand", flow_veh_per_h=3400.0, duration=120.0, penetration=0.0, seed=6)
    core = ScenarioRun(scenario, tmp_path)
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


def test_a_runs_g_per_mile_is_movestars_own_from_its_trajectories(tmp_path):
    # the case: 2400 veh/h, 100 % CAVs, seed 1, 120 s of demand, direct mode
    metrics = run_direct_mode(RunConfig.cell(2400.0, 1.0, 1, tmp_path, duration=120.0, mode="direct"))
    npz = np.load(tmp_path / TRAJECTORIES_FILE)
    for origin, name in ((0, "mainline"), (1, "ramp")):
        traces = [npz["speed"][npz["vehicle"] == k].tolist() for k in np.flatnonzero(npz["origin"] == origin)]
        fuel, miles = sum(movestar_fuel(t) for t in traces), sum(sum(t) for t in traces) / 1609.34
        assert metrics[name]["fuel_g_per_mile"] == pytest.approx(fuel / miles, rel=0.005)
        assert metrics[name]["vehicles"] == len(traces) > 10
    assert json.loads((tmp_path / "metrics.json").read_text())["ramp"]["fuel_g_per_mile"] == \
        metrics["ramp"]["fuel_g_per_mile"]
    # the entry wait: each vehicle's insertion delay (SUMO's tripinfo) counted in its class's time
    sumo = tripinfo_summary(tmp_path / "sumo" / "tripinfo.xml", lambda v: 1 if v.startswith("ramp") else 0)
    for name in ("mainline", "ramp"):
        m = metrics[name]
        hours = m["vht_hours"] + sumo[name].depart_delay_total_s / 3600.0
        assert m["avg_speed_with_entry_wait_mps"] == pytest.approx(m["vmt_miles"] * 1609.34 / (hours * 3600.0))
        assert m["avg_speed_with_entry_wait_mps"] <= m["avg_speed_mps"]
    # and the run names the code that made it
    assert set(metrics["code"]) == {"commit", "dirty"}


def test_confidence_interval():
    mean, half = mean_ci([10.0, 12.0, 14.0])
    # mean 12, s = 2, t(0.975, 2) = 4.303: 4.303 * 2 / sqrt(3) = 4.969
    assert mean == 12.0 and half == pytest.approx(4.969, abs=1e-3)
    assert mean_ci([5.0]) == (5.0, 0.0)
