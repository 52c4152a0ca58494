"""Scenario-level behaviour of the strategy in a kinematic world (no SUMO)."""

from __future__ import annotations

import math

from rampgame_cav.sandbox import Vehicle, World
from rampgame_cav.strategy import (LANE_RAMP, Detection, EgoState, GameTheoryStrategy, GameType, Geometry,
                                   Observation, Origin, Role, StrategyConfig, V2VKind, V2VMessage)
from rampgame_cav.strategy.game import solve_non_cooperative
from rampgame_cav.strategy.lanes import is_clear_of_entry

ONE_LANE = Geometry(mainline_lanes=1)


def _pair_roles_by_step(world: World, a: str, b: str, game_type: GameType) -> dict[int, tuple[Role, Role]]:
    roles: dict[int, dict[str, Role]] = {}
    for step, ego, record in world.games:
        if record.game_type == game_type and {ego, record.competitor} == {a, b}:
            roles.setdefault(step, {})[ego] = record.role
    return {step: (r[a], r[b]) for step, r in roles.items() if len(r) == 2}


def test_two_cavs_arriving_together_agree_and_merge_safely():
    world = World([Vehicle("ramp.1", Origin.RAMP, LANE_RAMP, -100.0, 18.0, True),
                   Vehicle("main.1", Origin.MAINLINE, 0, -103.0, 18.0, True)], geometry=ONE_LANE)
    min_gap = math.inf
    gap_at_merge = None
    for _ in range(round(12.0 / 0.02)):
        was_unmerged = world.by_id("ramp.1").lane == LANE_RAMP
        world.advance()
        ramp, main = world.by_id("ramp.1"), world.by_id("main.1")
        if ramp.lane == 0:
            min_gap = min(min_gap, world.min_gap_same_lane())
            if was_unmerged:
                gap_at_merge = abs(ramp.s - main.s) - 5.0
    roles = _pair_roles_by_step(world, "ramp.1", "main.1", GameType.COOPERATIVE)
    assert len(roles) > 100, "the CAVs never played a cooperative game"
    assert all({r, m} == {Role.LEADER, Role.FOLLOWER} for r, m in roles.values())
    ramp = world.by_id("ramp.1")
    assert ramp.lane == 0 and 0.0 <= ramp.merged_at < world.geometry.merge_zone_length
    assert gap_at_merge is not None and gap_at_merge >= StrategyConfig().lane_change_min_gap
    assert min_gap > 5.0


def test_ramp_cav_plays_table_1_against_a_legacy_vehicle():
    # a faster legacy vehicle 10 m ahead of the ramp CAV, assumed to keep its speed whatever the CAV
    # does ("constant_speed"): leading would need an overtaking (negative predicted gap, cost 1.29);
    # following costs 0.81 -> the CAV yields
    world = World([Vehicle("ramp.1", Origin.RAMP, LANE_RAMP, -80.0, 18.0, True),
                   Vehicle("main.1", Origin.MAINLINE, 0, -70.0, 20.0, False)], geometry=ONE_LANE,
                  config=StrategyConfig(legacy_competitor_model="constant_speed"))
    world.run(0.5)
    records = [g for _, ego, g in world.games if ego == "ramp.1"]
    assert records and all(g.game_type == GameType.NON_COOPERATIVE for g in records)
    for g in records:
        assert g.role == solve_non_cooperative(g.ego_cost_lead, g.ego_cost_follow)
        assert math.isnan(g.competitor_cost_lead)
    assert records[0].role == Role.FOLLOWER
    assert world.by_id("ramp.1").acceleration < 0  # yields


def test_ramp_cav_leads_a_legacy_vehicle_it_is_well_ahead_of():
    world = World([Vehicle("ramp.1", Origin.RAMP, LANE_RAMP, -60.0, 20.0, True),
                   Vehicle("main.1", Origin.MAINLINE, 0, -78.0, 18.0, False)], geometry=ONE_LANE)
    world.run(0.2)
    records = [g for _, ego, g in world.games if ego == "ramp.1"]
    assert records and records[0].role == Role.LEADER
    assert records[0].ego_cost_lead < records[0].ego_cost_follow


def test_a_ramp_cav_leading_a_competitor_follows_the_lane_0_vehicle_ahead_of_it():
    # ego in the acceleration lane at s = 20, 10 m/s; main.1 8 m behind at 10 m/s, main.2 6 m ahead at 6 m/s
    ego = EgoState("ramp.1", Origin.RAMP, LANE_RAMP, 20.0, 10.0, 0.0, 5.0)
    behind = Detection("main.1", 0, -8.0, 0.0, 5.0)
    ahead = Detection("main.2", 0, 6.0, -4.0, 5.0)
    games = {g.competitor: g for g in GameTheoryStrategy().decide(
        Observation(0, ego, (behind, ahead), geometry=ONE_LANE)).games}
    # leading main.1 puts the ego behind main.2: Eq. 1 with desired gap max(5, 10 * 1) = 10 m,
    # a = -0.5 * ((20 - 26 + 5 + 10) + 2.5 * (10 - 6)) = -9.5 -> clamped to -5
    assert games["main.1"].acceleration_lead == -5.0
    # leading main.2 leaves no lane-0 vehicle ahead: the free-road 0.5 * (20 - 10) = 5 -> clamped to 3
    assert games["main.2"].acceleration_lead == 3.0
    alone = GameTheoryStrategy().decide(Observation(0, ego, (behind,), geometry=ONE_LANE))
    assert [g.acceleration_lead for g in alone.games] == [3.0]


def test_the_leader_acceleration_is_the_command_of_a_ramp_cav_that_leads():
    # main.1 12 m behind is the only conflict; main.2, 30 m ahead at 6 m/s, is what the ego follows as leader:
    # a = -0.5 * ((20 - 50 + 5 + 10) + 2.5 * (10 - 6)) = 2.5, below the free-road 3 (clamped from 5)
    ego = EgoState("ramp.1", Origin.RAMP, LANE_RAMP, 20.0, 10.0, 0.0, 5.0)
    seen = (Detection("main.1", 0, -12.0, 0.0, 5.0), Detection("main.2", 0, 30.0, -4.0, 5.0))
    decision = GameTheoryStrategy().decide(Observation(0, ego, seen, geometry=ONE_LANE))
    assert [(g.competitor, g.role) for g in decision.games] == [("main.1", Role.LEADER)]
    assert decision.acceleration == 2.5


def test_mainline_cav_with_a_free_left_lane_changes_lanes_instead_of_playing():
    strategy = GameTheoryStrategy()
    ego = EgoState("main.1", Origin.MAINLINE, 0, -60.0, 20.0, 0.0, 5.0)
    ramp_vehicle = Detection("ramp.1", LANE_RAMP, 3.0, -2.0, 5.0)
    confirm = StrategyConfig().lane_change_confirm_steps
    decisions = [strategy.decide(Observation(k, ego, (ramp_vehicle,))) for k in range(confirm)]
    # it plays while the free gap is being confirmed, then changes lanes instead of playing
    assert all(d.target_lane is None and d.games for d in decisions[:-1])
    assert decisions[-1].target_lane == 1
    assert decisions[-1].games == ()


def test_one_radar_frame_missing_a_neighbour_does_not_trigger_a_lane_change():
    strategy = GameTheoryStrategy()
    ego = EgoState("main.1", Origin.MAINLINE, 0, -60.0, 20.0, 0.0, 5.0)
    ramp_vehicle = Detection("ramp.1", LANE_RAMP, 3.0, -2.0, 5.0)
    beside = Detection("main.2", 1, 1.0, 0.0, 5.0)
    # the first frame misses the car beside (never seen before, so no track to coast): a lane change
    # decided on that frame alone would hit it
    frames = [(ramp_vehicle,)] + [(ramp_vehicle, beside)] * 6
    assert all(strategy.decide(Observation(k, ego, f)).target_lane is None for k, f in enumerate(frames))
    hasty = GameTheoryStrategy(StrategyConfig(lane_change_confirm_steps=1))
    assert hasty.decide(Observation(0, ego, frames[0])).target_lane == 1


def test_no_lane_change_while_the_road_entry_is_close_behind():
    # the FIFO grid's one collision, replayed: 4.5 m into the network the ego's left-lane gap has tested
    # safe for four frames when SUMO inserts a car beside it, and the radar misses that car in the fifth
    ramp_vehicle = Detection("ramp.1", LANE_RAMP, 27.0, 0.0, 5.0)
    geometry = Geometry(mainline_entry_s=-280.0)

    def first_change(geometry: Geometry) -> int:
        strategy = GameTheoryStrategy()
        for k in range(40):
            ego = EgoState("main.1", Origin.MAINLINE, 0, -270.5 + 0.4 * k, 20.0, 0.0, 5.0)
            if strategy.decide(Observation(k, ego, (ramp_vehicle,), geometry=geometry)).target_lane == 1:
                return k
        return -1

    confirm = StrategyConfig().lane_change_confirm_steps
    assert first_change(Geometry()) == confirm - 1  # an open road: the fifth frame completes the test
    # a car entering at 20 m/s needs max(5, 0.5 * 20) = 10 m behind the ego's rear: s >= -280 + 5 + 10
    # = -265, first reached at k = 14 (-264.9); the five-frame test starts there
    assert first_change(geometry) == 14 + confirm - 1


def test_a_slow_ego_needs_room_for_a_car_entering_at_the_desired_speed():
    cfg = StrategyConfig()  # desired 20 m/s; 0.5 s gap, 4 s TTC
    # at 10 m/s a car entering at 20 closes at 10 m/s: the 4 s TTC asks 40 m behind the rear
    slow = [EgoState("main.1", Origin.MAINLINE, 0, s, 10.0, 0.0, 5.0) for s in (-235.1, -234.9)]
    assert [is_clear_of_entry(cfg, ego, -280.0) for ego in slow] == [False, True]
    assert is_clear_of_entry(cfg, slow[0], -math.inf)


def test_mainline_cav_with_a_busy_left_lane_plays_instead():
    strategy = GameTheoryStrategy()
    ego = EgoState("main.1", Origin.MAINLINE, 0, -60.0, 20.0, 0.0, 5.0)
    seen = (Detection("ramp.1", LANE_RAMP, 3.0, -2.0, 5.0), Detection("main.2", 1, -4.0, 0.0, 5.0))
    decision = strategy.decide(Observation(0, ego, seen))
    assert decision.target_lane is None
    assert [g.competitor for g in decision.games] == ["ramp.1"]


def test_ramp_cav_without_a_gap_stops_before_the_end_of_the_zone():
    # a dense legacy stream beside the acceleration lane (still there after 20 s) never leaves an acceptable gap
    stream = [Vehicle(f"main.{i}", Origin.MAINLINE, 0, -200.0 + 9.0 * i, 8.0, False) for i in range(50)]
    world = World([Vehicle("ramp.1", Origin.RAMP, LANE_RAMP, 10.0, 12.0, True), *stream], geometry=ONE_LANE)
    world.run(20.0)
    ramp = world.by_id("ramp.1")
    assert ramp.lane == LANE_RAMP
    assert ramp.s <= world.geometry.merge_zone_length
    assert ramp.speed < 0.5


def test_platoon_of_ten_is_stable_and_string_stable():
    # a legacy leader dips from 20 to 15 m/s and back; nine CAVs follow in lane 1 (no games)
    def leader_speed(t: float) -> float:
        return 15.0 if 2.0 <= t < 6.0 else 20.0

    cfg = StrategyConfig()
    spacing = 5.0 + 20.0 * cfg.time_gap
    vehicles = [Vehicle("lead", Origin.MAINLINE, 1, 0.0, 20.0, False, speed_profile=leader_speed)]
    vehicles += [Vehicle(f"cav.{i}", Origin.MAINLINE, 1, -i * spacing, 20.0, True) for i in range(1, 10)]
    world = World(vehicles, config=cfg)
    peak = {v.vehicle_id: 0.0 for v in vehicles}
    min_gap = math.inf
    for _ in range(round(40.0 / 0.02)):
        world.advance()
        for v in world.vehicles:
            peak[v.vehicle_id] = max(peak[v.vehicle_id], abs(v.speed - 20.0))
        min_gap = min(min_gap, world.min_gap_same_lane())
    deviations = [peak[f"cav.{i}"] for i in range(1, 10)]
    # string stability: the disturbance does not grow along the platoon
    assert all(later <= earlier + 1e-6 for earlier, later in zip(deviations, deviations[1:])), deviations
    assert deviations[-1] < deviations[0]
    # stability: everybody back at the desired speed and gap, nobody closer than the minimum gap
    assert all(abs(v.speed - 20.0) < 0.05 for v in world.vehicles)
    assert min_gap > cfg.min_gap


def test_a_legacy_competitor_is_assumed_to_take_the_complementary_role_by_default():
    # Table 1: in the cell where the ego leads, the competitor follows. By default a legacy competitor
    # is predicted there with Eq. 1 behind the ego (here 10 m ahead, 2 m/s faster: Eq. 1 asks it for
    # -0.5 (35 + 2.5 * 2) = -20, clamped to -5 m/s^2), so leading costs the ego less than following.
    ego = EgoState("ramp.1", Origin.RAMP, LANE_RAMP, -80.0, 18.0, 0.0, 5.0)
    legacy = Detection("main.1", 0, 10.0, 2.0, 5.0)
    paper = GameTheoryStrategy().decide(Observation(0, ego, (legacy,), geometry=ONE_LANE)).games[0]
    constant = GameTheoryStrategy(StrategyConfig(legacy_competitor_model="constant_speed")).decide(
        Observation(0, ego, (legacy,), geometry=ONE_LANE)).games[0]
    assert paper.ego_cost_follow == constant.ego_cost_follow  # the competitor's lead is constant speed in both
    assert paper.ego_cost_lead < constant.ego_cost_lead
    assert paper.role == Role.LEADER and constant.role == Role.FOLLOWER


def test_a_ramp_cav_signals_its_merge_until_it_makes_it():
    strategy = GameTheoryStrategy()
    follower = Detection("main.1", 0, -6.0, 0.0, 5.0)  # 1 m bumper gap behind: no room yet
    waiting = strategy.decide(Observation(0, EgoState("ramp.1", Origin.RAMP, LANE_RAMP, 40.0, 10.0, 0.0, 5.0),
                                          (follower,)))
    assert waiting.target_lane is None and waiting.signal_lane == 0
    upstream = GameTheoryStrategy().decide(Observation(0, EgoState("ramp.1", Origin.RAMP, LANE_RAMP, -40.0, 10.0,
                                                                   0.0, 5.0)))
    assert upstream.signal_lane is None  # on the ramp itself there is no lane to change into yet
    free = GameTheoryStrategy()
    decisions = [free.decide(Observation(k, EgoState("ramp.1", Origin.RAMP, LANE_RAMP, 40.0, 10.0, 0.0, 5.0)))
                 for k in range(StrategyConfig().lane_change_confirm_steps)]
    assert decisions[-1].target_lane == 0 and decisions[-1].signal_lane is None
    assert all(d.signal_lane == 0 for d in decisions[:-1])


def test_a_ramp_cav_does_not_ask_the_vehicle_it_yields_to_to_make_room():
    # ego at s = 75 m, 8 m/s; main.1's front 3 m behind its front at 10 m/s: it cannot get min_gap ahead of main.1
    # before the end of the zone (#19: 72 + 10 + 5 + 5 > 87), so it follows main.1. The bridge would show its
    # signal to the nearest lane-0 vehicle behind its front, main.1 itself: with zone_end_liveness it does not
    # (docs/algorithm.md #21), without it it does, and both brake (the traced stand-off of docs/fidelity.md)
    ego = EgoState("ramp.1", Origin.RAMP, LANE_RAMP, 75.0, 8.0, 0.0, 5.0)
    behind = (Detection("main.1", 0, -3.0, 2.0, 5.0),)
    for liveness, signal in ((True, None), (False, 0)):
        decision = GameTheoryStrategy(StrategyConfig(zone_end_liveness=liveness)).decide(
            Observation(0, ego, behind))
        assert decision.games[0].role == Role.FOLLOWER and decision.signal_lane == signal
    # yielding to a vehicle ahead of its front leaves the signal on: it addresses the one behind
    ahead = (Detection("main.2", 0, 1.0, 0.0, 5.0),)
    decision = GameTheoryStrategy().decide(Observation(0, ego, ahead))
    assert decision.games[0].role == Role.FOLLOWER and decision.signal_lane == 0


def test_a_stand_off_at_the_end_of_the_zone_resolves_with_the_mainline_vehicle_first():
    # a ramp vehicle stopped at the end of the zone (front at 87 m, 2 m before the end) and a vehicle stopped
    # 3 m behind its rear in lane 0: the ramp vehicle can no longer get min_gap ahead of it before the end,
    # so leading is unreachable for it, following it unreachable for the other: the lane-0 vehicle goes first
    from rampgame_cav.strategy.game import UNREACHABLE_COST

    ramp = EgoState("ramp.1", Origin.RAMP, LANE_RAMP, 87.0, 0.0, 0.0, 5.0)
    main = EgoState("ramp.2", Origin.RAMP, 0, 79.0, 0.0, 0.0, 5.0)
    ramp_game = GameTheoryStrategy().decide(Observation(0, ramp, (Detection("ramp.2", 0, -8.0, 0.0, 5.0),))).games
    ramp_track = (Detection("ramp.1", LANE_RAMP, 8.0, 0.0, 5.0),)
    main_game = GameTheoryStrategy().decide(Observation(0, main, ramp_track)).games
    assert ramp_game[0].ego_cost_lead == UNREACHABLE_COST and ramp_game[0].role == Role.FOLLOWER
    assert main_game[0].ego_cost_follow == UNREACHABLE_COST and main_game[0].role == Role.LEADER
    # 20 m further back the order is still open: both actions have ordinary costs
    early = GameTheoryStrategy().decide(Observation(0, EgoState("ramp.1", Origin.RAMP, LANE_RAMP, 67.0, 0.0, 0.0, 5.0),
                                                    (Detection("ramp.2", 0, -8.0, 0.0, 5.0),))).games
    assert early[0].ego_cost_lead < UNREACHABLE_COST


def test_a_follower_closing_in_slowly_on_its_place_behind_a_stopped_ramp_vehicle_may_still_follow():
    # the ramp vehicle stopped at its last position (front 87 m), a lane-0 vehicle 5.3 m behind its rear at
    # 1.33 m/s. Eq. 1 behind it: -0.5 * ((76.7 - 87 + 5 + 5) + 2.5 * 1.33) = -1.5125 m/s^2, so in the 1 s horizon
    # it stops 1.33^2 / (2 * 1.5125) = 0.585 m on, at 77.285 + 5 + 5 = 87.285 > 87: past the bound. Braking at
    # the comfortable 3 m/s^2 stops it at 76.7 + 1.33^2 / 6 = 76.995, and 76.995 + 10 <= 87: it fits, the
    # order is reachable (the traced stand-off of the degraded campaign: the follower was told to lead)
    from rampgame_cav.strategy.game import UNREACHABLE_COST

    ramp = EgoState("ramp.1", Origin.RAMP, LANE_RAMP, 87.0, 0.0, 0.0, 5.0)
    main = EgoState("ramp.2", Origin.RAMP, 0, 76.7, 1.33, 0.0, 5.0)
    ramp_game = GameTheoryStrategy().decide(Observation(0, ramp, (Detection("ramp.2", 0, -10.3, 1.33, 5.0),))).games
    main_game = GameTheoryStrategy().decide(Observation(0, main, (Detection("ramp.1", LANE_RAMP, 10.3, -1.33, 5.0),)))
    assert ramp_game[0].ego_cost_lead < UNREACHABLE_COST
    assert main_game.games[0].ego_cost_follow < UNREACHABLE_COST
    # 0.3 m further on it no longer fits (76.995 + 0.3 + 10 > 87): unreachable from both sides
    closer = EgoState("ramp.2", Origin.RAMP, 0, 77.0, 1.33, 0.0, 5.0)
    late = GameTheoryStrategy().decide(Observation(0, closer, (Detection("ramp.1", LANE_RAMP, 10.0, -1.33, 5.0),)))
    assert late.games[0].ego_cost_follow == UNREACHABLE_COST


def test_a_cav_competitor_is_judged_by_the_state_it_shared_not_by_the_noisier_radar():
    # the follower of the test above, a CAV 5.3 m behind the stopped ramp CAV's rear at 1.33 m/s, which it
    # tells over V2V; the radar return puts it 0.3 m closer (noise), where it would not fit. The game uses the
    # shared state brought to now: fresh, 76.7 fits (76.7 + 1.33^2 / 6 + 10 = 86.995 <= 87); sent 5 steps
    # (0.1 s) ago from 76.6 it has moved on to 76.733, and 76.733 + 0.295 + 10 = 87.028 > 87 does not
    from rampgame_cav.strategy.game import UNREACHABLE_COST

    ramp = EgoState("ramp.1", Origin.RAMP, LANE_RAMP, 87.0, 0.0, 0.0, 5.0)
    noisy = (Detection("ramp.2", 0, -10.0, 1.33, 5.0),)

    def shared(sent_step: int, s: float) -> V2VMessage:
        return V2VMessage(V2VKind.INVITATION, "ramp.2", "ramp.1", sent_step, s, 1.33, 0.0, 5.0, Origin.RAMP, 0,
                          0.3, 0.2)

    radar_only = GameTheoryStrategy().decide(Observation(0, ramp, noisy)).games[0]
    fresh = GameTheoryStrategy().decide(Observation(0, ramp, noisy, (shared(0, 76.7),))).games[0]
    old = GameTheoryStrategy().decide(Observation(5, ramp, noisy, (shared(0, 76.6),))).games[0]
    assert radar_only.ego_cost_lead == UNREACHABLE_COST
    assert fresh.ego_cost_lead < UNREACHABLE_COST and fresh.role == Role.LEADER
    assert old.ego_cost_lead == UNREACHABLE_COST
