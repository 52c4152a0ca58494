"""``rampgame train``: the cross-entropy method over a small network shared by every CAV, numpy only.

Each generation draws ``population`` parameter vectors around the current mean (the mean itself is the first,
so the search never loses it), runs each on the same episodes (common random numbers: the generation's demand
seeds, one episode per penetration), and moves the mean and the spread to those of the best ``elite`` ones. The
fitness of a candidate is its episodes' reward per CAV-second (:mod:`rampgame_learning.reward`): the speed term
is then the CAVs' time-mean speed over the desired speed, whatever their number. The training seeds start at
``TRAINING_SEED_BASE``, away from the evaluation seeds (1-5). The same ``seed`` and settings give the same policy
bit for bit, with any number of jobs. docs/learning.md has the method, the command and what it made.
"""

from __future__ import annotations

import csv
import dataclasses
import multiprocessing
import time
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from rampgame_learning.merging_env import EnvConfig, MergingEnv
from rampgame_cav.strategy.features import FEATURE_SIZE
from rampgame_cav.strategy.moves import network_move
from rampgame_cav.strategy.network import PolicyNetwork
from rampgame_cav.strategy.policy import network_action

TRAINING_SEED_BASE = 1000  # generation g trains on demand seed TRAINING_SEED_BASE + g (never an evaluation seed)
# the mean starts at a network that requests the strongest acceleration (up to the filter's Eq. 1 bound) and the
# merge everywhere: the filter alone, the game's lane following and gap test without the game
INITIAL_ACCELERATION_LOGIT = 4.0
INITIAL_MERGE_LOGIT = 1.0
TRAINING_DURATION = 60.0  # s of demand per episode: a ramp queue forms at 3400 veh/h within it
# s: an episode ends here at the latest (a candidate that stops its CAVs would otherwise run to bridge.max_time)
TRAINING_END_TIME = 120.0


@dataclass(frozen=True)
class TrainConfig:
    """The cross-entropy search and its episodes."""

    seed: int = 1
    generations: int = 8
    population: int = 10
    elite: int = 3
    initial_std: float = 1.0
    min_std: float = 0.05            # the spread never falls below this (the search keeps exploring)
    hidden: tuple[int, ...] = (8,)
    penetrations: tuple[float, ...] = (0.5, 1.0)
    env: EnvConfig = field(default_factory=lambda: EnvConfig(duration=TRAINING_DURATION, end_time=TRAINING_END_TIME))

    def __post_init__(self) -> None:
        if self.generations < 1 or self.population < 2 or not 1 <= self.elite < self.population:
            raise ValueError(f"need generations >= 1, population >= 2 and 1 <= elite < population, got "
                             f"{self.generations}, {self.population}, {self.elite}")
        if not (self.initial_std > 0 and self.min_std >= 0):
            raise ValueError(f"initial_std must be > 0 and min_std >= 0, got {self.initial_std}, {self.min_std}")
        if not self.hidden or min(self.hidden) < 1:
            raise ValueError(f"hidden layer widths must be >= 1, got {self.hidden}")
        if not self.penetrations or not all(0.0 < p <= 1.0 for p in self.penetrations):
            raise ValueError(f"training penetrations must be in (0, 1], got {self.penetrations}")


@dataclass(frozen=True)
class EpisodeResult:
    """One episode of one candidate."""

    reward: float        # the sum over every CAV and step
    cav_seconds: float   # simulated seconds summed over the CAVs that acted
    collisions: int
    cav_collisions: int
    team_reward: float = 0.0  # the sum over the steps of the acting CAVs' mean reward (the merge reward's return)


def initial_mean(hidden: tuple[int, ...]) -> np.ndarray:
    """The search's starting point: zero weights, output biases that request full acceleration and the merge."""
    network = PolicyNetwork.from_flat(np.zeros(PolicyNetwork.parameter_count(FEATURE_SIZE, hidden)), FEATURE_SIZE,
                                      hidden)
    network.biases[-1][:] = (INITIAL_ACCELERATION_LOGIT, INITIAL_MERGE_LOGIT)
    return network.flat()


def run_episode(env_config: EnvConfig, network: PolicyNetwork, seed: int) -> EpisodeResult:
    """One episode with every CAV driven by ``network`` (through the safety filter; a ``"moves"`` network makes
    the game's moves, ``env_config.actions`` must then be ``"moves"``)."""
    if (network.actions == "moves") != (env_config.actions == "moves"):
        raise ValueError(f"a {network.actions!r} policy cannot act in an environment of {env_config.actions!r} "
                         f"actions")
    env = MergingEnv(env_config)
    reward = cav_seconds = team = 0.0
    try:
        observations, _ = env.reset(seed=seed)
        held = env_config.scenario.bridge.step_length * env_config.decision_interval_steps
        while env.agents:
            acting = env.agents
            if network.actions == "moves":
                actions = {a: int(network_move(network, observations[a])) for a in acting}
            else:
                actions = {a: network_action(env_config.strategy, network, observations[a]) for a in acting}
            cav_seconds += len(actions) * held
            observations, rewards, _, _, _ = env.step(actions)
            reward += sum(rewards.values())
            team += sum(rewards[a] for a in acting) / len(acting)
        counters = env.counters
        return EpisodeResult(reward, cav_seconds, counters.collisions, counters.cav_collisions, team)
    finally:
        env.close()


def _evaluate(task: tuple[EnvConfig, np.ndarray, tuple[int, ...], int]) -> EpisodeResult:
    env_config, flat, hidden, seed = task
    return run_episode(env_config, PolicyNetwork.from_flat(flat, FEATURE_SIZE, hidden), seed)


def fitness(results: list[EpisodeResult]) -> float:
    """Reward per CAV-second over a candidate's episodes."""
    seconds = sum(r.cav_seconds for r in results)
    return sum(r.reward for r in results) / seconds if seconds > 0 else -np.inf


def train(config: TrainConfig, jobs: int = 1, log_file: Path | None = None, progress=print) -> PolicyNetwork:
    """Run the search; the final mean as a network, its provenance (settings, per-generation history) inside."""
    rng = np.random.default_rng(config.seed)
    mean = initial_mean(config.hidden)
    std = np.full_like(mean, config.initial_std)
    history = []
    context = multiprocessing.get_context("spawn")  # a fresh interpreter per worker: one libsumo each
    with ProcessPoolExecutor(max_workers=max(1, jobs), mp_context=context) as pool:
        for generation in range(config.generations):
            start = time.monotonic()
            seed = TRAINING_SEED_BASE + generation
            candidates = mean + std * rng.standard_normal((config.population, len(mean)))
            candidates[0] = mean
            episodes = [dataclasses.replace(config.env, penetration=p) for p in config.penetrations]
            tasks = [(env, c, config.hidden, seed) for c in candidates for env in episodes]
            results = list(pool.map(_evaluate, tasks))
            per_candidate = [results[i * len(episodes):(i + 1) * len(episodes)] for i in range(config.population)]
            scores = np.array([fitness(r) for r in per_candidate])
            elite = np.argsort(-scores, kind="stable")[:config.elite]
            mean = candidates[elite].mean(axis=0)
            std = np.maximum(candidates[elite].std(axis=0), config.min_std)
            row = {"generation": generation, "seed": seed, "mean_fitness": float(scores[0]),
                   "best_fitness": float(scores[elite[0]]), "elite_fitness": float(scores[elite].mean()),
                   "collisions": sum(r.collisions for rs in per_candidate for r in rs),
                   "cav_collisions": sum(r.cav_collisions for rs in per_candidate for r in rs),
                   "mean_std": float(std.mean()), "wall_s": round(time.monotonic() - start, 1)}
            history.append(row)
            progress(f"generation {generation + 1}/{config.generations}: mean {row['mean_fitness']:.4f}, best "
                     f"{row['best_fitness']:.4f}, elite {row['elite_fitness']:.4f}, collisions {row['collisions']}, "
                     f"{row['wall_s']:.0f} s")
            if log_file is not None:
                write_history(log_file, history)
    settings = {"seed": config.seed, "generations": config.generations, "population": config.population,
                "elite": config.elite, "initial_std": config.initial_std, "min_std": config.min_std,
                "hidden": list(config.hidden), "penetrations": list(config.penetrations),
                "demand": config.env.demand, "duration": config.env.duration, "end_time": config.env.end_time,
                "reward": dataclasses.asdict(config.env.reward)}
    return PolicyNetwork.from_flat(mean, FEATURE_SIZE, config.hidden,
                                   {"method": "cross-entropy", "settings": settings, "history": history})


def write_history(path: Path, history: list[dict]) -> None:
    """The per-generation history as a CSV file (rewritten after each generation)."""
    with open(path, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(history[0]))
        writer.writeheader()
        writer.writerows(history)
