"""A learned policy as a strategy: its observation vector, its network file and the safety filter, by hand."""

from __future__ import annotations

import math

import numpy as np
import pytest

from rampgame_cav.sandbox import Vehicle, World
from rampgame_cav.strategy import (LANE_RAMP, Detection, EgoState, Geometry, Observation, Origin, StrategyConfig,
                                   V2VKind, V2VMessage)
from rampgame_cav.strategy.features import FEATURE_NAMES, FEATURE_SIZE, nearest_tracks, observation_vector
from rampgame_cav.strategy.model import Move
from rampgame_cav.strategy.moves import MovesStrategy, NetworkChooser
from rampgame_cav.strategy.network import POLICY_FORMAT, PolicyNetwork
from rampgame_cav.strategy.policy import PolicyStrategy, network_action
from rampgame_cav.strategy.registry import strategy_factory, strategy_folder

CONFIG = StrategyConfig()
GEOMETRY = Geometry()


def _network(z0: float, z1: float, inputs: int = FEATURE_SIZE) -> PolicyNetwork:
    """A network that ignores its input and outputs ``(z0, z1)`` (one hidden unit, zero weights)."""
    return PolicyNetwork((np.zeros((inputs, 1)), np.zeros((1, 2))), (np.zeros(1), np.array([z0, z1])))


def _message(sender: str, s: float, speed: float, lane: int) -> V2VMessage:
    return V2VMessage(V2VKind.INVITATION, sender, "ego", 10, s, speed, 0.0, 5.0, Origin.MAINLINE, lane, math.nan,
                      math.nan)


# -- the observation vector ---------------------------------------------------------------------------------------
def test_the_layout_names_every_entry():
    assert FEATURE_SIZE == len(FEATURE_NAMES) == 9 + 3 * 2 * 3 + 4 == 31
    assert FEATURE_NAMES[9:12] == ("lane-1_ahead_present", "lane-1_ahead_distance", "lane-1_ahead_range_rate")


def test_the_nearest_track_ahead_and_behind_in_each_lane():
    tracks = (Detection("a", 0, 30.0, 0.0, 5.0), Detection("b", 0, 10.0, 0.0, 5.0),
              Detection("c", 0, -4.0, 0.0, 5.0), Detection("d", 0, -20.0, 0.0, 5.0),
              Detection("e", LANE_RAMP, 0.0, 0.0, 5.0), Detection("f", 2, 5.0, 0.0, 5.0))
    slots = [t.track_id if t else None for t in nearest_tracks(tracks)]
    # ramp ahead (distance 0 counts as ahead), ramp behind, lane 0 ahead, behind, lane 1 ahead, behind; lane 2 unseen
    assert slots == ["e", None, "b", "c", None, None]


def test_the_vector_of_a_ramp_cav_in_the_zone_by_hand():
    ego = EgoState("ego", Origin.RAMP, LANE_RAMP, 44.5, 10.0, -1.0, 5.0)
    tracks = (Detection("m1", 0, 250.0, 4.0, 5.0), Detection("m2", 0, -8.0, 25.0, 5.0))
    v2v = (_message("far", 300.0, 20.0, 0), _message("near", 40.0, 15.0, 0))
    vector = observation_vector(CONFIG, ego, tracks, v2v, GEOMETRY, 1.5, -2.0)
    expected = {"on_ramp": 1.0, "lane": -0.5, "s": 0.445, "to_zone_end": 0.5, "in_zone": 1.0, "speed": 0.5,
                "acceleration": -0.2, "follow_bound": 0.3, "zone_end_bound": -0.4,
                "lane0_ahead_present": 1.0, "lane0_ahead_distance": 1.0,  # 250 m: clipped at 100 m
                "lane0_ahead_range_rate": 0.4,
                "lane0_behind_present": 1.0, "lane0_behind_distance": -0.08, "lane0_behind_range_rate": 2.0,  # clipped
                "v2v_present": 1.0, "v2v_distance": -0.045, "v2v_range_rate": 0.5, "v2v_on_ramp": 0.0}
    values = dict(zip(FEATURE_NAMES, vector.tolist()))
    for name, value in expected.items():
        assert values[name] == pytest.approx(value), name
    assert all(values[n] == 0.0 for n in FEATURE_NAMES if n.startswith(("lane-1", "lane1")))


def test_no_zone_end_braking_reads_as_the_full_acceleration():
    ego = EgoState("ego", Origin.MAINLINE, 1, -300.0, 20.0, 0.0, 5.0)
    values = dict(zip(FEATURE_NAMES, observation_vector(CONFIG, ego, (), (), GEOMETRY, 0.0, math.inf).tolist()))
    assert values["zone_end_bound"] == pytest.approx(CONFIG.accel_max / 5.0)
    assert values["s"] == -3.0 and values["to_zone_end"] == 3.0 and values["in_zone"] == 0.0
    assert values["lane"] == 0.5 and values["v2v_present"] == 0.0


# -- the network and its file ---------------------------------------------------------------------------------------
def test_the_action_squashes_the_first_output_into_the_range_and_clips_the_second():
    x = np.zeros(FEATURE_SIZE)
    assert network_action(CONFIG, _network(0.0, 0.3), x).tolist() == [-1.0, 0.3]  # -5 + 8 / 2
    a, merge = network_action(CONFIG, _network(math.log(3.0), -7.0), x)
    assert a == pytest.approx(-5.0 + 8.0 * 0.75) and merge == -1.0


def test_the_network_computes_tanh_layers_by_hand():
    network = PolicyNetwork((np.array([[2.0], [0.0]]), np.array([[1.0, -1.0]])), (np.array([-1.0]), np.zeros(2)))
    assert network.outputs(np.array([0.5, 9.0])).tolist() == [0.0, 0.0]  # tanh(2 * 0.5 - 1) = 0
    assert network.outputs(np.array([1.0, 0.0])) == pytest.approx([math.tanh(1.0), -math.tanh(1.0)])


def test_flat_parameters_round_trip_and_the_file_too(tmp_path):
    flat = np.arange(PolicyNetwork.parameter_count(4, (3, 2)), dtype=np.float64) / 10.0
    network = PolicyNetwork.from_flat(flat, 4, (3, 2), {"seed": 5})
    assert PolicyNetwork.parameter_count(4, (3, 2)) == 4 * 3 + 3 + 3 * 2 + 2 + 2 * 2 + 2
    assert network.weights[0][0].tolist() == [0.0, 0.1, 0.2] and network.biases[0].tolist() == [1.2, 1.3, 1.4]
    assert np.array_equal(network.flat(), flat)
    network.save(tmp_path / "p.npz")
    loaded = PolicyNetwork.load(tmp_path / "p.npz")
    assert np.array_equal(loaded.flat(), flat) and loaded.hidden == (3, 2) and loaded.provenance == {"seed": 5}
    with pytest.raises(ValueError, match="parameters for a"):
        PolicyNetwork.from_flat(flat[:-1], 4, (3, 2))


def _archive(path, **arrays) -> str:
    with open(path, "wb") as f:
        np.savez(f, **arrays)
    return str(path)


@pytest.mark.parametrize("arrays, reason", [
    ({"w0": np.zeros((3, 2)), "b0": np.zeros(2)}, "not a rampgame-policy-v1 file"),
    ({"format": np.array(POLICY_FORMAT), "w0": np.zeros((3, 2))}, "malformed"),
    ({"format": np.array(POLICY_FORMAT), "w0": np.zeros((3, 4)), "b0": np.zeros(4)}, "must have 2 outputs"),
    ({"format": np.array(POLICY_FORMAT), "w0": np.zeros((3, 2)), "b0": np.zeros(3)}, "do not chain"),
    ({"format": np.array(POLICY_FORMAT), "w0": np.full((3, 2), np.nan), "b0": np.zeros(2)}, "must be finite"),
])
def test_a_malformed_policy_file_is_refused_with_the_reason(tmp_path, arrays, reason):
    with pytest.raises(ValueError, match=reason):
        PolicyNetwork.load(_archive(tmp_path / "p.npz", **arrays))


def test_a_missing_or_foreign_file_is_refused(tmp_path):
    with pytest.raises(ValueError, match="does not exist"):
        PolicyNetwork.load(tmp_path / "none.npz")
    (tmp_path / "text.npz").write_text("hello")
    with pytest.raises(ValueError, match="not a numpy .npz archive"):
        PolicyNetwork.load(tmp_path / "text.npz")


def test_the_registry_loads_a_policy_and_checks_its_observation_size(tmp_path):
    _network(0.0, 1.0).save(tmp_path / "good.npz")
    strategy = strategy_factory(f"policy:{tmp_path / 'good.npz'}")(CONFIG)
    assert isinstance(strategy, PolicyStrategy) and strategy.network is not None
    _network(0.0, 1.0, inputs=FEATURE_SIZE - 1).save(tmp_path / "old.npz")
    with pytest.raises(ValueError, match=f"takes {FEATURE_SIZE - 1} observation entries.*has {FEATURE_SIZE}"):
        strategy_factory(f"policy:{tmp_path / 'old.npz'}")
    with pytest.raises(ValueError, match="does not exist"):
        strategy_factory("policy:nowhere.npz")
    assert strategy_folder(f"policy:{tmp_path / 'good.npz'}") == "policy-good"
    assert strategy_folder("game_theory") == "game_theory" and strategy_folder("pkg.mod:Cls") == "pkg.mod_Cls"


# -- the safety filter ---------------------------------------------------------------------------------------------
def _decide(strategy: PolicyStrategy, ego: EgoState, detections=(), step: int = 0, action=(0.0, 0.0)):
    """The decision for ``action`` at ``step`` and what the strategy perceived."""
    perception = strategy.perceive(Observation(step, ego, tuple(detections), (), GEOMETRY))
    return strategy.act(perception, np.array(action)), perception


def test_the_acceleration_is_at_most_the_car_following_bound():
    ego = EgoState("ego", Origin.MAINLINE, 1, -300.0, 15.0, 0.0, 5.0)
    leader = Detection("lead", 1, 20.0, -5.0, 5.0)  # 10 m/s, 15 m bumper gap: Eq. 1 brakes
    strategy = PolicyStrategy(CONFIG)
    decision, perception = _decide(strategy, ego, [leader], action=[3.0, 1.0])
    # Eq. 1 by hand: spacing error = 0 - 20 + 5 + max(5, 15 * 1) = 0; -0.5 * (0 + 2.5 * (15 - 10)) = -6.25 -> -5
    assert perception.follow_bound == CONFIG.accel_min and decision.acceleration == CONFIG.accel_min
    decision, _ = _decide(PolicyStrategy(CONFIG), EgoState("ego", Origin.MAINLINE, 1, -300.0, 15.0, 0.0, 5.0),
                          action=[3.0, 1.0])
    assert decision.acceleration == pytest.approx(0.5 * (20.0 - 15.0))  # free road: speed tracking bounds it
    decision, _ = _decide(PolicyStrategy(CONFIG), ego, action=[-2.0, 1.0])
    assert decision.acceleration == -2.0  # below the bound: the policy's own
    decision, _ = _decide(PolicyStrategy(CONFIG), ego, action=[-9.0, 1.0])
    assert decision.acceleration == CONFIG.accel_min  # clamped to the vehicle's range
    assert decision.target_lane is None and decision.signal_lane is None and not decision.outgoing


def test_a_ramp_cav_merges_only_when_it_asks_and_the_gap_test_confirms():
    ego = EgoState("ego", Origin.RAMP, LANE_RAMP, 20.0, 15.0, 0.0, 5.0)  # in the zone, lane 0 empty
    asking = PolicyStrategy(CONFIG)
    lanes = [_decide(asking, ego, step=k, action=[1.0, 0.5])[0] for k in range(CONFIG.lane_change_confirm_steps)]
    assert [d.target_lane for d in lanes] == [None] * (CONFIG.lane_change_confirm_steps - 1) + [0]
    assert lanes[0].signal_lane == 0  # it signals while it asks and waits
    silent = PolicyStrategy(CONFIG)
    decisions = [_decide(silent, ego, step=k, action=[1.0, -0.5])[0] for k in range(10)]
    assert all(d.target_lane is None and d.signal_lane is None for d in decisions)
    blocked = PolicyStrategy(CONFIG)
    follower = Detection("m", 0, -3.0, 5.0, 5.0)  # a lane-0 vehicle alongside: never a safe gap
    decisions = [_decide(blocked, ego, [follower], step=k, action=[1.0, 1.0])[0] for k in range(10)]
    assert all(d.target_lane is None for d in decisions)


def test_an_unmerged_ramp_cav_stops_before_the_end_of_the_zone_whatever_it_asks():
    ego = EgoState("ego", Origin.RAMP, LANE_RAMP, 70.0, 15.0, 0.0, 5.0)  # 19 m to the end at 15 m/s
    needed = -15.0 ** 2 / (2.0 * (GEOMETRY.merge_zone_length - 70.0 - CONFIG.zone_end_margin))
    for merge in (-1.0, 1.0):
        follower = Detection("m", 0, -3.0, 5.0, 5.0)
        decision, perception = _decide(PolicyStrategy(CONFIG), ego, [follower], action=[3.0, merge])
        assert perception.zone_end_bound == pytest.approx(needed)
        assert decision.acceleration == pytest.approx(max(CONFIG.accel_min, needed))


def test_a_cav_where_merges_happen_shares_its_state_until_the_competitor_proves_legacy():
    ego = EgoState("ego", Origin.RAMP, LANE_RAMP, -30.0, 15.0, 0.0, 5.0)
    competitor = Detection("m", 0, 2.0, 0.0, 5.0)  # alongside on lane 0: in conflict (Eq. 2)
    strategy = PolicyStrategy(CONFIG)
    sent = [_decide(strategy, ego, [competitor], step=k, action=[0.0, 1.0])[0].outgoing
            for k in range(CONFIG.identification_timeout_steps + 2)]
    assert sent[0][0].kind == V2VKind.INVITATION and sent[0][0].recipient == "m"
    assert math.isnan(sent[0][0].cost_lead) and math.isnan(sent[0][0].cost_follow)
    assert all(len(s) == 1 for s in sent[:CONFIG.identification_timeout_steps])
    assert not sent[-1], "a silent competitor is legacy after the timeout: nothing more is sent to it"
    free = EgoState("ego", Origin.MAINLINE, 1, 200.0, 20.0, 0.0, 5.0)
    assert not _decide(PolicyStrategy(CONFIG), free, [Detection("x", 1, 30.0, 0.0, 5.0)], action=[0.0, 1.0])[0].outgoing


def test_a_non_finite_action_or_a_missing_network_is_an_error():
    ego = EgoState("ego", Origin.MAINLINE, 1, 0.0, 15.0, 0.0, 5.0)
    strategy = PolicyStrategy(CONFIG)
    with pytest.raises(ValueError, match="must be finite"):
        _decide(strategy, ego, action=[math.inf, 0.0])
    with pytest.raises(ValueError, match="no network"):
        strategy.decide(Observation(0, ego, (), (), GEOMETRY))


def test_four_policy_cavs_merge_in_the_sandbox_without_a_collision():
    config = CONFIG
    network = _network(4.0, 1.0)  # the trainer's starting point: the filter alone
    ramp = [Vehicle(f"ramp.{i}", Origin.RAMP, LANE_RAMP, s, 15.0, True) for i, s in enumerate((-60, -90))]
    main = [Vehicle(f"main.{i}", Origin.MAINLINE, 0, s, 20.0, True) for i, s in enumerate((-70, -110))]
    for v in ramp + main:
        v.strategy = PolicyStrategy(config, network)
    world = World(ramp + main, config=config, geometry=Geometry(mainline_lanes=1))
    min_gap = math.inf
    for _ in range(round(30.0 / 0.02)):
        world.advance()
        min_gap = min(min_gap, world.min_gap_same_lane())
    assert all(v.lane == 0 for v in world.vehicles)
    assert all(0.0 <= v.merged_at < GEOMETRY.merge_zone_length for v in ramp)
    assert min_gap > 0.0


# -- a moves policy -------------------------------------------------------------------------------------------------
def _moves_network(logits, inputs: int = FEATURE_SIZE, interval: int = 25) -> PolicyNetwork:
    """A moves network that ignores its input and outputs ``logits``."""
    return PolicyNetwork((np.zeros((inputs, 1)), np.zeros((1, len(Move)))), (np.zeros(1), np.array(logits, float)),
                         actions="moves", decision_interval_steps=interval)


def test_a_moves_policy_file_keeps_its_kind_and_interval_and_an_older_file_is_continuous(tmp_path):
    _moves_network([0.0, 0.0, 3.0, 0.0, 1.0], interval=10).save(tmp_path / "moves.npz")
    loaded = PolicyNetwork.load(tmp_path / "moves.npz")
    assert loaded.actions == "moves" and loaded.decision_interval_steps == 10
    assert PolicyNetwork.parameter_count(4, (3,), "moves") == 4 * 3 + 3 + 3 * 5 + 5
    older = _archive(tmp_path / "older.npz", format=np.array(POLICY_FORMAT), w0=np.zeros((3, 2)), b0=np.zeros(2))
    assert PolicyNetwork.load(older).actions == "continuous" and PolicyNetwork.load(older).decision_interval_steps == 1


@pytest.mark.parametrize("arrays, reason", [
    ({"actions": np.array("moves"), "w0": np.zeros((3, 2)), "b0": np.zeros(2)}, "'moves' policy must have 5 outputs"),
    ({"actions": np.array("jumps"), "w0": np.zeros((3, 2)), "b0": np.zeros(2)}, "actions must be one of"),
    ({"decision_interval_steps": np.array(5), "w0": np.zeros((3, 2)), "b0": np.zeros(2)}, "1 for a continuous"),
    ({"actions": np.array("moves"), "decision_interval_steps": np.array(0), "w0": np.zeros((3, 5)),
      "b0": np.zeros(5)}, "must be an integer >= 1"),
    ({"actions": np.array("moves"), "decision_interval_steps": np.array(2.5), "w0": np.zeros((3, 5)),
      "b0": np.zeros(5)}, "must be one integer"),
])
def test_a_malformed_moves_policy_is_refused_with_the_reason(tmp_path, arrays, reason):
    with pytest.raises(ValueError, match=reason):
        PolicyNetwork.load(_archive(tmp_path / "p.npz", format=np.array(POLICY_FORMAT), **arrays))


def test_the_registry_makes_a_moves_policy_a_moves_strategy_that_chooses_its_largest_logit(tmp_path):
    _moves_network([0.0, 0.5, 3.0, 0.0, 3.0], interval=7).save(tmp_path / "moves.npz")
    strategy = strategy_factory(f"policy:{tmp_path / 'moves.npz'}")(CONFIG)
    assert isinstance(strategy, MovesStrategy) and strategy.interval_steps == 7
    perception = strategy.perceive(Observation(0, EgoState("ego", Origin.MAINLINE, 0, -40.0, 18.0, 0.0, 5.0), (), (),
                                               GEOMETRY))
    assert strategy.choose(perception) == Move.LEAD  # 3.0 twice: the first of the equals
    with pytest.raises(ValueError, match="needs a 'continuous' policy"):
        PolicyStrategy(CONFIG, _moves_network([0.0] * 5))
    with pytest.raises(ValueError, match="needs a 'moves' policy"):
        NetworkChooser(_network(0.0, 1.0))


def test_a_network_of_two_hidden_layers_by_hand():
    w0, w1, w2 = np.array([[1.0, -2.0]]), np.array([[0.5, 1.0], [2.0, 0.0]]), np.array([[1.0, 3.0], [-1.0, 0.5]])
    b0, b1, b2 = np.array([0.1, 0.2]), np.array([-0.3, 0.4]), np.array([0.7, -0.6])
    network = PolicyNetwork((w0, w1, w2), (b0, b1, b2))
    h0 = np.tanh(np.array([0.4]) @ w0 + b0)
    h1 = np.tanh(h0 @ w1 + b1)
    assert network.outputs(np.array([0.4])) == pytest.approx(h1 @ w2 + b2)
    assert network.hidden == (2, 2) and network.observation_size == 1


def test_the_layers_must_chain_and_the_interval_be_an_integer():
    with pytest.raises(ValueError, match="^a policy needs as many weight matrices as bias vectors, at least one$"):
        PolicyNetwork((np.zeros((3, 2)),), ())
    with pytest.raises(ValueError, match="^a policy needs as many weight matrices as bias vectors"):
        PolicyNetwork((), ())
    with pytest.raises(ValueError, match=r"layer 0: the weights must be a matrix, got shape \(3,\)"):
        PolicyNetwork((np.zeros(3),), (np.zeros(2),))
    for interval in (2.5, True, "3"):
        with pytest.raises(ValueError, match="must be an integer >= 1"):
            _moves_network([0.0] * 5, interval=interval)


def test_a_moves_network_round_trips_through_its_flat_parameters():
    flat = np.arange(PolicyNetwork.parameter_count(4, (3,), "moves"), dtype=np.float64)
    network = PolicyNetwork.from_flat(flat, 4, (3,), actions="moves", decision_interval_steps=9)
    assert network.actions == "moves" and network.decision_interval_steps == 9
    assert network.weights[-1].shape == (3, len(Move)) and np.array_equal(network.flat(), flat)


def test_a_file_is_named_in_every_refusal_and_its_arrays_read_as_floats(tmp_path):
    missing_format = _archive(tmp_path / "a.npz", w0=np.zeros((3, 2)), b0=np.zeros(2))
    with pytest.raises(ValueError, match=f"{missing_format!r} is not a rampgame-policy-v1 file .*'missing'"):
        PolicyNetwork.load(missing_format)
    foreign = _archive(tmp_path / "f.npz", format=np.array("other-format-v9"), w0=np.zeros((3, 2)), b0=np.zeros(2))
    with pytest.raises(ValueError, match="its 'format' entry is 'other-format-v9'"):
        PolicyNetwork.load(foreign)
    malformed = _archive(tmp_path / "b.npz", format=np.array(POLICY_FORMAT), w0=np.zeros((3, 2)))
    with pytest.raises(ValueError, match=f"{malformed!r} is malformed"):
        PolicyNetwork.load(malformed)
    unchained = _archive(tmp_path / "c.npz", format=np.array(POLICY_FORMAT), w0=np.zeros((3, 2)), b0=np.zeros(3))
    with pytest.raises(ValueError, match=f"{unchained!r} is malformed"):
        PolicyNetwork.load(unchained)
    with pytest.raises(ValueError, match=f"{str(tmp_path / 'none.npz')!r} does not exist"):
        PolicyNetwork.load(tmp_path / "none.npz")
    (tmp_path / "text.npz").write_text("hello")
    with pytest.raises(ValueError, match=f"{str(tmp_path / 'text.npz')!r} is not a numpy"):
        PolicyNetwork.load(tmp_path / "text.npz")
    integers = _archive(tmp_path / "d.npz", format=np.array(POLICY_FORMAT), w0=np.ones((3, 2), dtype=np.int64),
                        b0=np.zeros(2, dtype=np.int32), provenance=np.array("[1, 2]"))
    loaded = PolicyNetwork.load(integers)
    assert all(a.dtype == np.float64 for a in (*loaded.weights, *loaded.biases))
    assert loaded.provenance == {}  # a provenance that is not a JSON object is dropped
