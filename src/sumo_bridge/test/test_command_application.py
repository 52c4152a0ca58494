"""How the bridge applies a step's commands in SUMO, checked against what SUMO then did: the clamped acceleration
held exactly for one step, the lane change started, and the counters of what SUMO did otherwise."""

from __future__ import annotations

import pytest

from rampgame_wire.records import Command
from sumo_bridge.scenario import ScenarioConfig
from sumo_bridge.scenario_run import ScenarioRun

DT = 0.02


@pytest.fixture
def core(tmp_path):
    """A run with three mainline CAVs in the network, none commanded yet."""
    scenario = ScenarioConfig().replace("demand", flow_veh_per_h=1400.0, duration=30.0, penetration=1.0, seed=3)
    run = ScenarioRun(scenario, tmp_path)
    while len([v for v in run.current.active_cavs if v.startswith("main")]) < 3:
        run.advance([])
    yield run
    run.close()


def _state(core: ScenarioRun, vehicle_id: str) -> tuple[float, int]:
    i = core.current.index[vehicle_id]
    return float(core.current.speed[i]), int(core.current.lane[i])


def _commands(core: ScenarioRun, acceleration: dict[str, float] | None = None) -> list[Command]:
    """A command for every active CAV: its acceleration in ``acceleration``, else 0, no lane change."""
    return [Command(core.current.step, v, (acceleration or {}).get(v, 0.0), None) for v in core.current.active_cavs]


def test_the_clamped_acceleration_is_held_for_exactly_one_step(core):
    a, b = [v for v in core.current.active_cavs if v.startswith("main")][:2]
    (speed_a, _), (speed_b, _) = _state(core, a), _state(core, b)
    core.advance(_commands(core, {a: -7.0, b: -1.0}))
    assert core.counters.clamped_commands == 1                   # -7 m/s^2 beyond decel 5
    assert _state(core, a)[0] == speed_a - 5.0 * DT and _state(core, b)[0] == speed_b - 1.0 * DT
    assert core.counters.controlled_steps == len(core.current.active_cavs)
    assert core.counters.speed_mismatches == 0 and core.counters.uncommanded_lane_changes == 0


def test_an_end_speed_sumo_did_not_apply_is_counted_once_per_vehicle_step(core):
    a = [v for v in core.current.active_cavs if v.startswith("main")][0]
    hold_speeds = core.sim.hold_speeds

    def otherwise(vehicle_ids, end_speeds):  # SUMO given a speed 0.5 m/s above the command for vehicle a
        hold_speeds(vehicle_ids, [s + 0.5 if v == a else s for v, s in zip(vehicle_ids, end_speeds)])

    core.sim.hold_speeds = otherwise
    for expected in (1, 2):
        core.advance(_commands(core))
        assert core.counters.speed_mismatches == expected


def test_a_lane_change_the_command_did_not_ask_for_is_counted_and_one_it_asked_for_is_not(core):
    a, b = [v for v in core.current.active_cavs if v.startswith("main") and _state(core, v)[1] == 0][:2]
    change_lane = core.sim.change_lane
    hold_speeds = core.sim.hold_speeds

    def and_b_moved(vehicle_ids, end_speeds):  # SUMO moving vehicle b left on its own
        hold_speeds(vehicle_ids, end_speeds)
        change_lane(b, 1)

    core.sim.hold_speeds = and_b_moved
    commands = [Command(c.step, c.vehicle_id, 0.0, 1 if c.vehicle_id == a else None)
                for c in _commands(core)]
    core.advance(commands)
    assert _state(core, a)[1] == 1 and _state(core, b)[1] == 1
    assert core.counters.uncommanded_lane_changes == 1 and core.counters.invalid_lane_changes == 0
