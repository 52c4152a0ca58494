"""A learned policy as plain numpy: a small fully connected network and its file (no deep-learning framework).

The network maps a CAV's observation vector (:mod:`rampgame_cav.strategy.features`) to its action, tanh hidden
layers then a linear output layer. Two kinds of action (``actions``):

* ``"continuous"``: two outputs, ``[acceleration, merge request]``; the first squashed into the acceleration range,
  the second read as a request when positive (:func:`~rampgame_cav.strategy.policy.network_action`), every step;
* ``"moves"``: one output per :class:`~rampgame_cav.strategy.model.Move` (logits), the move the largest, chosen
  every ``decision_interval_steps`` steps and held in between (:mod:`rampgame_cav.strategy.moves`).

The file is a numpy ``.npz`` archive: ``format`` (:data:`POLICY_FORMAT`), ``actions``,
``decision_interval_steps``, the layer arrays ``w0, b0, w1, b1, ...`` (``w_i`` of shape inputs x outputs) and
``provenance`` (a JSON text: how it was made, free form). A file without ``actions`` (written before the moves
existed) is a continuous policy. Anything else is refused with the reason.
"""

from __future__ import annotations

import json
import zipfile
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from rampgame_cav.strategy.model import Move

POLICY_FORMAT = "rampgame-policy-v1"
# outputs per kind of action: [acceleration, merge request]; one logit per move
ACTION_OUTPUTS = {"continuous": 2, "moves": len(Move)}


@dataclass(frozen=True)
class PolicyNetwork:
    """Weights and biases of a tanh network and the kind of action its outputs are (module docstring)."""

    weights: tuple[np.ndarray, ...]
    biases: tuple[np.ndarray, ...]
    provenance: dict = field(default_factory=dict)
    actions: str = "continuous"
    decision_interval_steps: int = 1  # steps a move is held ("moves"; a continuous policy acts every step)

    def __post_init__(self) -> None:
        if self.actions not in ACTION_OUTPUTS:
            raise ValueError(f"actions must be one of {sorted(ACTION_OUTPUTS)}, got {self.actions!r}")
        interval = self.decision_interval_steps
        if isinstance(interval, bool) or not isinstance(interval, (int, np.integer)) or interval < 1 \
                or (self.actions == "continuous" and interval != 1):
            raise ValueError(f"decision_interval_steps must be an integer >= 1 (1 for a continuous policy), got "
                             f"{interval!r}")
        if not self.weights or len(self.weights) != len(self.biases):
            raise ValueError("a policy needs as many weight matrices as bias vectors, at least one")
        if self.weights[0].ndim != 2:
            raise ValueError(f"layer 0: the weights must be a matrix, got shape {self.weights[0].shape}")
        inputs = self.weights[0].shape[0]
        for i, (w, b) in enumerate(zip(self.weights, self.biases)):
            if w.ndim != 2 or b.shape != (w.shape[1],) or w.shape[0] != inputs:
                raise ValueError(f"layer {i}: weights {w.shape} and bias {b.shape} do not chain "
                                 f"from {inputs} inputs")
            if not (np.all(np.isfinite(w)) and np.all(np.isfinite(b))):
                raise ValueError(f"layer {i}: weights and biases must be finite")
            inputs = w.shape[1]
        if inputs != ACTION_OUTPUTS[self.actions]:
            raise ValueError(f"the last layer of a {self.actions!r} policy must have {ACTION_OUTPUTS[self.actions]} "
                             f"outputs, has {inputs}")

    @property
    def observation_size(self) -> int:
        """The length of the observation vector it takes."""
        return self.weights[0].shape[0]

    @property
    def hidden(self) -> tuple[int, ...]:
        """The widths of its hidden layers."""
        return tuple(w.shape[1] for w in self.weights[:-1])

    def outputs(self, observation: np.ndarray) -> np.ndarray:
        """The raw outputs for one observation vector (or a batch, one per row)."""
        x = observation
        for w, b in zip(self.weights[:-1], self.biases[:-1]):
            x = np.tanh(x @ w + b)
        return x @ self.weights[-1] + self.biases[-1]

    # -- the parameters as one flat vector (what a trainer searches) -------------------
    @staticmethod
    def parameter_count(observation_size: int, hidden: Sequence[int], actions: str = "continuous") -> int:
        """How many numbers a network of these sizes has."""
        sizes = (observation_size, *hidden, ACTION_OUTPUTS[actions])
        return sum(a * b + b for a, b in zip(sizes[:-1], sizes[1:]))

    @classmethod
    def from_flat(cls, flat: np.ndarray, observation_size: int, hidden: Sequence[int],
                  provenance: dict | None = None, actions: str = "continuous",
                  decision_interval_steps: int = 1) -> "PolicyNetwork":
        """The network whose parameters, layer by layer (weights row-major, then bias), are ``flat``."""
        sizes = (observation_size, *hidden, ACTION_OUTPUTS[actions])
        count = cls.parameter_count(observation_size, hidden, actions)
        if flat.shape != (count,):
            raise ValueError(f"{flat.shape} parameters for a {sizes} network, which has {count}")
        weights, biases, at = [], [], 0
        for a, b in zip(sizes[:-1], sizes[1:]):
            weights.append(flat[at:at + a * b].reshape(a, b))
            at += a * b
            biases.append(flat[at:at + b].copy())
            at += b
        return cls(tuple(weights), tuple(biases), provenance or {}, actions, decision_interval_steps)

    def flat(self) -> np.ndarray:
        """Its parameters as one vector (the inverse of :meth:`from_flat`)."""
        return np.concatenate([part for w, b in zip(self.weights, self.biases) for part in (w.ravel(), b)])

    # -- the file ------------------------------------------------------------------------
    def save(self, path: Path) -> None:
        """Write the policy file (``.npz``)."""
        arrays = {f"{kind}{i}": a for i, (w, b) in enumerate(zip(self.weights, self.biases))
                  for kind, a in (("w", w), ("b", b))}
        with open(path, "wb") as f:
            np.savez(f, format=np.array(POLICY_FORMAT), actions=np.array(self.actions),
                     decision_interval_steps=np.array(self.decision_interval_steps),
                     provenance=np.array(json.dumps(self.provenance)), **arrays)

    @classmethod
    def load(cls, path: Path) -> "PolicyNetwork":
        """Read a policy file; ``ValueError`` says why one cannot be used (missing, not a policy, malformed)."""
        path = Path(path)
        if not path.is_file():
            raise ValueError(f"policy file {str(path)!r} does not exist")
        try:
            with np.load(path, allow_pickle=False) as archive:
                contents = {name: archive[name] for name in archive.files}
        except (OSError, ValueError, zipfile.BadZipFile, EOFError) as error:
            raise ValueError(f"policy file {str(path)!r} is not a numpy .npz archive: {error}") from error
        if str(contents.get("format", "")) != POLICY_FORMAT:
            raise ValueError(f"policy file {str(path)!r} is not a {POLICY_FORMAT} file (its 'format' entry is "
                             f"{str(contents.get('format', 'missing'))!r})")
        layers = sum(1 for name in contents if name.startswith("w"))
        try:
            weights = tuple(np.asarray(contents[f"w{i}"], dtype=np.float64) for i in range(layers))
            biases = tuple(np.asarray(contents[f"b{i}"], dtype=np.float64) for i in range(layers))
            provenance = json.loads(str(contents.get("provenance", "{}")))
            actions = str(contents.get("actions", "continuous"))
            interval = contents.get("decision_interval_steps", np.array(1))
            if interval.shape != () or interval.dtype.kind not in "iu":
                raise ValueError(f"decision_interval_steps must be one integer, got {interval!r}")
        except (KeyError, ValueError, TypeError) as error:
            raise ValueError(f"policy file {str(path)!r} is malformed: {error}") from error
        try:
            return cls(weights, biases, provenance if isinstance(provenance, dict) else {}, actions, int(interval))
        except ValueError as error:
            raise ValueError(f"policy file {str(path)!r} is malformed: {error}") from error
