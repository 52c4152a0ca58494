"""Properties the strategy must hold for any finite input (hypothesis)."""

from __future__ import annotations

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rampgame_cav.strategy import (LANE_RAMP, Detection, EgoState, GameTheoryStrategy, Geometry, Observation,
                                   Origin, Role, StrategyConfig, V2VKind, V2VMessage)
from rampgame_cav.strategy.costs import mobility, predicted, risk_1, risk_d2e
from rampgame_cav.strategy.game import solve_cooperative

CFG = StrategyConfig()
finite = st.floats(min_value=-1e4, max_value=1e4, allow_nan=False, allow_infinity=False)
speeds = st.floats(min_value=0.0, max_value=40.0, allow_nan=False)
accels = st.floats(min_value=-9.0, max_value=5.0, allow_nan=False)
lengths = st.floats(min_value=0.5, max_value=20.0, allow_nan=False)
lanes = st.sampled_from([LANE_RAMP, 0, 1])
positions = st.floats(min_value=-300.0, max_value=400.0, allow_nan=False)
costs = st.floats(min_value=0.0, max_value=5.0, allow_nan=False)
ids = st.sampled_from(["main.1", "main.2", "ramp.1", "ramp.2", "main.10"])


@st.composite
def observations(draw):
    ego_id = draw(ids)
    lane = draw(lanes)
    ego = EgoState(ego_id, Origin.RAMP if lane == LANE_RAMP else draw(st.sampled_from(list(Origin))), lane,
                   draw(positions), draw(speeds), draw(accels), draw(lengths))
    others = draw(st.lists(st.tuples(ids, lanes, st.floats(-150, 150, allow_nan=False),
                                     st.floats(-40, 40, allow_nan=False), lengths), max_size=6,
                           unique_by=lambda t: t[0]))
    detections = tuple(Detection(i, ln, d, rr, ln_) for i, ln, d, rr, ln_ in others if i != ego_id)
    messages = []
    for sender, *_ in others:
        if sender != ego_id and draw(st.booleans()):
            messages.append(V2VMessage(draw(st.sampled_from(list(V2VKind))), sender, ego_id, draw(st.integers(0, 9)),
                                       draw(positions), draw(speeds), draw(accels), draw(lengths),
                                       draw(st.sampled_from(list(Origin))), draw(lanes),
                                       draw(st.one_of(costs, st.just(math.nan))), draw(costs)))
    geometry = Geometry(draw(st.floats(20.0, 300.0)), draw(st.integers(1, 4)), 0.02)
    return Observation(10, ego, detections, tuple(messages), geometry)


@settings(max_examples=400, deadline=None)
@given(observations())
def test_decisions_are_bounded_finite_and_single_role_per_game(observation):
    decision = GameTheoryStrategy().decide(observation)
    assert math.isfinite(decision.acceleration)
    assert CFG.accel_min <= decision.acceleration <= CFG.accel_max
    competitors = [g.competitor for g in decision.games]
    assert len(competitors) == len(set(competitors)), "two games against one competitor"
    for game in decision.games:
        assert game.role in (Role.LEADER, Role.FOLLOWER)
        assert math.isfinite(game.ego_cost_lead) and math.isfinite(game.ego_cost_follow)
        assert CFG.accel_min <= game.acceleration_follow <= CFG.accel_max
        assert CFG.accel_min <= game.acceleration_lead <= CFG.accel_max
    for out in decision.outgoing:
        assert out.recipient != observation.ego.vehicle_id


@given(ids, ids, positions, positions, costs, costs, costs, costs)
def test_cooperative_roles_are_complementary(a, b, s_a, s_b, a_lead, a_follow, b_lead, b_follow):
    if a == b:
        return
    role_a = solve_cooperative(a, b, s_a, s_b, a_lead, a_follow, b_lead, b_follow)
    role_b = solve_cooperative(b, a, s_b, s_a, b_lead, b_follow, a_lead, a_follow)
    assert {role_a, role_b} == {Role.LEADER, Role.FOLLOWER}


horizons = st.sampled_from([0.02, 1.0, 3.0])


@given(positions, speeds, accels, lengths, positions, speeds, accels, horizons)
def test_risk_1_is_within_0_and_2(s_p, v_p, a_p, length, s_f, v_f, a_f, horizon):
    value = risk_1(CFG, *predicted(s_p, v_p, a_p, horizon), length, *predicted(s_f, v_f, a_f, horizon))
    assert 0.0 <= value <= 2.0


@given(positions, speeds, accels, horizons, st.floats(20.0, 300.0))
def test_risk_d2e_and_mobility_are_bounded(s, v, a, horizon, zone_end):
    s_after, v_after = predicted(s, v, a, horizon)
    assert v_after >= 0.0
    assert 0.0 <= risk_d2e(CFG, s_after, v_after, zone_end) <= 0.5
    assert 0.0 <= mobility(CFG, v, v_after) <= 1.0


@pytest.mark.parametrize("make", [
    lambda: EgoState("a", Origin.RAMP, LANE_RAMP, math.nan, 10.0, 0.0, 5.0),
    lambda: EgoState("a", Origin.RAMP, LANE_RAMP, 0.0, -1.0, 0.0, 5.0),
    lambda: EgoState("a", Origin.RAMP, LANE_RAMP, 0.0, 10.0, math.inf, 5.0),
    lambda: EgoState("a", Origin.RAMP, LANE_RAMP, 0.0, 10.0, 0.0, 0.0),
    lambda: Detection("b", 0, math.nan, 0.0, 5.0),
    lambda: Detection("b", 0, 1.0, math.inf, 5.0),
    lambda: V2VMessage(V2VKind.INVITATION, "b", "a", 1, 0.0, 10.0, 0.0, 5.0, Origin.RAMP, -1, math.inf, 0.1),
    lambda: V2VMessage(V2VKind.INVITATION, "b", "a", 1, math.nan, 10.0, 0.0, 5.0, Origin.RAMP, -1, 0.1, 0.1),
    lambda: V2VMessage(V2VKind.INVITATION, "b", "a", -1, 0.0, 10.0, 0.0, 5.0, Origin.RAMP, -1, 0.1, 0.1),
])
def test_bad_inputs_raise_value_error(make):
    with pytest.raises(ValueError):
        make()


def test_zero_speeds_and_zero_gaps_stay_finite():
    ego = EgoState("ramp.1", Origin.RAMP, LANE_RAMP, 10.0, 0.0, 0.0, 5.0)
    touching = (Detection("main.1", 0, 0.0, 0.0, 5.0), Detection("ramp.2", LANE_RAMP, 5.0, 0.0, 5.0))
    decision = GameTheoryStrategy().decide(Observation(3, ego, touching))
    assert math.isfinite(decision.acceleration)
    assert all(math.isfinite(g.ego_cost_lead + g.ego_cost_follow) for g in decision.games)
