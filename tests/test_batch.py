"""The batched decide against one GameTheoryStrategy per CAV: the same decisions, bit for bit."""

from __future__ import annotations

import numpy as np
import pytest

from rampgame_run.direct import DirectAgents, run_direct
from rampgame_cav.strategy import GameTheoryStrategy, Geometry, Origin, StrategyConfig
from rampgame_cav.strategy import batch as batch_module
from rampgame_cav.strategy.batch import GameTheoryBatch, PerVehicleBatch
from rampgame_cav.strategy.rows import CavRows, RadarRows
from sumo_bridge.scenario_run import ScenarioRun
from sumo_bridge.metrics import MetricsCollector
from rampgame_fuel import FuelModel
from sumo_bridge.scenario import ScenarioConfig

CFG = StrategyConfig()  # k = 0.5, gamma = 2.5, t_g = 1 s, min gap 5 m, speed gain 0.5, v_d = 20, coast 25 steps
GEOMETRY = Geometry()   # zone 89 m, 2 lanes, 0.02 s


def _one_cav(lane: int, s: float, speed: float) -> CavRows:
    return CavRows(["cav"], np.array([Origin.MAINLINE]), np.array([lane]), np.array([s]), np.array([speed]),
                   np.array([0.0]), np.array([5.0]))


def _returns(*detections: tuple[str, int, float, float]) -> RadarRows:
    """One CAV's radar returns: (track id, lane, distance, range rate), 5 m long each."""
    return RadarRows(np.array([0]), np.array([len(detections)]), [d[0] for d in detections],
                     np.array([d[1] for d in detections]), np.array([d[2] for d in detections]),
                     np.array([d[3] for d in detections]), np.full(len(detections), 5.0))


def test_a_missed_leader_is_coasted_then_dropped_as_by_the_track_memory():
    # a CAV in lane 1 at s = 0, 15 m/s; leader "x" returned only at step 0: 24 m ahead, range rate -2 (13 m/s)
    batch, reference = GameTheoryBatch(CFG, GEOMETRY), PerVehicleBatch(GameTheoryStrategy, CFG, GEOMETRY)
    cav = _one_cav(1, 0.0, 15.0)
    decided = {}
    for step in range(28):
        radar = _returns(("x", 1, 24.0, -2.0)) if step == 0 else _returns()
        decided[step] = batch.decide(step, cav, radar, {})[0], reference.decide(step, cav, radar, {})[0]
    assert all(ours == theirs for ours, theirs in decided.values())
    # coasted k steps: distance 24 - 2 * k * 0.02, at 13 m/s; gap wanted max(5, 15 * 1) = 15;
    # Eq. 1: a = -0.5 * ((0 - (24 - 0.04 k) + 5 + 15) + 2.5 * (15 - 13)) = -0.5 - 0.02 k, below speed tracking 2.5
    assert decided[10][0].acceleration == pytest.approx(-0.7)
    assert decided[25][0].acceleration == pytest.approx(-1.0)
    # at age 26 > 25 the track is dropped: speed tracking alone, 0.5 * (20 - 15) = 2.5
    assert decided[26][0].acceleration == pytest.approx(2.5)
    assert len(batch.memory) == 0


def test_radar_blocks_anywhere_in_the_flat_arrays_give_the_same_decisions():
    # two CAVs in lane 1, "a" at s = 0 and "b" at s = 100, each 20 m behind its leader; the flat arrays hold
    # an entry of nobody's first and b's block before a's (as a fleet's share of the bridge's radar message)
    cavs = CavRows(["a", "b"], np.array([Origin.MAINLINE] * 2), np.array([1, 1]), np.array([0.0, 100.0]),
                   np.array([15.0, 18.0]), np.zeros(2), np.full(2, 5.0))
    in_order = RadarRows(np.array([0, 1]), np.array([1, 1]), ["la", "lb"], np.array([1, 1]), np.array([20.0, 20.0]),
                         np.array([-1.0, -3.0]), np.full(2, 5.0))
    scattered = RadarRows(np.array([2, 1]), np.array([1, 1]), ["other", "lb", "la"], np.array([0, 1, 1]),
                          np.array([50.0, 20.0, 20.0]), np.array([0.0, -3.0, -1.0]), np.full(3, 5.0))
    decided = [GameTheoryBatch(CFG, GEOMETRY).decide(0, cavs, radar, {}) for radar in (in_order, scattered)]
    assert decided[0] == decided[1]
    # Eq. 1 for "a": -0.5 * ((0 - 20 + 5 + 15) + 2.5 * (15 - 14)) = -1.25
    assert decided[1][0].acceleration == pytest.approx(-1.25)


def test_the_codes_of_vehicles_no_longer_tracked_are_dropped_and_the_decisions_stay_the_same(monkeypatch):
    # a CAV in lane 1 passed by a new leader every 5 steps ("t0", "t1", ...: ranks not in arrival order, "t10" <
    # "t2"), each returned for 3 steps then coasted and dropped after 25: 400 vehicles seen, a handful tracked
    monkeypatch.setattr(batch_module, "COMPACT_AT", 16)
    batch, reference = GameTheoryBatch(CFG, GEOMETRY), PerVehicleBatch(GameTheoryStrategy, CFG, GEOMETRY)
    cav = _one_cav(1, 0.0, 15.0)
    largest = 0
    for step in range(2000):
        k, age = divmod(step, 5)
        returns = [(f"t{k}", 1, 30.0 - age, -1.0), (f"t{k + 7}", 1, 60.0, 0.5)] if age < 3 else []
        radar = _returns(*returns)
        assert batch.decide(step, cav, radar, {}) == reference.decide(step, cav, radar, {}), step
        largest = max(largest, len(batch._ids))
    assert 2 <= len(batch.memory) <= 12  # the tracks within the coast window
    assert largest <= 32  # COMPACT_AT, or twice the codes kept at the last compaction


@pytest.mark.parametrize("penetration", [0.3, 1.0])
def test_a_congested_run_decides_the_same_batched_and_per_cav(penetration, tmp_path, monkeypatch):
    monkeypatch.setattr(batch_module, "COMPACT_AT", 32)  # codes renumbered many times in the run
    scenario = ScenarioConfig().replace("demand", flow_veh_per_h=3400.0, duration=60.0, penetration=penetration,
                                        seed=2)
    runs = {}
    for batched in (True, False):
        core = ScenarioRun(scenario, tmp_path / str(batched))
        agents = DirectAgents(core, batched=batched)
        commands = []
        step = agents.step

        def recording(data, step=step, commands=commands):
            out, declared = step(data)
            commands.append((data.step, [(c.vehicle_id, c.acceleration, c.target_lane, c.role, c.signal_lane)
                                         for c in out], declared))
            return out, declared

        agents.step = recording
        collector = MetricsCollector(scenario.bridge.step_length, core.frame.merge_zone_length)
        run_direct(core, agents, collector.observe_data)
        core.close()
        runs[batched] = (commands, collector.result(FuelModel.load()), vars(core.counters))
    (batched_commands, batched_metrics, batched_counters), (per_cav, metrics, counters) = runs[True], runs[False]
    assert sum(len(c[1]) for c in per_cav) > 20000  # CAV-steps compared
    assert sum(1 for c in per_cav for x in c[1] if x[3] != 0) > 100  # some of them in games
    first_difference = next((a[0] for a, b in zip(batched_commands, per_cav) if a != b), None)
    assert first_difference is None
    assert batched_metrics == metrics and batched_counters == counters
