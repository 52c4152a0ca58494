"""No CAV stuck at the end of the merging zone: the traced case of docs/fidelity.md replayed in SUMO."""

from __future__ import annotations

import pytest

from rampgame_run.direct import DirectAgents, run_direct
from rampgame_run.run_config import RunConfig
from rampgame_cav.strategy import StrategyConfig, conflict
from rampgame_fuel import FuelModel
from sumo_bridge.scenario_run import ScenarioRun
from sumo_bridge import metrics
from sumo_bridge.metrics import MetricsCollector


def _longest_cav_wait(tmp_path, liveness: bool) -> float:
    # congested 30 %, seed 8, the first 175 s of its 30-minute demand: ramp.36, a CAV, reaches the end of the zone
    # at t = 131 s beside main.67, a human it yields to, while a slow stream of ramp humans that merged upstream of
    # it passes at 3-7 m/s, 14-17 m front to front (docs/algorithm.md #21)
    scenario = RunConfig.cell(3400.0, 0.3, 8, tmp_path).scenario.replace("bridge", end_time=175.0)
    core = ScenarioRun(scenario, tmp_path / ("on" if liveness else "off"))
    collector = MetricsCollector(scenario.bridge.step_length, core.frame.merge_zone_length)
    try:
        run_direct(core, DirectAgents(core, "game_theory", StrategyConfig(zone_end_liveness=liveness)),
                   collector.observe_data)
    finally:
        core.close()
    assert core.counters.collisions == 0 and core.counters.uncommanded_lane_changes == 0
    return collector.result(FuelModel.load())["safety"]["cav_max_zone_end_wait_s"]


@pytest.mark.slow
def test_the_traced_cav_no_longer_stands_at_the_end_of_the_zone(tmp_path):
    assert _longest_cav_wait(tmp_path, liveness=False) > 40.0  # the traced case: it stood there 53.1 s
    assert _longest_cav_wait(tmp_path, liveness=True) < 10.0


def test_the_moves_takeover_and_the_bridges_zone_end_wait_share_one_reach():
    assert conflict.ZONE_END_REACH == metrics.ZONE_END_REACH
