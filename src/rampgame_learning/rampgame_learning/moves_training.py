"""``rampgame train --actions moves``: a moves policy cloned from the game, then improved with CMA-ES.

1. **Demonstrations**: the game drives ``demonstration_seeds`` runs at each training penetration; every CAV where
   merges happen writes down its observation vector and the game's move every ``sample_every`` steps
   (:mod:`rampgame_learning.cloning`).
2. **Cloning** with DAgger: a classifier fitted to them (scikit-learn's ``MLPClassifier``), then
   ``dagger_rounds`` times: the clone drives one run per penetration, the game labels the states it reaches, the
   classifier is fitted again on everything gathered. The result is the *clone*, written beside the policy.
3. **Improvement**: CMA-ES (the ``cma`` package, diagonal covariance: linear cost in the ~600 parameters, the
   variant for many parameters and few evaluations) from the clone's parameters; each generation's candidates and
   its mean run the same episodes (common random numbers: ``episode_seeds`` seeds at each penetration) in the
   learning environment with the moves as actions and the shared merge reward; a candidate's fitness is its mean
   episode return (:attr:`~rampgame_learning.training.EpisodeResult.team_reward`).
4. **Selection**: each generation's mean also runs ``selection_seeds`` episodes of their own; the policy shipped
   is the generation mean that scored best there, chosen by the trainer, before any evaluation run.

Every stage runs every training demand (``demands``: both rows of the comparison by default) at every training
penetration. The seeds (:func:`seed_split`): demonstrations from ``DEMONSTRATION_SEED_BASE``, DAgger's runs from
``DAGGER_SEED_BASE``, generation g's episodes from ``TRAINING_SEED_BASE + g * episode_seeds``, the selection's
from ``SELECTION_SEED_BASE``; disjoint from each other and from :data:`EVALUATION_SEEDS` (checked before a
training starts), and written in the policy's provenance. The same settings and ``seed`` give the same two
policies bit for bit, with any number of jobs (one BLAS thread for the fit), and when stopped and resumed from
the checkpoint kept after each stage (:mod:`rampgame_learning.checkpoint`).
"""

from __future__ import annotations

import dataclasses
import multiprocessing
import time
from collections.abc import Callable
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from rampgame_cav.strategy.features import FEATURE_SIZE
from rampgame_cav.strategy.model import Move
from rampgame_cav.strategy.network import PolicyNetwork
from rampgame_learning.checkpoint import Checkpoint
from rampgame_learning.cloning import demonstrate, fit_clone
from rampgame_learning.merging_env import EnvConfig
from rampgame_learning.reward import RewardConfig
from rampgame_learning.training import TRAINING_SEED_BASE, EpisodeResult, run_episode, write_history

DEMONSTRATION_SEED_BASE = 2000
DAGGER_SEED_BASE = 3000
SELECTION_SEED_BASE = 4000
EVALUATION_SEEDS = tuple(range(1, 11))  # the comparison's seeds 1-5 and five more: never trained or selected on
MOVES_EPISODE_DURATION = 120.0  # s of demand per episode: two to three queues at the ramp at 3400 veh/h
MOVES_EPISODE_END_TIME = 300.0  # s: an episode ends here at the latest (a policy that blocks the ramp is cut)
MOVES_DECISION_INTERVAL_STEPS = 25  # 0.5 s at 0.02 s: the peers decide at 1-5 Hz


def _moves_env() -> EnvConfig:
    return EnvConfig(duration=MOVES_EPISODE_DURATION, end_time=MOVES_EPISODE_END_TIME, actions="moves",
                     decision_interval_steps=MOVES_DECISION_INTERVAL_STEPS, reward=RewardConfig(kind="merge"))


@dataclass(frozen=True)
class MovesTrainConfig:
    """The cloning and the search (module docstring)."""

    seed: int = 1
    hidden: tuple[int, ...] = (16,)
    demands: tuple[float, ...] = (2400.0, 3400.0)
    penetrations: tuple[float, ...] = (0.3, 0.7, 1.0)
    demonstration_seeds: int = 2
    dagger_rounds: int = 2
    sample_every: int = 5
    generations: int = 10
    population: int = 8
    episode_seeds: int = 2
    selection_seeds: int = 2
    sigma: float = 0.05           # CMA-ES's initial step size, in the parameters' units
    env: EnvConfig = field(default_factory=_moves_env)

    def __post_init__(self) -> None:
        if self.env.actions != "moves":
            raise ValueError(f"the moves trainer needs an environment with actions='moves', got {self.env.actions!r}")
        counts = {"demonstration_seeds": self.demonstration_seeds, "sample_every": self.sample_every,
                  "generations": self.generations, "episode_seeds": self.episode_seeds,
                  "selection_seeds": self.selection_seeds}
        if self.dagger_rounds < 0 or min(counts.values()) < 1 or self.population < 2:
            raise ValueError(f"need dagger_rounds >= 0, population >= 2 and each of {sorted(counts)} >= 1, got "
                             f"{self.dagger_rounds}, {self.population}, {counts}")
        if not (np.isfinite(self.sigma) and self.sigma > 0):
            raise ValueError(f"sigma must be a finite number > 0, got {self.sigma}")
        if not self.hidden or min(self.hidden) < 1:
            raise ValueError(f"hidden layer widths must be >= 1, got {self.hidden}")
        if not self.penetrations or not all(0.0 < p <= 1.0 for p in self.penetrations):
            raise ValueError(f"training penetrations must be in (0, 1], got {self.penetrations}")
        if not self.demands or not all(np.isfinite(d) and d > 0 for d in self.demands):
            raise ValueError(f"training demands must be finite and > 0 veh/h, got {self.demands}")
        check_disjoint(seed_split(self))

    def envs(self) -> list[EnvConfig]:
        """Every training environment: each demand at each penetration."""
        return [dataclasses.replace(self.env, demand=d, penetration=p) for d in self.demands
                for p in self.penetrations]

    def settings(self) -> dict:
        """The settings as the provenance records them."""
        env = self.env
        return {"seed": self.seed, "hidden": list(self.hidden), "demands": list(self.demands),
                "penetrations": list(self.penetrations),
                "demonstration_seeds": self.demonstration_seeds, "dagger_rounds": self.dagger_rounds,
                "sample_every": self.sample_every, "generations": self.generations, "population": self.population,
                "episode_seeds": self.episode_seeds, "selection_seeds": self.selection_seeds, "sigma": self.sigma,
                "duration": env.duration, "end_time": env.end_time,
                "decision_interval_steps": env.decision_interval_steps, "reward": dataclasses.asdict(env.reward)}


def seed_split(config: MovesTrainConfig) -> dict[str, list[int]]:
    """The traffic seeds of each stage (module docstring), in the order the trainer uses them, and the
    evaluation's: DAgger's round r runs ``dagger[(r - 1) * E:r * E]`` (E environments, in :meth:`envs`' order),
    generation g ``training[g * episode_seeds:(g + 1) * episode_seeds]`` at every environment."""
    environments = len(config.demands) * len(config.penetrations)
    return {"demonstration": [DEMONSTRATION_SEED_BASE + k for k in range(config.demonstration_seeds)],
            "dagger": [DAGGER_SEED_BASE + k for k in range(config.dagger_rounds * environments)],
            "training": [TRAINING_SEED_BASE + k for k in range(config.generations * config.episode_seeds)],
            "selection": [SELECTION_SEED_BASE + k for k in range(config.selection_seeds)],
            "evaluation": list(EVALUATION_SEEDS)}


def check_disjoint(split: dict[str, list[int]]) -> None:
    """ValueError naming two stages that share a seed."""
    names = list(split)
    for i, a in enumerate(names):
        for b in names[i + 1:]:
            shared = sorted(set(split[a]) & set(split[b]))
            if shared:
                raise ValueError(f"the {a} and {b} seeds overlap ({shared[:3]}...): fewer generations, rounds or "
                                 f"seeds per stage")


def _demonstrate(task: tuple[EnvConfig, int, PolicyNetwork | None, int]) -> tuple[np.ndarray, np.ndarray]:
    env, seed, network, sample_every = task
    return demonstrate(env, seed, network, sample_every)


def _evaluate(task: tuple[EnvConfig, np.ndarray, tuple[int, ...], int, int]) -> EpisodeResult:
    env, flat, hidden, interval, seed = task
    return run_episode(env, PolicyNetwork.from_flat(flat, FEATURE_SIZE, hidden, actions="moves",
                                                    decision_interval_steps=interval), seed)


def _fit(vectors: list[np.ndarray], moves: list[np.ndarray], config: MovesTrainConfig) -> tuple[PolicyNetwork, float]:
    from threadpoolctl import threadpool_limits

    with threadpool_limits(limits=1):  # one BLAS thread: the fit's sums in one order, the same bits every time
        return fit_clone(np.concatenate(vectors), np.concatenate(moves), config.hidden, config.seed,
                         config.env.decision_interval_steps)


def clone(config: MovesTrainConfig, pool: ProcessPoolExecutor, progress: Callable[[str], None] = print) \
        -> PolicyNetwork:
    """Steps 1-2 (module docstring): the clone, its demonstrations' counts and accuracy in its provenance."""
    envs, seeds = config.envs(), seed_split(config)
    tasks = [(env, seed, None, config.sample_every) for env in envs for seed in seeds["demonstration"]]
    gathered = list(pool.map(_demonstrate, tasks))
    vectors, moves = [g[0] for g in gathered], [g[1] for g in gathered]
    network, accuracy = _fit(vectors, moves, config)
    rounds = [{"round": 0, "samples": int(sum(len(m) for m in moves)), "accuracy": accuracy}]
    progress(f"cloning: {rounds[0]['samples']} demonstrations of the game, accuracy {accuracy:.3f}")
    for r in range(1, config.dagger_rounds + 1):
        round_seeds = seeds["dagger"][(r - 1) * len(envs):r * len(envs)]
        tasks = [(env, seed, network, config.sample_every) for env, seed in zip(envs, round_seeds)]
        gathered = list(pool.map(_demonstrate, tasks))
        agreement = _agreement(network, gathered)
        vectors += [g[0] for g in gathered]
        moves += [g[1] for g in gathered]
        network, accuracy = _fit(vectors, moves, config)
        rounds.append({"round": r, "samples": int(sum(len(m) for m in moves)), "accuracy": accuracy,
                       "agreement_on_its_own_states": agreement})
        progress(f"DAgger round {r}/{config.dagger_rounds}: the clone chose the game's move in {agreement:.3f} of "
                 f"the states it reached; refitted on {rounds[-1]['samples']}, accuracy {accuracy:.3f}")
    counts = np.bincount(np.concatenate(moves), minlength=len(Move))
    network.provenance.update({"method": "behaviour cloning of the game with DAgger", "rounds": rounds,
                               "moves_demonstrated": {m.name: int(c) for m, c in zip(Move, counts)}})
    return network


def _agreement(network: PolicyNetwork, gathered: list[tuple[np.ndarray, np.ndarray]]) -> float:
    """The share of the gathered states in which the network would choose the game's move (1 when none)."""
    vectors, moves = np.concatenate([g[0] for g in gathered]), np.concatenate([g[1] for g in gathered])
    return float(np.mean(np.argmax(network.outputs(vectors), axis=1) == moves)) if len(moves) else 1.0


def improve(config: MovesTrainConfig, start: PolicyNetwork, pool: ProcessPoolExecutor,
            log_file: Path | None = None, progress: Callable[[str], None] = print,
            checkpoint: Checkpoint | None = None, resumed: dict | None = None) -> PolicyNetwork:
    """Steps 3-4 (module docstring): CMA-ES from ``start``; the generation mean that scored best on the selection
    seeds, the search's history in the provenance. With a ``checkpoint``, the search is saved after each
    generation; ``resumed`` (its state) continues a saved one."""
    import cma

    interval = config.env.decision_interval_steps
    if resumed is not None and "search" in resumed:
        # the search draws its candidates with numpy's global RandomState's randn: pickled with it, that state too
        es, history, means = resumed["search"], list(resumed["history"]), list(resumed["means"])
    else:
        es = cma.CMAEvolutionStrategy(start.flat(), config.sigma, {"popsize": config.population, "seed": config.seed,
                                                                   "CMA_diagonal": True, "verbose": -9})
        history, means = [], []
    envs, split = config.envs(), seed_split(config)
    selection = [(env, seed) for env in envs for seed in split["selection"]]
    for generation in range(len(history), config.generations):
        begin = time.monotonic()
        seeds = split["training"][generation * config.episode_seeds:(generation + 1) * config.episode_seeds]
        candidates = [np.array(es.mean), *es.ask()]
        episodes = [(env, seed) for env in envs for seed in seeds]
        tasks = [(env, c, config.hidden, interval, seed) for c in candidates for env, seed in episodes]
        tasks += [(env, candidates[0], config.hidden, interval, seed) for env, seed in selection]
        results = list(pool.map(_evaluate, tasks))
        per = [results[i * len(episodes):(i + 1) * len(episodes)] for i in range(len(candidates))]
        selected = results[len(candidates) * len(episodes):]
        scores = np.array([np.mean([r.team_reward for r in rs]) for rs in per])
        es.tell(candidates[1:], (-scores[1:]).tolist())
        row = {"generation": generation, "seeds": " ".join(map(str, seeds)), "mean_fitness": float(scores[0]),
               "best_fitness": float(scores[1:].max()), "population_fitness": float(scores[1:].mean()),
               "selection_fitness": float(np.mean([r.team_reward for r in selected])),
               "collisions": sum(r.collisions for rs in [*per, selected] for r in rs), "sigma": float(es.sigma),
               "wall_s": round(time.monotonic() - begin, 1)}
        history.append(row)
        means.append(candidates[0])
        progress(f"generation {generation + 1}/{config.generations}: mean {row['mean_fitness']:.2f} (selection "
                 f"{row['selection_fitness']:.2f}), best {row['best_fitness']:.2f}, population "
                 f"{row['population_fitness']:.2f}, collisions {row['collisions']}, {row['wall_s']:.0f} s")
        if log_file is not None:
            write_history(log_file, history)
        if checkpoint is not None:
            checkpoint.save(clone=start, search=es, history=history, means=means)
    shipped = int(np.argmax([row["selection_fitness"] for row in history]))
    return PolicyNetwork.from_flat(means[shipped], FEATURE_SIZE, config.hidden,
                                   {"method": "CMA-ES (diagonal) from the clone; the generation mean that scored "
                                              "best on the selection seeds", "history": history,
                                    "shipped_generation": shipped, "seeds": split},
                                   actions="moves", decision_interval_steps=interval)


def checkpoint_settings(config: MovesTrainConfig) -> dict:
    """What a checkpoint of this training must match: its settings and the scenario and strategy it trains on."""
    return {**config.settings(), "scenario": dataclasses.asdict(config.env.scenario),
            "strategy": dataclasses.asdict(config.env.strategy)}


def train_moves(config: MovesTrainConfig, jobs: int = 1, log_file: Path | None = None,
                progress: Callable[[str], None] = print, checkpoint_file: Path | None = None
                ) -> tuple[PolicyNetwork, PolicyNetwork]:
    """The clone and the improved policy, each with its provenance (settings, history). With ``checkpoint_file``,
    the state after each stage is kept there and a saved state is resumed (:mod:`rampgame_learning.checkpoint`)."""
    checkpoint = None if checkpoint_file is None else Checkpoint(checkpoint_file, checkpoint_settings(config))
    resumed = None if checkpoint is None else checkpoint.load()
    context = multiprocessing.get_context("spawn")  # a fresh interpreter per worker: one libsumo each
    with ProcessPoolExecutor(max_workers=max(1, jobs), mp_context=context) as pool:
        if resumed is None:
            cloned = clone(config, pool, progress)
            if checkpoint is not None:
                checkpoint.save(clone=cloned)
        else:
            cloned = resumed["clone"]
            progress(f"resumed from {checkpoint_file}: the clone and {len(resumed.get('history', []))} "
                     f"generation(s) of CMA-ES done")
        improved = improve(config, cloned, pool, log_file, progress, checkpoint, resumed)
    settings = config.settings()
    cloned.provenance["settings"] = improved.provenance["settings"] = settings
    improved.provenance["clone"] = {k: cloned.provenance[k] for k in ("method", "rounds", "moves_demonstrated")}
    return cloned, improved
