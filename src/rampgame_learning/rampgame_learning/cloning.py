"""Behaviour cloning of the game: its moves written down in its own runs and in a policy's, a classifier fitted.

A :class:`Demonstrator` holds a teacher, the game itself (a
:class:`~rampgame_cav.strategy.game_theory.GameTheoryStrategy` fed the CAV's observation every step), and writes
down, every ``sample_every`` steps where merges happen (an unmerged ramp CAV or a mainline right-lane one), the
observation vector a moves policy gets and the move the teacher's decision was (:func:`move_of`). Without a
chooser the teacher drives (the run is the game's, decision for decision); with one a moves policy drives and the
teacher only labels the states that policy reaches (DAgger, Ross et al. 2011: a clone trained on the game's
states alone meets states the game never shows, a ramp CAV stopped at the end of the zone for one).
:func:`fit_clone` fits scikit-learn's ``MLPClassifier`` (tanh hidden layers, softmax output, Adam) to the pairs and
returns it as a ``"moves"`` :class:`~rampgame_cav.strategy.network.PolicyNetwork`: the network's logits are the
classifier's last layer before the softmax, so its largest logit is the classifier's prediction.
"""

from __future__ import annotations

import functools
import shutil
import tempfile
import warnings
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from rampgame_cav.strategy.config import StrategyConfig
from rampgame_cav.strategy.conflict import is_unmerged_ramp, plays_merging_games
from rampgame_cav.strategy.features import FEATURE_SIZE
from rampgame_cav.strategy.game_theory import GameTheoryStrategy
from rampgame_cav.strategy.model import Decision, Move, Observation, check_count
from rampgame_cav.strategy.moves import MoveChooser, MovesStrategy, NetworkChooser
from rampgame_cav.strategy.network import PolicyNetwork
from rampgame_learning.merging_env import EnvConfig
from rampgame_run.direct import DirectAgents, run_direct
from rampgame_wire.enums import Role

ABSENT_LOGIT = -30.0  # the logit of a move the demonstrations never showed: never chosen


def move_of(decision: Decision, observation: Observation) -> Move:
    """The move the game's ``decision`` makes: a lane-0 CAV's change into lane 1 is ``MOVE_LEFT`` (module 2); a
    follower's role ``YIELD``, a leader's ``LEAD`` (modules 4-5); an unmerged ramp CAV without a game ``MERGE``
    (the game always seeks the merge, module 6); anything else ``FOLLOW``."""
    ego = observation.ego
    if decision.target_lane == 1 and ego.lane == 0:
        return Move.MOVE_LEFT
    if decision.role == Role.FOLLOWER:
        return Move.YIELD
    if decision.role == Role.LEADER:
        return Move.LEAD
    if is_unmerged_ramp(ego.lane, ego.s, observation.geometry):
        return Move.MERGE
    return Move.FOLLOW


@dataclass
class Demonstrations:
    """Observation vectors (one row each) and the game's moves for them."""

    vectors: list[np.ndarray]
    moves: list[int]

    def arrays(self) -> tuple[np.ndarray, np.ndarray]:
        """The pairs as ``(n, FEATURE_SIZE)`` and ``(n,)`` arrays."""
        return np.array(self.vectors, dtype=np.float64).reshape(-1, FEATURE_SIZE), np.array(self.moves, np.int64)


class Demonstrator(MovesStrategy):
    """The game's move for each sampled perception written down into ``sink``, while the game drives (``choose``
    None) or a moves policy does (module docstring)."""

    name = "demonstrator"

    def __init__(self, config: StrategyConfig | None = None, choose: MoveChooser | None = None,
                 interval_steps: int = 25, sink: Demonstrations | None = None, sample_every: int = 5) -> None:
        super().__init__(config, choose, interval_steps)
        check_count("sample_every", sample_every)
        self.teacher = GameTheoryStrategy(self.config)
        self.sink = sink if sink is not None else Demonstrations([], [])
        self.sample_every = sample_every

    def decide(self, observation: Observation) -> Decision:
        """The teacher's decision (the game driving) or the policy's; at a sampled step where merges happen, the
        perception's vector and the teacher's move written down."""
        taught = self.teacher.decide(observation)
        perception = self.perceive(observation)
        if observation.step % self.sample_every == 0 and plays_merging_games(observation.ego, observation.geometry):
            self.sink.vectors.append(perception.vector)
            self.sink.moves.append(int(move_of(taught, observation)))
        return taught if self.choose is None else self.decide_perceived(perception)


def demonstrate(env: EnvConfig, seed: int, network: PolicyNetwork | None = None,
                sample_every: int = 5) -> tuple[np.ndarray, np.ndarray]:
    """The demonstrations of one run on ``env``'s cell with ``seed`` (direct mode, to its end): the game driving,
    or ``network`` (a moves policy) with the game labelling."""
    from sumo_bridge.scenario_run import ScenarioRun  # SUMO only once a run starts

    sink = Demonstrations([], [])
    driver = {} if network is None else {"choose": NetworkChooser(network),
                                         "interval_steps": network.decision_interval_steps}
    factory = functools.partial(Demonstrator, sink=sink, sample_every=sample_every, **driver)
    work_dir = Path(tempfile.mkdtemp(prefix="rampgame_demo_"))
    core = ScenarioRun(env.scenario_for(seed), work_dir / "sumo")
    try:
        run_direct(core, DirectAgents(core, factory, env.strategy, batched=False))
    finally:
        core.close()
        shutil.rmtree(work_dir, ignore_errors=True)
    return sink.arrays()


def fit_clone(vectors: np.ndarray, moves: np.ndarray, hidden: tuple[int, ...], seed: int,
              decision_interval_steps: int, max_iter: int = 300) -> tuple[PolicyNetwork, float]:
    """The moves network fitted to the demonstrations, and its accuracy on them. A move they never show gets the
    logit :data:`ABSENT_LOGIT`; demonstrations of a single move give a network that always makes it."""
    from sklearn.exceptions import ConvergenceWarning  # only the trainer needs scikit-learn
    from sklearn.neural_network import MLPClassifier

    if len(moves) == 0:
        raise ValueError("no demonstrations to clone (no CAV was where merges happen at a sampled step)")
    present = np.unique(moves)
    n_moves = len(Move)
    if len(present) < 2:  # nothing to classify: zero weights, the one move's logit above the absent ones
        sizes = (FEATURE_SIZE, *hidden, n_moves)
        weights = tuple(np.zeros((a, b)) for a, b in zip(sizes[:-1], sizes[1:]))
        biases = [np.zeros(b) for b in sizes[1:]]
        biases[-1][:] = ABSENT_LOGIT
        biases[-1][present[0]] = 0.0
        return PolicyNetwork(weights, tuple(biases), actions="moves",
                             decision_interval_steps=decision_interval_steps), 1.0
    classifier = MLPClassifier(hidden_layer_sizes=hidden, activation="tanh", solver="adam", max_iter=max_iter,
                               random_state=seed)
    with warnings.catch_warnings():  # a fixed budget of epochs by design; the accuracy returned says how it fits
        warnings.simplefilter("ignore", ConvergenceWarning)
        classifier.fit(vectors, moves)
    weights, biases = list(classifier.coefs_[:-1]), list(classifier.intercepts_[:-1])
    last_w, last_b = classifier.coefs_[-1], classifier.intercepts_[-1]
    out_w, out_b = np.zeros((last_w.shape[0], n_moves)), np.full(n_moves, ABSENT_LOGIT)
    classes = classifier.classes_.astype(np.int64)
    if len(classes) == 2:  # a binary classifier has one logistic output z: logits (0, z) for (first, second)
        out_b[classes[0]] = 0.0
        out_w[:, classes[1]], out_b[classes[1]] = last_w[:, 0], last_b[0]
    else:
        out_w[:, classes], out_b[classes] = last_w, last_b
    network = PolicyNetwork(tuple(np.asarray(w, np.float64) for w in (*weights, out_w)),
                            tuple(np.asarray(b, np.float64) for b in (*biases, out_b)), actions="moves",
                            decision_interval_steps=decision_interval_steps)
    return network, float(classifier.score(vectors, moves))
