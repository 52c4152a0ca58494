"""The fixed agent set over the merging environment: every slot an agent all episode, each CAV in one slot."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from pettingzoo.test import parallel_api_test

from learning_helpers import random_policy
from rampgame_cav.strategy.network import PolicyNetwork
from rampgame_cav.strategy.policy import network_action
from rampgame_learning.merging_env import EnvConfig, MergingEnv
from rampgame_learning.slots import SlotEnv

SHORT = EnvConfig(demand=3400.0, penetration=0.7, seed=3, duration=30.0)
MINUTE = dataclasses.replace(SHORT, duration=60.0)  # long enough for CAVs to leave while others enter


def test_the_slot_environment_passes_pettingzoos_parallel_api_test():
    env = SlotEnv(MergingEnv(dataclasses.replace(SHORT, duration=20.0)), slots=24)
    try:
        parallel_api_test(env, num_cycles=300)
    finally:
        env.close()


def _reference(network: PolicyNetwork) -> list[tuple[dict, float]]:
    """The episode without slots (libsumo runs one simulation per process: before the slots' one), the same
    policy acting: each step's observations and its rewards' sum."""
    env = MergingEnv(MINUTE)
    try:
        observations, _ = env.reset(seed=3)
        steps = []
        while env.agents:
            actions = {v: network_action(SHORT.strategy, network, observations[v]) for v in env.agents}
            current = {v: observations[v] for v in env.agents}
            observations, rewards, _, _, _ = env.step(actions)
            steps.append((current, sum(rewards.values())))
        return steps
    finally:
        env.close()


def test_every_slot_is_an_agent_all_episode_and_each_cav_drives_in_exactly_one(tmp_path):
    network = PolicyNetwork.load(random_policy(tmp_path / "p.npz", seed=3))
    reference = _reference(network)
    env = SlotEnv(MergingEnv(MINUTE), slots=32)
    try:
        observations, _ = env.reset(seed=3)
        slots_of: dict[str, set[str]] = {}
        for inner, inner_reward in reference:
            assert env.agents == env.possible_agents
            seated = {slot: env.vehicle_of(slot) for slot in env.agents if env.vehicle_of(slot)}
            assert sorted(seated.values()) == sorted(inner)  # every CAV seated, once
            for slot, vehicle in seated.items():
                slots_of.setdefault(vehicle, set()).add(slot)
                assert observations[slot][0] == 1.0 and np.array_equal(observations[slot][1:], inner[vehicle])
            for slot in set(env.agents) - set(seated):  # absent: zeros, present flag 0
                assert not observations[slot].any()
            assert np.array_equal(env.state(), np.concatenate([observations[s] for s in env.possible_agents]))
            assert env.state_space.contains(env.state())
            observations, rewards, ended, truncated, _ = env.step(
                {slot: network_action(SHORT.strategy, network, observations[slot][1:]) for slot in seated})
            assert sum(rewards.values()) == pytest.approx(inner_reward, abs=1e-12)
            assert all(rewards[slot] == 0.0 for slot in set(env.possible_agents) - set(seated))
        assert not env.agents
        assert all(ended.values()) and not any(truncated.values())  # the network emptied
        assert len(slots_of) > 10 and all(len(s) == 1 for s in slots_of.values())  # a CAV keeps its slot
        used = set().union(*slots_of.values())
        assert len(used) < len(slots_of), (len(used), len(slots_of))  # freed slots are taken again by later CAVs
    finally:
        env.close()


def test_more_cavs_than_slots_is_an_error_naming_slots():
    env = SlotEnv(MergingEnv(SHORT), slots=2)
    try:
        with pytest.raises(ValueError, match=r"more CAVs at once than the 2 slots \(slots=...\)"):
            observations, _ = env.reset(seed=3)
            while env.agents:
                env.step({a: np.zeros(2) for a in env.agents})
    finally:
        env.close()
    with pytest.raises(ValueError, match="slots must be an integer >= 1"):
        SlotEnv(MergingEnv(SHORT), slots=0)


def test_supersuit_vectorises_the_slot_environment_and_its_auto_reset_draws_new_traffic():
    """The way Stable-Baselines3 takes a PettingZoo environment: SuperSuit's vector env over the slots (one row per
    slot), stepped through an episode's end into the next, which is new traffic."""
    import supersuit

    slots = SlotEnv(MergingEnv(dataclasses.replace(SHORT, duration=10.0)), slots=16)
    vector = supersuit.concat_vec_envs_v1(supersuit.pettingzoo_env_to_vec_env_v1(slots), 1, num_cpus=0,
                                          base_class="gymnasium")
    try:
        observations, _ = vector.reset(seed=3)
        assert observations.shape == (16, slots.observation_space("cav_0").shape[0])
        stepped = vector.vec_envs[0].par_env  # SuperSuit steps a copy of the environment it was given
        seeds, ends = [stepped.env.episode_seed], 0
        while ends < 2:
            actions = np.zeros((16, 2))
            observations, rewards, terminations, truncations, _ = vector.step(actions)
            assert observations.shape == (16, 32) and rewards.shape == (16,)
            if terminations.all() or truncations.all():
                ends += 1
                seeds.append(stepped.env.episode_seed)
            else:
                assert not terminations.any() and not truncations.any()  # the slots end together
        assert seeds[0] == 3 and len(set(seeds)) == 3  # each auto-reset drew a new episode
    finally:
        vector.close()
