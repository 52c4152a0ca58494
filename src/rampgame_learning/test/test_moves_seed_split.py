"""The moves trainer's seeds: each stage's its own, none an evaluation seed, every demand at every penetration."""

from __future__ import annotations

import pytest

from rampgame_learning.moves_training import EVALUATION_SEEDS, MovesTrainConfig, check_disjoint, seed_split


def test_the_default_training_keeps_every_stage_apart_and_away_from_the_evaluation_seeds():
    config = MovesTrainConfig()
    split = seed_split(config)
    assert split["evaluation"] == list(range(1, 11)) == list(EVALUATION_SEEDS)
    assert len(split["training"]) == config.generations * config.episode_seeds
    assert len(split["dagger"]) == config.dagger_rounds * 6 and len(split["selection"]) == config.selection_seeds
    seeds = [s for stage in split.values() for s in stage]
    assert len(seeds) == len(set(seeds))  # disjoint


def test_every_demand_runs_at_every_penetration():
    envs = MovesTrainConfig(demands=(2400.0, 3400.0), penetrations=(0.3, 1.0)).envs()
    assert [(e.demand, e.penetration) for e in envs] == [(2400.0, 0.3), (2400.0, 1.0), (3400.0, 0.3), (3400.0, 1.0)]


def test_a_training_whose_stages_would_share_seeds_is_refused():
    # 1600 generations of 2 seeds reach from 1000 into the demonstrations' 2000s
    with pytest.raises(ValueError, match="the demonstration and training seeds overlap"):
        MovesTrainConfig(generations=1600)
    with pytest.raises(ValueError, match="the training and evaluation seeds overlap"):
        check_disjoint({"training": [5, 1001], "evaluation": [1, 5]})
    with pytest.raises(ValueError, match="demands must be finite and > 0"):
        MovesTrainConfig(demands=())
