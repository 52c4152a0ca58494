"""The game's moves chosen by a policy, in the kinematic sandbox: each move made with the game's own code."""

from __future__ import annotations

import itertools
import random

import pytest

from rampgame_cav.sandbox import Vehicle, World
from rampgame_cav.strategy import LANE_RAMP, Geometry, Origin, Role, StrategyConfig
from rampgame_cav.strategy.moves import Move, MovesStrategy

ONE_LANE = Geometry(mainline_lanes=1)
LEGACY_AHEAD = StrategyConfig(legacy_competitor_model="constant_speed")


def _always(move: Move):
    return lambda perception: move


def _pair(strategy=None, config: StrategyConfig = LEGACY_AHEAD) -> World:
    """A ramp CAV 10 m behind a faster legacy vehicle in lane 0 (the game yields: Table 1's case)."""
    return World([Vehicle("ramp.1", Origin.RAMP, LANE_RAMP, -80.0, 18.0, True, strategy=strategy),
                  Vehicle("main.1", Origin.MAINLINE, 0, -70.0, 20.0, False)], geometry=ONE_LANE, config=config)


def test_following_on_a_free_road_is_the_games_car_following():
    def world(strategy=None):
        return World([Vehicle("main.1", Origin.MAINLINE, 1, 0.0, 15.0, True, strategy=strategy),
                      Vehicle("main.2", Origin.MAINLINE, 1, 30.0, 12.0, False)])

    game, moves = world(), world(MovesStrategy(choose=_always(Move.FOLLOW)))
    for _ in range(250):
        game.advance()
        moves.advance()
        assert moves.by_id("main.1").acceleration == game.by_id("main.1").acceleration


@pytest.mark.parametrize("move, role", [(Move.YIELD, Role.FOLLOWER), (Move.LEAD, Role.LEADER)])
def test_yielding_or_leading_takes_that_role_of_the_games_pair_against_the_nearest_competitor(move, role):
    game, moves = _pair(), _pair(MovesStrategy(LEGACY_AHEAD, choose=_always(move)))
    game.advance()
    moves.advance()
    (_, _, played), (_, _, made) = game.games[0], moves.games[0]
    assert played.role == Role.FOLLOWER  # what the game chose
    assert made.role == role and made.competitor == played.competitor == "main.1"
    assert (made.ego_cost_lead, made.ego_cost_follow) == (played.ego_cost_lead, played.ego_cost_follow)
    wanted = played.acceleration_follow if role == Role.FOLLOWER else played.acceleration_lead
    assert moves.by_id("ramp.1").acceleration == pytest.approx(min(wanted, 0.5 * (20.0 - 18.0)))
    if role == Role.FOLLOWER:  # the game's own move: the same decision
        assert moves.by_id("ramp.1").acceleration == game.by_id("ramp.1").acceleration


def test_a_ramp_cav_merges_only_when_it_asks_and_otherwise_stops_before_the_zone_end():
    def alone(move: Move, config: StrategyConfig = StrategyConfig()) -> World:
        return World([Vehicle("ramp.1", Origin.RAMP, LANE_RAMP, -20.0, 15.0, True,
                              strategy=MovesStrategy(config, choose=_always(move)))], geometry=ONE_LANE)

    merging = alone(Move.MERGE)
    following = alone(Move.FOLLOW, StrategyConfig(zone_end_standoff=False, zone_end_takeover=False))
    merging.run(12.0)
    following.run(20.0)
    ramp = merging.by_id("ramp.1")
    assert ramp.lane == 0 and 0.0 <= ramp.merged_at < ONE_LANE.merge_zone_length
    for move in (Move.YIELD, Move.LEAD):  # no competitor to play: the merge is sought all the same
        paired = alone(move)
        paired.run(12.0)
        assert paired.by_id("ramp.1").merged_at == ramp.merged_at
    stays = following.by_id("ramp.1")
    assert stays.lane == LANE_RAMP and stays.speed == 0.0 and stays.s <= ONE_LANE.merge_zone_length


def test_a_ramp_cav_halting_at_the_zone_end_makes_the_games_decision_until_it_merges():
    """A stand-off: ``FOLLOW`` brakes the lone ramp CAV to a halt 2 m short of the end of the zone, where its
    observation repeats; the game's decision there merges it into the empty lane at once."""
    def alone(standoff: bool) -> World:
        return World([Vehicle("ramp.1", Origin.RAMP, LANE_RAMP, -20.0, 15.0, True, strategy=MovesStrategy(
            StrategyConfig(zone_end_standoff=standoff, zone_end_takeover=False), choose=_always(Move.FOLLOW)))],
            geometry=ONE_LANE)

    decided, held = alone(True), alone(False)
    decided.run(20.0)
    held.run(20.0)
    stopped = held.by_id("ramp.1")
    assert stopped.lane == LANE_RAMP and stopped.speed == 0.0
    zone_end_stop = ONE_LANE.merge_zone_length - StrategyConfig().zone_end_margin
    assert zone_end_stop - StrategyConfig().min_gap <= stopped.s <= zone_end_stop + 0.01  # where a stand-off is
    ramp = decided.by_id("ramp.1")
    assert ramp.lane == 0 and ramp.merged_at <= ONE_LANE.merge_zone_length


def test_moving_left_is_module_2s_lane_change_and_following_keeps_the_lane():
    def world(strategy=None) -> World:
        return World([Vehicle("main.1", Origin.MAINLINE, 0, -40.0, 18.0, True, strategy=strategy),
                      Vehicle("ramp.1", Origin.RAMP, LANE_RAMP, -38.0, 18.0, False)])

    game, left, stay = world(), world(MovesStrategy(choose=_always(Move.MOVE_LEFT))), \
        world(MovesStrategy(choose=_always(Move.FOLLOW)))
    for w in (game, left, stay):
        w.run(3.0)
    assert game.by_id("main.1").lane == 1  # the game avoids the conflict this way too
    assert left.by_id("main.1").lane == 1 and stay.by_id("main.1").lane == 0


def test_the_move_is_chosen_every_interval_and_held_in_between():
    chosen = []

    def choose(perception):
        chosen.append(perception.observation.step)
        return Move.FOLLOW

    world = World([Vehicle("main.1", Origin.MAINLINE, 1, 0.0, 15.0, True, strategy=MovesStrategy(choose=choose))])
    world.run(2.0)  # 100 steps
    assert chosen == [0, 25, 50, 75]
    with pytest.raises(ValueError, match="interval_steps must be an integer >= 1"):
        MovesStrategy(interval_steps=0)
    with pytest.raises(ValueError, match="has no chooser"):
        world.vehicles[0].strategy = MovesStrategy()
        world.advance()


def test_a_lane_0_cav_beside_a_ramp_cav_halting_at_the_zone_end_makes_the_games_decision():
    """The other side of a stand-off: a game CAV halts at the end of the zone, a lane-0 moves CAV 9 m behind its
    front would ``YIELD`` to it, stopping in a queue that waits for the merge it blocks; by the ramp CAV's V2V
    state it makes the game's decision instead, drives past, and the ramp CAV merges behind it."""
    def world(strategy=None) -> World:
        return World([Vehicle("ramp.1", Origin.RAMP, LANE_RAMP, 87.0, 0.0, True),
                      Vehicle("main.1", Origin.MAINLINE, 0, 78.0, 6.0, True, strategy=strategy)], geometry=ONE_LANE)

    game, decided = world(), world(MovesStrategy(choose=_always(Move.YIELD)))
    held = world(MovesStrategy(StrategyConfig(zone_end_standoff=False, zone_end_takeover=False),
                               choose=_always(Move.YIELD)))
    for w in (game, decided, held):
        w.run(10.0)
    assert held.by_id("main.1").s < 87.0 and held.by_id("ramp.1").lane == LANE_RAMP
    for w in (game, decided):
        assert w.by_id("main.1").s > 100.0 and w.by_id("ramp.1").lane == 0


def _behind_a_waiting_human(strategy=None) -> World:
    """A ramp CAV arriving at 10 m/s behind a human that waits at the very end of the acceleration lane (and never
    merges), beside a lane 0 that stands for 10 s and then drives off, its vehicles 1.5 s apart."""
    zone = ONE_LANE.merge_zone_length

    def drives_off(start: float):
        return lambda t: 0.0 if t < start else min(5.0, 0.5 * (t - start))

    vehicles = [Vehicle("ramp.1", Origin.RAMP, LANE_RAMP, 20.0, 10.0, True, strategy=strategy),
                Vehicle("ramp.0", Origin.RAMP, LANE_RAMP, zone - 0.1, 0.0, False, speed_profile=lambda t: 0.0)]
    vehicles += [Vehicle(f"main.{k}", Origin.MAINLINE, 0, zone + 20.0 - 7.5 * k, 0.0, False,
                         speed_profile=drives_off(10.0 + 1.5 * k)) for k in range(8)]
    return World(vehicles, geometry=ONE_LANE)


def _halt_and_merge(world: World, seconds: float = 120.0) -> tuple[float | None, float | None]:
    """When the ramp CAV first halts in the merging zone and when it merges (s; None: not within ``seconds``)."""
    halted = None
    for _ in range(round(seconds / ONE_LANE.step_length)):
        world.advance()
        ramp = world.by_id("ramp.1")
        if ramp.lane != LANE_RAMP:
            return halted, world.step * ONE_LANE.step_length
        if halted is None and ramp.speed < 0.1 and ramp.s >= 0.0:
            halted = world.step * ONE_LANE.step_length
    return halted, None


def _random_moves(seed: int):
    rng = random.Random(seed)
    return lambda perception: Move(rng.randrange(len(Move)))


def _alternating(*moves: Move):
    cycle = itertools.cycle(moves)
    return lambda perception: next(cycle)


@pytest.mark.parametrize("choose", [_always(move) for move in Move] + [
    _alternating(Move.LEAD, Move.YIELD), _alternating(Move.FOLLOW, Move.MERGE), _random_moves(1), _random_moves(2)])
def test_a_cav_halted_near_the_zone_end_merges_within_the_bound_whatever_the_policy_chooses(choose):
    """The takeover (algorithm.md #23): halted behind the waiting human, 10 m short of the end, the CAV makes the
    game's decisions until it merges, into the gap behind lane 0's last vehicle, when the game itself does (or
    earlier: ``YIELD`` merges before the queue)."""
    _, game_merge = _halt_and_merge(_behind_a_waiting_human())
    halted, merged = _halt_and_merge(_behind_a_waiting_human(MovesStrategy(choose=choose)))
    assert game_merge is not None and merged is not None
    assert merged - (halted if halted is not None else 0.0) <= 30.0  # the bound on a CAV's zone-end wait
    assert merged <= game_merge + 1.0


@pytest.mark.parametrize("move", [Move.FOLLOW, Move.MOVE_LEFT])
def test_without_the_takeover_a_cav_halted_behind_a_waiting_human_waits_as_long_as_it(move):
    world = _behind_a_waiting_human(MovesStrategy(StrategyConfig(zone_end_takeover=False), choose=_always(move)))
    halted, merged = _halt_and_merge(world)
    assert halted is not None and merged is None
    # it stands one queue place behind the human: beyond the stand-off's reach, within the takeover's
    config, zone, ramp = StrategyConfig(), ONE_LANE.merge_zone_length, world.by_id("ramp.1")
    assert zone - 10.0 - config.min_gap - ramp.length <= ramp.s < zone - config.zone_end_margin - config.min_gap


@pytest.mark.parametrize("speed", [0.0, 6.0])
def test_a_lane_0_cav_beside_a_ramp_cav_halted_short_of_the_stand_off_makes_the_games_decision(speed):
    """The takeover's other side (algorithm.md #23): a game CAV halted at 81 m, one place short of the stand-off's
    reach, and a lane-0 moves CAV 3.3 m behind its front that would ``YIELD`` to it (congested 70 %, seed 6:
    ``ramp.58`` beside ``ramp.53`` for 23 s). Without the rule each waits for the other; with it the lane-0 CAV
    makes the game's decision by the ramp CAV's V2V state, the pair's cooperative game sends it ahead, and the
    ramp CAV merges behind it."""
    def world(config: StrategyConfig) -> World:
        return World([Vehicle("ramp.1", Origin.RAMP, LANE_RAMP, 81.0, 0.0, True),
                      Vehicle("main.1", Origin.MAINLINE, 0, 81.0 - 3.3, speed, True,
                              strategy=MovesStrategy(config, choose=_always(Move.YIELD)))], geometry=ONE_LANE)

    decided, held = world(StrategyConfig()), world(StrategyConfig(zone_end_takeover=False))
    for w in (decided, held):
        w.run(15.0)
    assert held.by_id("main.1").s < 82.0 and held.by_id("ramp.1").lane == LANE_RAMP
    assert decided.by_id("main.1").s > 150.0 and decided.by_id("ramp.1").lane == 0
    assert decided.min_gap_same_lane() > 0.0
