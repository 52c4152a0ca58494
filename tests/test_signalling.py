"""A merging CAV's signal reaches SUMO's drivers, and SUMO never moves a commanded CAV by itself."""

from __future__ import annotations

from rampgame_bringup.direct import DirectAgents, run_direct
from sumo_bridge.core import BridgeCore, RunCounters
from sumo_bridge.scenario import ScenarioConfig

CONGESTED = ScenarioConfig().replace("demand", flow_veh_per_h=3400.0, duration=150.0, penetration=0.7,
                                     seed=1).replace("bridge", end_time=150.0)


def _counters(scenario: ScenarioConfig, out) -> RunCounters:
    core = BridgeCore(scenario, out)
    try:
        run_direct(core, DirectAgents(core))
    finally:
        core.close()
    return core.counters


def test_cavs_signal_their_merges_and_sumo_never_moves_them(tmp_path):
    c = _counters(CONGESTED, tmp_path)
    assert c.controlled_steps > 10_000
    assert c.signalled_steps > 100  # congested: ramp CAVs wait for room in the acceleration lane
    assert c.uncommanded_lane_changes == 0
    assert c.speed_mismatches == 0  # every commanded end speed is the one SUMO applied
    assert c.collisions == 0 and c.teleports == 0


def test_with_the_switch_off_no_cav_is_ever_shown_to_sumo(tmp_path):
    c = _counters(CONGESTED.replace("bridge", humans_yield_to_cavs=False), tmp_path)
    assert c.signalled_steps == 0 and c.uncommanded_lane_changes == 0 and c.speed_mismatches == 0
