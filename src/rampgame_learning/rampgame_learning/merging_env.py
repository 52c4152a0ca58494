"""The merging scenario as a PettingZoo ParallelEnv: one agent per active CAV, over direct mode (no DDS).

Each agent is a CAV while it is in the network: it joins at the step it enters and ends (``terminated``) at the
step it leaves; the episode ends when the scenario run does (the demand served and the network empty, or
``end_time``), the CAVs still in it ``truncated``. SUMO drives the humans as in every run; radar, the V2V
channel and the bridge's checks are direct mode's. An agent observes the vector of
:mod:`rampgame_cav.strategy.features` and acts with ``[acceleration m/s^2, merge request]``; its action goes
through :class:`~rampgame_cav.strategy.policy.PolicyStrategy`'s safety filter, the code ``--strategy
policy:FILE`` runs, so a policy trained here drives the same way in a sweep and in the ROS graph. Steps in which
no CAV is active are simulated without returning. Rewards: :mod:`rampgame_learning.reward`. A seed gives the
same episode bit for bit; ``reset()`` without one draws new traffic, as Gymnasium's environments do: the next
seed of a stream started by the last ``reset(seed=...)`` (or by the configuration's seed), so a seeded sequence of
episodes is reproducible and a library's auto-reset does not train on one traffic draw.
"""

from __future__ import annotations

import functools
import shutil
import tempfile
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from gymnasium import spaces
from pettingzoo import ParallelEnv

from rampgame_run.direct import DirectChannel
from rampgame_learning.reward import RewardConfig, step_rewards
from rampgame_run.run_config import RunConfig, cell_scenario
from rampgame_cav.runtime import AgentStep
from rampgame_cav.strategy import Decision, Observation, StrategyConfig
from rampgame_cav.strategy.rows import detections_of, ego_of
from rampgame_cav.strategy.features import FEATURE_SIZE
from rampgame_cav.strategy.model import check_count
from rampgame_cav.strategy.moves import Move, MovesStrategy
from rampgame_cav.strategy.policy import Perception, PolicyStrategy
from rampgame_fuel import FuelModel
from rampgame_wire.records import StepData
from sumo_bridge.demand import departures
from sumo_bridge.scenario import ScenarioConfig

ACTION_KINDS = ("continuous", "moves")
OBSERVATION_BOUND = 3.0  # every entry of the observation vector lies in [-3, 3] (features.py clips them)


@dataclass(frozen=True)
class EnvConfig:
    """An episode: the scenario at one cell of the grid, the CAVs' strategy parameters and the reward."""

    demand: float = 3400.0             # veh/h
    penetration: float = 0.7           # CAV share
    seed: int = 1                      # the first episode's seed when reset() is given none
    duration: float = 120.0            # s of demand
    end_time: float = 0.0              # s; 0: until the network is empty
    scenario: ScenarioConfig = field(default_factory=ScenarioConfig)
    strategy: StrategyConfig = field(default_factory=StrategyConfig)
    reward: RewardConfig = field(default_factory=RewardConfig)
    actions: str = "continuous"        # "continuous": [acceleration, merge request]; "moves": the game's (Move)
    decision_interval_steps: int = 1   # steps an action is held (25: 0.5 s at 0.02 s)

    def __post_init__(self) -> None:
        if self.actions not in ACTION_KINDS:
            raise ValueError(f"actions must be one of {ACTION_KINDS}, got {self.actions!r}")
        check_count("decision_interval_steps", self.decision_interval_steps)

    def scenario_for(self, seed: int) -> ScenarioConfig:
        """The scenario of the episode with ``seed`` (checked as every run's)."""
        scenario = cell_scenario(self.demand, self.penetration, seed, self.duration,
                                 self.scenario.replace("bridge", end_time=self.end_time))
        RunConfig(scenario, Path("."), strategy=self.strategy).validate()
        return scenario


class MergingEnv(ParallelEnv):
    """Cooperative on-ramp merging, one agent per CAV (PettingZoo parallel API)."""

    metadata = {"name": "rampgame_merging_v0", "render_modes": []}

    def __init__(self, config: EnvConfig | None = None, observe: Callable[[StepData], None] | None = None) -> None:
        """``observe`` sees every step's data, as in :func:`~rampgame_run.direct.run_direct` (metrics)."""
        self.config = config or EnvConfig()
        self._observe = observe
        self._fuel = FuelModel.load()
        self._core = None
        self._work_dir: Path | None = None
        self._seeds: np.random.Generator | None = None  # the episode seeds of reset() without a seed
        self.episode_seed: int | None = None            # the running episode's scenario seed
        self._set_possible_agents(self.config.scenario_for(self.config.seed))
        self.agents: list[str] = []
        strategy = self.config.strategy
        self._action_space = spaces.Discrete(len(Move)) if self.config.actions == "moves" else spaces.Box(
            np.array([strategy.accel_min, -1.0]), np.array([strategy.accel_max, 1.0]), dtype=np.float64)
        self._follow_action = np.array([strategy.accel_max, -1.0])  # the filter's car following, no merge request
        self._observation_space = spaces.Box(-OBSERVATION_BOUND, OBSERVATION_BOUND, (FEATURE_SIZE,), np.float64)

    @functools.lru_cache(maxsize=None)
    def observation_space(self, agent: str) -> spaces.Box:
        """Every agent's: the observation vector (docs/learning.md)."""
        return self._observation_space

    @functools.lru_cache(maxsize=None)
    def action_space(self, agent: str) -> spaces.Box | spaces.Discrete:
        """Every agent's: acceleration in the vehicle's range and a merge request in [-1, 1] (> 0: request); with
        ``actions="moves"`` one of the game's moves (:class:`~rampgame_cav.strategy.moves.Move`)."""
        return self._action_space

    def reset(self, seed: int | None = None, options: dict | None = None) -> tuple[dict, dict]:
        """Start an episode at its first step with a CAV: the scenario with ``seed``; without one, the next seed
        drawn from the stream the last ``reset(seed=...)`` started (before any: the configuration's seed, then
        draws from it)."""
        from sumo_bridge.scenario_run import ScenarioRun  # SUMO only once an episode starts

        self.close()
        seed = self._next_seed(seed)
        scenario = self.config.scenario_for(seed)  # checked once
        self._set_possible_agents(scenario)
        self._work_dir = Path(tempfile.mkdtemp(prefix="rampgame_env_"))
        self._core = ScenarioRun(scenario, self._work_dir / "sumo")
        self._channel = DirectChannel(self._core)
        self._strategies: dict[str, PolicyStrategy] = {}
        self._pending: dict[str, Perception] = {}
        self._vectors: dict[str, np.ndarray] = {}
        if self._observe is not None:
            self._observe(self._core.current)
        self._skip_to_an_agent()
        return self._observations(self.agents), {a: {} for a in self.agents}

    def step(self, actions: dict[str, np.ndarray | int]) -> tuple[dict, dict, dict, dict, dict]:
        """Apply every active CAV's action through the filter for ``decision_interval_steps`` steps (held in
        between), then simulate until a CAV must act again (or the end). A CAV that enters within the interval
        follows (``Move.FOLLOW``, or the continuous action's equivalent) until its first action; its first
        reward is 0. Rewards are summed over the interval."""
        core = self._core
        if core is None or not self.agents:
            raise ValueError("the episode is over (or was never started): call reset()")
        missing = [a for a in self.agents if a not in actions]
        if missing:
            raise ValueError(f"no action for active agents {missing}")
        acting = list(self.agents)
        held = {a: self._checked(actions[a]) for a in acting}
        rewards = dict.fromkeys(acting, 0.0)
        for _ in range(self.config.decision_interval_steps):
            self._simulate_step(held, rewards)
            if core.finished or not set(acting) & set(core.current.active_cavs):
                break
        present, finished = set(core.current.active_cavs), core.finished
        terminations = {a: a not in present for a in acting}  # it left the network
        truncations = {a: a in present and finished for a in acting}  # the run ended with it still in it
        joined = [a for a in self.agents if a not in rewards]
        for table, value in ((rewards, 0.0), (terminations, False), (truncations, False)):
            table.update(dict.fromkeys(joined, value))
        observations = self._observations([*acting, *joined])
        for agent in acting:  # an agent that ended has had its last observation
            if terminations[agent] or truncations[agent]:
                del self._vectors[agent]
        return observations, rewards, terminations, truncations, {a: {} for a in observations}

    def close(self) -> None:
        """End the episode's simulation and remove its files."""
        if self._core is not None:
            self._core.close()
            self._core = None
        if self._work_dir is not None:
            shutil.rmtree(self._work_dir, ignore_errors=True)
            self._work_dir = None
        self.agents = []

    @property
    def counters(self):
        """The running episode's health figures (collisions, teleports, ...)."""
        return self._core.counters

    # -- internals ----------------------------------------------------------------------
    def _checked(self, action: np.ndarray | int) -> np.ndarray | Move:
        """An agent's action as its strategy takes it (a move is an integer of ``Move``)."""
        if self.config.actions == "moves":
            if isinstance(action, np.ndarray) and action.shape in ((), (1,)):
                action = action.reshape(()).item()
            if isinstance(action, bool) or not isinstance(action, (int, np.integer)) or action not in iter(Move):
                raise ValueError(f"a move must be one of {[int(m) for m in Move]} ({', '.join(m.name for m in Move)})"
                                 f", got {action!r}")
            return Move(int(action))
        return np.asarray(action)

    def _simulate_step(self, held: dict, rewards: dict[str, float]) -> None:
        """One simulated step: every active CAV acts (``held``'s action, or follows), rewards added for ``held``'s."""
        core = self._core
        data = core.current
        cavs, step = self._rows, data.step
        agents = [AgentStep.stamped(step, cavs, i, self._act(v, held.get(v))) for i, v in enumerate(cavs.vehicle_id)]
        before = self.agents
        self._advance(*self._channel.outputs(step, agents))
        for agent, reward in step_rewards(self.config.reward, self._fuel, core.current, before, core.collided,
                                          self.config.scenario.bridge.step_length,
                                          self._channel.geometry.merge_zone_length, core.waiting()).items():
            if agent in rewards:
                rewards[agent] += reward
        self._skip_to_an_agent()

    def _act(self, vehicle_id: str, action: np.ndarray | Move | None) -> Decision:
        strategy, perception = self._strategies[vehicle_id], self._pending[vehicle_id]
        if self.config.actions == "moves":
            return strategy.act_move(perception, Move.FOLLOW if action is None else action)
        return strategy.act(perception, self._follow_action if action is None else action)

    def _next_seed(self, seed: int | None) -> int:
        if seed is not None:
            self._seeds = np.random.default_rng(int(seed))
            self.episode_seed = int(seed)
        elif self._seeds is None:
            self._seeds = np.random.default_rng(self.config.seed)
            self.episode_seed = self.config.seed
        else:
            self.episode_seed = int(self._seeds.integers(1, 2 ** 31 - 1))
        return self.episode_seed

    def _set_possible_agents(self, scenario: ScenarioConfig) -> None:
        self.possible_agents = [d.vehicle_id for d in departures(scenario.demand, scenario.network.geometry
                                                                 .mainline_lanes) if d.is_cav]

    def _advance(self, commands, declared) -> None:
        self._core.advance(commands, declared)
        if self._observe is not None:
            self._observe(self._core.current)

    def _skip_to_an_agent(self) -> None:
        """Perceive the current step's CAVs; while there are none, simulate on (until the run ends)."""
        core = self._core
        while True:
            data = core.current
            for vehicle_id in data.left:
                self._strategies.pop(vehicle_id, None)
            if core.finished:
                self.agents = []
                return
            cavs, radar, inbox = self._channel.inputs(data)
            if cavs.vehicle_id:
                break
            self._advance([], [])
        self._rows, self._pending = cavs, {}
        geometry, config = self._channel.geometry, self.config.strategy
        for i, vehicle_id in enumerate(cavs.vehicle_id):
            strategy = self._strategies.get(vehicle_id)
            if strategy is None:
                strategy = self._strategies[vehicle_id] = MovesStrategy(config) if self.config.actions == "moves" \
                    else PolicyStrategy(config)
            perception = strategy.perceive(Observation(data.step, ego_of(cavs, i), detections_of(radar, i),
                                                       inbox.get(vehicle_id, ()), geometry))
            self._pending[vehicle_id] = perception
            self._vectors[vehicle_id] = perception.vector
        self.agents = list(cavs.vehicle_id)

    def _observations(self, agents: list[str]) -> dict[str, np.ndarray]:
        """The newest vector of each agent (a CAV that left keeps its last one)."""
        return {a: self._vectors[a] for a in agents}
