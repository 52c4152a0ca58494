"""A policy file for the tests: the trainer's starting point with seeded noise, so it brakes, yields and refuses
merges somewhere (the filter's every branch runs), made without training."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from rampgame_learning.training import initial_mean
from rampgame_cav.strategy.features import FEATURE_SIZE
from rampgame_cav.strategy.network import PolicyNetwork


def random_policy(path: Path, seed: int, std: float = 1.0, hidden: tuple[int, ...] = (8,)) -> Path:
    """Write a policy whose parameters are the trainer's initial mean plus ``std`` Gaussian noise (seeded)."""
    mean = initial_mean(hidden)
    flat = mean + std * np.random.default_rng(seed).standard_normal(len(mean))
    provenance = {"made_by": "tests/learning_helpers.py", "seed": seed}
    PolicyNetwork.from_flat(flat, FEATURE_SIZE, hidden, provenance).save(path)
    return path
