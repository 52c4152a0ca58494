"""Behaviour cloning of the game without SUMO: the move a decision is, the demonstrator in the kinematic sandbox
(the game's own decisions, its moves written down) and the classifier turned into a moves network."""

from __future__ import annotations

import numpy as np
import pytest

from rampgame_cav.sandbox import Vehicle, World
from rampgame_cav.strategy import LANE_RAMP, Decision, EgoState, Geometry, Observation, Origin, Role, StrategyConfig
from rampgame_cav.strategy.features import FEATURE_SIZE
from rampgame_cav.strategy.model import Move
from rampgame_cav.strategy.moves import MovesStrategy
from rampgame_learning.cloning import ABSENT_LOGIT, Demonstrations, Demonstrator, fit_clone, move_of

GEOMETRY = Geometry()
ONE_LANE = Geometry(mainline_lanes=1)
LEGACY_AHEAD = StrategyConfig(legacy_competitor_model="constant_speed")


def _observation(lane: int, s: float, origin: Origin = Origin.MAINLINE) -> Observation:
    return Observation(0, EgoState("ego", origin, lane, s, 15.0, 0.0, 5.0), (), (), GEOMETRY)


@pytest.mark.parametrize("decision, lane, s, move", [
    (Decision(0.0, target_lane=1), 0, -20.0, Move.MOVE_LEFT),             # module 2's change
    (Decision(0.0, role=Role.FOLLOWER), LANE_RAMP, 10.0, Move.YIELD),
    (Decision(0.0, role=Role.LEADER), 0, -10.0, Move.LEAD),
    (Decision(0.0, target_lane=0, role=Role.FOLLOWER), LANE_RAMP, 30.0, Move.YIELD),  # a follower that merges
    (Decision(0.0, target_lane=0), LANE_RAMP, 30.0, Move.MERGE),          # a ramp CAV without a game
    (Decision(-1.0), LANE_RAMP, 30.0, Move.MERGE),                        # waiting for its gap: still merging
    (Decision(1.0), 0, -10.0, Move.FOLLOW),
    (Decision(1.0, target_lane=1), 1, 20.0, Move.FOLLOW),                 # not a lane-0 CAV's move left
])
def test_the_move_a_decision_makes(decision, lane, s, move):
    origin = Origin.RAMP if lane == LANE_RAMP else Origin.MAINLINE
    assert move_of(decision, _observation(lane, s, origin)) == move


def _pair(strategy=None) -> World:
    """A ramp CAV 10 m behind a faster legacy vehicle in lane 0 (the game yields)."""
    return World([Vehicle("ramp.1", Origin.RAMP, LANE_RAMP, -80.0, 18.0, True, strategy=strategy),
                  Vehicle("main.1", Origin.MAINLINE, 0, -70.0, 20.0, False)], geometry=ONE_LANE, config=LEGACY_AHEAD)


def test_the_demonstrator_drives_as_the_game_and_writes_its_moves_down():
    sink = Demonstrations([], [])
    game, shown = _pair(), _pair(Demonstrator(LEGACY_AHEAD, sink=sink, sample_every=5))
    for _ in range(400):
        game.advance()
        shown.advance()
        assert [(v.lane, v.s, v.speed) for v in shown.vehicles] == [(v.lane, v.s, v.speed) for v in game.vehicles]
    vectors, moves = sink.arrays()
    assert vectors.shape == (len(moves), FEATURE_SIZE) and vectors.dtype == np.float64 and moves.dtype == np.int64
    assert 10 < len(moves) <= 400 // 5  # every 5th step, only where merges happen (not after the merge)
    assert moves[0] == Move.YIELD and Move.MERGE not in moves[:3]  # the game's first answer: follow main.1
    assert game.by_id("ramp.1").merged_at is not None and Move.YIELD in moves


def test_a_demonstrator_with_a_chooser_drives_by_it_and_the_game_labels():
    always_lead = Demonstrator(LEGACY_AHEAD, choose=lambda perception: Move.LEAD, sample_every=1)
    world = _pair(always_lead)
    world.advance()
    assert world.games[0][2].role == Role.LEADER  # the chooser's move was made
    assert always_lead.sink.moves[0] == Move.YIELD  # the game's label for that state
    for bad in (0, 2.5, True):
        with pytest.raises(ValueError, match="sample_every must be an integer >= 1"):
            Demonstrator(sample_every=bad)
    assert Demonstrator(interval_steps=7).interval_steps == 7
    assert Demonstrator().interval_steps == MovesStrategy().interval_steps
    assert Demonstrator().sample_every == 5  # every 5th step (0.1 s), as docs/learning.md says


def test_demonstrations_read_as_float_vectors_and_integer_moves_even_when_there_are_none():
    vectors, moves = Demonstrations([], []).arrays()
    assert vectors.shape == (0, FEATURE_SIZE) and moves.shape == (0,) and moves.dtype == np.int64
    vectors, moves = Demonstrations([np.arange(FEATURE_SIZE)], [True]).arrays()
    assert vectors.dtype == np.float64 and moves.dtype == np.int64 and moves.tolist() == [1]


def _separable(classes: tuple[int, ...], n: int = 300, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """Vectors whose first entry tells the move: the class is the band the entry falls in."""
    rng = np.random.default_rng(seed)
    vectors = rng.uniform(-1.0, 1.0, (n, FEATURE_SIZE))
    band = np.minimum((vectors[:, 0] + 1.0) / 2.0 * len(classes), len(classes) - 1).astype(int)
    return vectors, np.array(classes)[band]


@pytest.mark.parametrize("classes, hidden", [((0, 1, 4), (8,)), ((1, 3), (8,)), ((0, 2, 3), (8, 6))])
def test_the_clone_is_the_classifier_as_a_moves_network(classes, hidden):
    vectors, moves = _separable(classes)
    network, accuracy = fit_clone(vectors, moves, hidden, seed=3, decision_interval_steps=25, max_iter=500)
    assert network.actions == "moves" and network.decision_interval_steps == 25 and network.hidden == hidden
    chosen = np.argmax(network.outputs(vectors), axis=1)
    assert accuracy > 0.9 and np.mean(chosen == moves) == pytest.approx(accuracy)
    assert set(chosen) <= set(classes)  # a move never shown is never chosen
    absent = [m for m in range(len(Move)) if m not in classes]
    assert all(network.biases[-1][m] == ABSENT_LOGIT and not network.weights[-1][:, m].any() for m in absent)
    again, _ = fit_clone(vectors, moves, hidden, seed=3, decision_interval_steps=25, max_iter=500)
    assert np.array_equal(again.flat(), network.flat())


def test_a_clone_of_one_move_makes_it_everywhere_and_no_demonstration_is_an_error():
    vectors, _ = _separable((0,), n=20)
    network, accuracy = fit_clone(vectors, np.full(20, int(Move.MERGE)), (4, 3), seed=1, decision_interval_steps=10)
    assert accuracy == 1.0 and network.decision_interval_steps == 10 and network.hidden == (4, 3)
    assert np.all(np.argmax(network.outputs(vectors), axis=1) == Move.MERGE)
    assert all(network.biases[-1][m] == ABSENT_LOGIT for m in range(len(Move)) if m != Move.MERGE)
    with pytest.raises(ValueError, match=r"^no demonstrations to clone \(no CAV was where merges happen"):
        fit_clone(np.zeros((0, FEATURE_SIZE)), np.zeros(0, np.int64), (4,), 1, 25)
