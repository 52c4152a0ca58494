"""A learned policy as plain numpy: a small fully connected network and its file (no deep-learning framework).

The network maps a CAV's observation vector (:mod:`rampgame_cav.strategy.features`) to its action
``[acceleration, merge request]``: tanh hidden layers, then the first output squashed into the acceleration
range and the second read as a request when positive. The file is a numpy ``.npz`` archive: ``format``
(:data:`POLICY_FORMAT`), the layer arrays ``w0, b0, w1, b1, ...`` (``w_i`` of shape inputs x outputs) and
``provenance`` (a JSON text: how it was made, free form). Anything else is refused with the reason.
"""

from __future__ import annotations

import json
import zipfile
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

POLICY_FORMAT = "rampgame-policy-v1"
ACTION_SIZE = 2  # acceleration, merge request


@dataclass(frozen=True)
class PolicyNetwork:
    """Weights and biases of a tanh network, its output ``[acceleration logit, merge request]``."""

    weights: tuple[np.ndarray, ...]
    biases: tuple[np.ndarray, ...]
    provenance: dict = field(default_factory=dict)

    def __post_init__(self) -> None:
        if not self.weights or len(self.weights) != len(self.biases):
            raise ValueError("a policy needs as many weight matrices as bias vectors, at least one")
        inputs = self.weights[0].shape[0] if self.weights[0].ndim == 2 else -1
        for i, (w, b) in enumerate(zip(self.weights, self.biases)):
            if w.ndim != 2 or b.shape != (w.shape[1],) or w.shape[0] != inputs:
                raise ValueError(f"layer {i}: weights {w.shape} and bias {b.shape} do not chain "
                                 f"from {inputs} inputs")
            if not (np.all(np.isfinite(w)) and np.all(np.isfinite(b))):
                raise ValueError(f"layer {i}: weights and biases must be finite")
            inputs = w.shape[1]
        if inputs != ACTION_SIZE:
            raise ValueError(f"the last layer must have {ACTION_SIZE} outputs (acceleration, merge), has {inputs}")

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
    def parameter_count(observation_size: int, hidden: Sequence[int]) -> int:
        """How many numbers a network of these sizes has."""
        sizes = (observation_size, *hidden, ACTION_SIZE)
        return sum(a * b + b for a, b in zip(sizes[:-1], sizes[1:]))

    @classmethod
    def from_flat(cls, flat: np.ndarray, observation_size: int, hidden: Sequence[int],
                  provenance: dict | None = None) -> "PolicyNetwork":
        """The network whose parameters, layer by layer (weights row-major, then bias), are ``flat``."""
        sizes = (observation_size, *hidden, ACTION_SIZE)
        if flat.shape != (cls.parameter_count(observation_size, hidden),):
            raise ValueError(f"{flat.shape} parameters for a {sizes} network, which has "
                             f"{cls.parameter_count(observation_size, hidden)}")
        weights, biases, at = [], [], 0
        for a, b in zip(sizes[:-1], sizes[1:]):
            weights.append(flat[at:at + a * b].reshape(a, b))
            at += a * b
            biases.append(flat[at:at + b].copy())
            at += b
        return cls(tuple(weights), tuple(biases), provenance or {})

    def flat(self) -> np.ndarray:
        """Its parameters as one vector (the inverse of :meth:`from_flat`)."""
        return np.concatenate([part for w, b in zip(self.weights, self.biases) for part in (w.ravel(), b)])

    # -- the file ------------------------------------------------------------------------
    def save(self, path: Path) -> None:
        """Write the policy file (``.npz``)."""
        arrays = {f"{kind}{i}": a for i, (w, b) in enumerate(zip(self.weights, self.biases))
                  for kind, a in (("w", w), ("b", b))}
        with open(path, "wb") as f:
            np.savez(f, format=np.array(POLICY_FORMAT), provenance=np.array(json.dumps(self.provenance)), **arrays)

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
        except (KeyError, ValueError, TypeError) as error:
            raise ValueError(f"policy file {str(path)!r} is malformed: {error}") from error
        try:
            return cls(weights, biases, provenance if isinstance(provenance, dict) else {})
        except ValueError as error:
            raise ValueError(f"policy file {str(path)!r} is malformed: {error}") from error
