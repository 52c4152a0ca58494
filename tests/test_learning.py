"""The learning bench end to end: the PettingZoo environment, a policy it drives = the same policy as a strategy,
the trainer's reproducibility, and the command's errors."""

from __future__ import annotations

import dataclasses
import functools
import subprocess
import sys

import numpy as np
import pytest
from pettingzoo.test import parallel_api_test

from conftest import REPO
from learning_helpers import random_policy
from rampgame_run.direct import DirectAgents, run_direct
from rampgame_learning.cloning import Demonstrations, Demonstrator
from rampgame_learning.merging_env import EnvConfig, MergingEnv
from rampgame_learning.reward import RewardConfig
from rampgame_learning.training import TrainConfig, run_episode, train
from rampgame_cav.strategy.moves import Move
from rampgame_cav.strategy.network import PolicyNetwork
from rampgame_cav.strategy.policy import network_action
from rampgame_fuel import FuelModel
from sumo_bridge.metrics import MetricsCollector
from sumo_bridge.scenario_run import ScenarioRun

SHORT = EnvConfig(demand=3400.0, penetration=0.7, seed=3, duration=30.0)


def _episode(env: MergingEnv, network: PolicyNetwork, seed: int) -> tuple[list, list, set]:
    """Every step's observations and rewards with ``network`` acting, and every agent that acted."""
    observations, _ = env.reset(seed=seed)
    seen, steps_obs, steps_rewards = set(), [], []
    while env.agents:
        seen.update(env.agents)
        actions = {a: network_action(env.config.strategy, network, observations[a]) for a in env.agents}
        observations, rewards, terminations, truncations, _ = env.step(actions)
        steps_obs.append({a: v.tolist() for a, v in observations.items()})
        steps_rewards.append(rewards)
        assert set(rewards) == set(terminations) == set(truncations) == set(observations)
    assert seen <= set(env.possible_agents)
    return steps_obs, steps_rewards, seen


def test_the_environment_passes_pettingzoos_parallel_api_test():
    env = MergingEnv(dataclasses.replace(SHORT, duration=20.0))
    try:
        parallel_api_test(env, num_cycles=400)
    finally:
        env.close()


def test_a_seeded_episode_run_twice_is_identical_and_another_seed_differs(tmp_path):
    network = PolicyNetwork.load(random_policy(tmp_path / "p.npz", seed=3))
    env = MergingEnv(SHORT)
    try:
        first, second, other = (_episode(env, network, seed) for seed in (3, 3, 4))
    finally:
        env.close()
    assert first[0] == second[0] and first[1] == second[1]
    assert first[1] != other[1]
    assert len(first[2]) > 10
    # every observation is inside the declared space
    space = env.observation_space(next(iter(first[2])))
    assert all(space.contains(np.array(v)) for step in first[0] for v in step.values())


def test_reset_without_a_seed_draws_new_traffic_from_a_reproducible_stream():
    short = dataclasses.replace(SHORT, duration=10.0)
    runs = []
    for first in (None, short.seed):  # a new environment's first reset() is reset(seed=config.seed)
        env = MergingEnv(short)
        try:
            episodes = []
            for k in range(3):
                observations, _ = env.reset(seed=first if k == 0 else None)
                episodes.append((env.episode_seed, sorted(env.possible_agents),
                                 {a: v.tolist() for a, v in observations.items()}))
        finally:
            env.close()
        runs.append(episodes)
    assert runs[0] == runs[1]
    seeds = [seed for seed, _, _ in runs[0]]
    assert seeds[0] == short.seed and len(set(seeds)) == 3
    assert len({str(traffic) for _, traffic, _ in runs[0]}) == 3  # each episode its own demand


def test_with_the_merge_reward_every_cav_gets_the_same_cost_of_the_windows_traffic():
    env = MergingEnv(dataclasses.replace(SHORT, duration=15.0, reward=RewardConfig(kind="merge")))
    try:
        env.reset(seed=3)
        shared = []
        while env.agents:
            acted = list(env.agents)  # (an agent that joins in the step gets 0, as with the own reward)
            _, rewards, _, _, _ = env.step({a: np.array([0.0, -1.0]) for a in acted})
            assert len({rewards[a] for a in acted}) == 1
            shared.append(rewards[acted[0]])
    finally:
        env.close()
    assert all(r <= 0.0 for r in shared) and min(shared) < 0.0  # a cost: lost time, fuel, close calls


MOVES = dataclasses.replace(SHORT, duration=20.0, actions="moves", decision_interval_steps=25)


def test_the_moves_environment_passes_pettingzoos_parallel_api_test():
    env = MergingEnv(MOVES)
    try:
        parallel_api_test(env, num_cycles=200)
    finally:
        env.close()


def test_a_move_is_held_for_the_decision_interval_and_the_moves_change_the_traffic():
    def episode(move: Move) -> tuple[list[int], float]:
        steps = []
        env = MergingEnv(MOVES, observe=lambda data: steps.append(data.step))
        try:
            env.reset(seed=3)
            returned, total = [], 0.0
            while env.agents:
                returned.append(steps[-1])
                total += sum(env.step({a: int(move) for a in env.agents})[1].values())
        finally:
            env.close()
        return [b - a for a, b in zip(returned, returned[1:])], total

    follow, merge = episode(Move.FOLLOW), episode(Move.MERGE)
    assert follow[0].count(25) > 0.8 * len(follow[0])  # every 25 steps (more only where no CAV was active)
    assert all(gap >= 25 for gap in follow[0][:-1])
    assert follow[1] != merge[1]  # ramp CAVs that never ask to merge wait at the zone end


def test_a_move_that_is_not_one_is_refused_by_name():
    env = MergingEnv(MOVES)
    try:
        env.reset(seed=3)
        with pytest.raises(ValueError, match=r"a move must be one of \[0, 1, 2, 3, 4\] \(FOLLOW, YIELD"):
            env.step({a: 7 for a in env.agents})
        with pytest.raises(ValueError, match="a move must be one of"):
            env.step({a: 1.5 for a in env.agents})
    finally:
        env.close()
    with pytest.raises(ValueError, match="actions must be one of"):
        EnvConfig(actions="discrete")
    with pytest.raises(ValueError, match="decision_interval_steps must be an integer >= 1"):
        EnvConfig(decision_interval_steps=0)


def test_agents_join_when_their_cav_enters_and_end_when_it_leaves(tmp_path):
    network = PolicyNetwork.load(random_policy(tmp_path / "p.npz", seed=3))
    env = MergingEnv(SHORT)
    terminated, joined = set(), set()
    try:
        observations, _ = env.reset()
        alive = set(env.agents)
        while env.agents:
            actions = {a: network_action(env.config.strategy, network, observations[a]) for a in env.agents}
            observations, _, terminations, truncations, _ = env.step(actions)
            joined |= set(env.agents) - alive
            terminated |= {a for a, done in terminations.items() if done}
            assert not (set(env.agents) & terminated), "an agent came back after it ended"
            alive = set(env.agents)
        assert terminated and joined
        assert all(not truncations[a] for a in truncations)  # the network emptied: nobody was cut off
        assert env.counters.arrived == env.counters.inserted
    finally:
        env.close()
    with pytest.raises(ValueError, match="episode is over"):
        env.step({})


def test_an_agent_without_an_action_is_an_error():
    env = MergingEnv(SHORT)
    try:
        env.reset()
        with pytest.raises(ValueError, match="no action for active agents"):
            env.step({})
        with pytest.raises(ValueError, match="must be finite"):
            env.step({a: np.array([np.nan, 1.0]) for a in env.agents})
    finally:
        env.close()


def test_a_policy_driving_the_environment_equals_the_same_policy_as_a_strategy(tmp_path):
    """The environment runs the policy strategy's own code: its episode is direct mode's run, metric for metric."""
    path = random_policy(tmp_path / "p.npz", seed=5)
    network = PolicyNetwork.load(path)
    scenario = SHORT.scenario_for(SHORT.seed)
    collected = []
    for name in ("env", "direct"):
        collector = MetricsCollector(scenario.bridge.step_length, 89.0)
        if name == "env":
            env = MergingEnv(SHORT, observe=collector.observe_data)
            try:
                _episode(env, network, SHORT.seed)
                counters = vars(env.counters).copy()
            finally:
                env.close()
        else:
            core = ScenarioRun(scenario, tmp_path / "direct")
            try:
                run_direct(core, DirectAgents(core, f"policy:{path}"), collector.observe_data)
                counters = vars(core.counters).copy()
            finally:
                core.close()
        collected.append((collector.result(FuelModel.load()), counters))
    assert collected[0] == collected[1]
    assert collected[0][1]["controlled_steps"] > 1000


def test_run_episode_reports_the_reward_per_cav_second_of_its_rewards(tmp_path):
    network = PolicyNetwork.load(random_policy(tmp_path / "p.npz", seed=3))
    result = run_episode(SHORT, network, 3)
    env = MergingEnv(SHORT)
    try:
        _, rewards, _ = _episode(env, network, 3)
    finally:
        env.close()
    assert result.reward == pytest.approx(sum(sum(r.values()) for r in rewards), rel=1e-12)
    assert result.cav_seconds > 0 and result.collisions == 0


def test_training_is_reproducible_from_its_seed_with_any_number_of_jobs():
    config = TrainConfig(seed=4, generations=2, population=3, elite=1, penetrations=(1.0,),
                         env=dataclasses.replace(SHORT, duration=10.0, end_time=30.0))
    one, two = train(config, jobs=1, progress=lambda _: None), train(config, jobs=2, progress=lambda _: None)
    assert np.array_equal(one.flat(), two.flat())
    history = one.provenance["history"]
    assert [h["generation"] for h in history] == [0, 1] and all(np.isfinite(h["best_fitness"]) for h in history)
    # the elite is the best: the mean's fitness can never beat the best candidate's
    assert all(h["best_fitness"] >= h["mean_fitness"] for h in history)


def _cli(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "rampgame_bringup.cli", *args], capture_output=True, text=True,
                          timeout=300, cwd=REPO)


def test_bad_policy_input_is_exit_2_with_the_reason(tmp_path):
    common = ["run", "--demand", "2400", "--penetration", "0.5", "--duration", "10", "--mode", "direct"]
    missing = _cli(*common, "--strategy", f"policy:{tmp_path / 'none.npz'}", "--out", str(tmp_path / "a"))
    assert missing.returncode == 2 and "does not exist" in missing.stderr
    (tmp_path / "bad.npz").write_text("not a policy")
    bad = _cli(*common, "--strategy", f"policy:{tmp_path / 'bad.npz'}", "--out", str(tmp_path / "b"))
    assert bad.returncode == 2 and "not a numpy .npz archive" in bad.stderr
    small = PolicyNetwork.from_flat(np.zeros(PolicyNetwork.parameter_count(5, (3,))), 5, (3,))
    small.save(tmp_path / "small.npz")
    wrong = _cli(*common, "--strategy", f"policy:{tmp_path / 'small.npz'}", "--out", str(tmp_path / "c"))
    assert wrong.returncode == 2 and "takes 5 observation entries" in wrong.stderr
    assert not (tmp_path / "a").exists() and not (tmp_path / "c").exists()
    train_out = _cli("train", "--out", str(tmp_path / "p.txt"))
    assert train_out.returncode == 2 and ".npz" in train_out.stderr
    elite = _cli("train", "--out", str(tmp_path / "p.npz"), "--population", "3", "--elite", "3")
    assert elite.returncode == 2 and "elite < population" in elite.stderr


def test_a_sweep_puts_a_policy_beside_a_builtin_strategy(tmp_path):
    policy = random_policy(tmp_path / "merge.npz", seed=3)
    result = _cli("sweep", "--demands", "3400", "--penetrations", "0,1", "--duration", "10", "--mode", "direct",
                  "--strategies", f"fifo,policy:{policy}", "--jobs", "2", "--out", str(tmp_path / "sweep"))
    assert result.returncode == 0, result.stderr
    runs = tmp_path / "sweep" / "runs"
    assert {p.name for p in runs.iterdir()} == {"no_cavs", "fifo", "policy-merge"}
    assert (runs / "policy-merge" / "d3400_p1_s1" / "metrics.json").exists()
    rows = (tmp_path / "sweep" / "results.csv").read_text()
    assert f"policy:{policy}" in rows and "Strategies side by side" in (tmp_path / "sweep" / "report.md").read_text()


def test_the_demonstrator_in_direct_mode_gives_the_games_run_metric_for_metric(tmp_path):
    """Cloning's demonstrations come from the game's own runs: the demonstrator changes nothing of them."""
    scenario = SHORT.scenario_for(SHORT.seed)
    sink = Demonstrations([], [])
    collected = []
    for name, strategy in (("game", "game_theory"), ("shown", functools.partial(Demonstrator, sink=sink))):
        collector = MetricsCollector(scenario.bridge.step_length, 89.0)
        core = ScenarioRun(scenario, tmp_path / name)
        try:
            run_direct(core, DirectAgents(core, strategy, SHORT.strategy, batched=False), collector.observe_data)
            collected.append((collector.result(FuelModel.load()), vars(core.counters).copy()))
        finally:
            core.close()
    assert collected[0] == collected[1]
    vectors, moves = sink.arrays()
    assert len(moves) > 100 and set(np.unique(moves)) >= {Move.YIELD, Move.LEAD, Move.MERGE}


def test_training_the_moves_is_reproducible_with_any_jobs_and_resumed_and_writes_the_clone_beside_it(tmp_path):
    tiny = ["train", "--actions", "moves", "--demands", "3400", "--penetrations", "0.7", "--demonstration-seeds", "1",
            "--dagger-rounds", "1", "--population", "2", "--episode-seeds", "1", "--selection-seeds", "1",
            "--duration", "20", "--end-time", "40", "--hidden", "4"]
    # "1": one generation, then continued from its checkpoint to two; "2": two at once, with two jobs
    for jobs, generations in (("1", "1"), ("1", "2"), ("2", "2")):
        result = _cli(*tiny, "--generations", generations, "--jobs", jobs, "--out", str(tmp_path / jobs / "m.npz"))
        assert result.returncode == 0, result.stderr
        assert ("resumed from" in result.stdout) == ((jobs, generations) == ("1", "2"))
    one, two = (PolicyNetwork.load(tmp_path / jobs / "m.npz") for jobs in ("1", "2"))
    clone_one, clone_two = (PolicyNetwork.load(tmp_path / jobs / "m_clone.npz") for jobs in ("1", "2"))
    assert np.array_equal(one.flat(), two.flat()) and np.array_equal(clone_one.flat(), clone_two.flat())
    assert one.actions == clone_one.actions == "moves" and one.decision_interval_steps == 25
    # generation 0's mean is the clone; CMA-ES moved generation 1's away from it
    assert np.array_equal(one.flat(), clone_one.flat()) == (one.provenance["shipped_generation"] == 0)
    assert one.provenance["command"].startswith("rampgame train --actions moves") and "--sigma 0.05" in \
        one.provenance["command"]
    assert [r["round"] for r in one.provenance["clone"]["rounds"]] == [0, 1]
    # the seeds of every stage in the provenance, the shipped generation chosen on the selection seeds
    assert one.provenance["seeds"] == {"demonstration": [2000], "dagger": [3000], "training": [1000, 1001],
                                       "selection": [4000], "evaluation": list(range(1, 11))}
    history = one.provenance["history"]
    assert one.provenance["shipped_generation"] == max(range(2), key=lambda g: history[g]["selection_fitness"])
    assert "--demands 3400" in one.provenance["command"] and "--selection-seeds 1" in one.provenance["command"]
    assert len(one.provenance["history"]) == 2 and len((tmp_path / "1" / "m.csv").read_text().splitlines()) == 3
    other = _cli(*tiny, "--generations", "2", "--sigma", "0.1", "--out", str(tmp_path / "1" / "m.npz"))
    assert other.returncode == 2 and "other settings (sigma: 0.05 there, 0.1 here)" in other.stderr
    run = _cli("run", "--demand", "3400", "--penetration", "0.7", "--duration", "10", "--mode", "direct",
               "--strategy", f"policy:{tmp_path / '1' / 'm_clone.npz'}", "--out", str(tmp_path / "run"))
    assert run.returncode == 0, run.stderr
    wrong = _cli("train", "--actions", "moves", "--elite", "2", "--demand", "2400", "--out", str(tmp_path / "x.npz"))
    assert wrong.returncode == 2 and "not an option of --actions moves: --elite, --demand" in wrong.stderr
