"""The first-in-first-out virtual-platooning strategy: its order by hand and on a hand-built merge."""

from __future__ import annotations

import pytest

from rampgame_cav.sandbox import Vehicle, World
from rampgame_cav.strategy import LANE_RAMP, Detection, EgoState, Geometry, Origin, Role, StrategyConfig
from rampgame_cav.strategy.fifo import FifoStrategy, arrival_key, virtual_leader
from rampgame_cav.strategy.registry import strategy_factory

ONE_LANE = Geometry(mainline_lanes=1)


def test_arrival_key_is_the_time_to_the_merge_point_then_the_distance_past_it():
    assert arrival_key(-100.0, 20.0, 1.0) == pytest.approx(5.0)
    assert arrival_key(-100.0, 0.0, 1.0) == pytest.approx(100.0)   # standing: the speed floor
    assert arrival_key(30.0, 2.0, 1.0) == pytest.approx(-30.0)     # in the zone: by position
    assert arrival_key(31.0, 20.0, 1.0) < arrival_key(30.0, 1.0, 1.0)


def test_the_virtual_leader_is_the_other_lane_vehicle_arriving_just_before():
    # ego: ramp at s = -80, 20 m/s -> 4.0 s to the merge point
    ego = EgoState("ramp.1", Origin.RAMP, LANE_RAMP, -80.0, 20.0, 0.0, 5.0)
    detections = (
        Detection("main.a", 0, 10.0, 0.0, 5.0),         # s = -70, 20 m/s: 3.5 s (before)
        Detection("main.b", 0, -10.0, 5.0, 5.0),        # s = -90, 25 m/s: 3.6 s (before, the latest such)
        Detection("main.c", 0, 20.0, -10.0, 5.0),       # s = -60, 10 m/s: 6.0 s (after)
        Detection("main.d", 1, 5.0, 0.0, 5.0),          # lane 1: not in the merge
        Detection("ramp.2", LANE_RAMP, 30.0, 0.0, 5.0),  # own lane: followed as the lane's leader instead
    )
    assert virtual_leader(ego, detections, Geometry(), 1.0).track_id == "main.b"
    # the mainline vehicle main.a sees the ego arrive after it: no virtual leader among these
    main_a = EgoState("main.a", Origin.MAINLINE, 0, -70.0, 20.0, 0.0, 5.0)
    assert virtual_leader(main_a, (Detection("ramp.1", LANE_RAMP, -10.0, 0.0, 5.0),), Geometry(), 1.0) is None


def test_six_cavs_merge_first_in_first_out_without_a_game():
    # arrival keys: ramp 5, 7, 9 s; mainline 6, 8, 10 s -> lane 0 ends r1 m1 r2 m2 r3 m3
    ramp = [Vehicle(f"ramp.{i}", Origin.RAMP, LANE_RAMP, s, 20.0, True) for i, s in enumerate((-100, -140, -180))]
    main = [Vehicle(f"main.{i}", Origin.MAINLINE, 0, s, 20.0, True) for i, s in enumerate((-120, -160, -200))]
    config = StrategyConfig()
    for v in ramp + main:
        v.strategy = FifoStrategy(config)
    world = World(ramp + main, config=config, geometry=ONE_LANE)
    min_gap = float("inf")
    roles = set()
    for _ in range(round(25.0 / 0.02)):
        world.advance()
        min_gap = min(min_gap, world.min_gap_same_lane())
        roles.update(v.role for v in world.vehicles)
    assert all(v.lane == 0 for v in world.vehicles)
    assert all(0.0 <= v.merged_at < ONE_LANE.merge_zone_length for v in ramp)
    order = [v.vehicle_id for v in sorted(world.vehicles, key=lambda v: -v.s)]
    assert order == ["ramp.0", "main.0", "ramp.1", "main.1", "ramp.2", "main.2"]
    assert min_gap >= config.lane_change_min_gap
    assert not world.games and Role.FOLLOWER in roles


def test_fifo_is_a_builtin_strategy():
    assert strategy_factory("fifo") is FifoStrategy


@pytest.mark.parametrize("strategy, first", [(FifoStrategy, "main.0"), (None, "ramp.0")])
def test_a_faster_mainline_cav_behind_goes_first_when_it_arrives_first(strategy, first):
    # ramp CAV 20 m ahead but slower: 60 / 12 = 5.0 s to the merge point; mainline CAV 80 / 20 = 4.0 s.
    # FIFO lets the mainline CAV in first; the paper's game (None: the world's default) lets the ramp CAV lead
    vehicles = [Vehicle("ramp.0", Origin.RAMP, LANE_RAMP, -60.0, 12.0, True),
                Vehicle("main.0", Origin.MAINLINE, 0, -80.0, 20.0, True)]
    config = StrategyConfig()
    for v in vehicles:
        v.strategy = strategy(config) if strategy else None
    world = World(vehicles, config=config, geometry=ONE_LANE)
    min_gap = float("inf")
    for _ in range(round(20.0 / 0.02)):
        world.advance()
        min_gap = min(min_gap, world.min_gap_same_lane())
    assert all(v.lane == 0 for v in world.vehicles)
    assert max(world.vehicles, key=lambda v: v.s).vehicle_id == first
    assert min_gap >= config.lane_change_min_gap


def test_with_a_free_left_lane_the_mainline_cav_avoids_the_conflict_instead():
    # the same pair on a two-lane mainline: module 2 moves the mainline CAV to lane 1, as in the game strategy
    vehicles = [Vehicle("ramp.0", Origin.RAMP, LANE_RAMP, -60.0, 12.0, True),
                Vehicle("main.0", Origin.MAINLINE, 0, -80.0, 20.0, True)]
    config = StrategyConfig()
    for v in vehicles:
        v.strategy = FifoStrategy(config)
    world = World(vehicles, config=config, geometry=Geometry())
    world.run(20.0)
    assert (world.by_id("main.0").lane, world.by_id("ramp.0").lane) == (1, 0)
