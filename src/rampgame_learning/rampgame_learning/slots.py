"""A fixed agent set over the merging environment: slots, each driving one CAV at a time (issue 41).

The libraries that vectorise PettingZoo environments (SuperSuit's ``pettingzoo_env_to_vec_env_v1``, the way
Stable-Baselines3 takes one) and RLlib's PettingZoo wrapper expect the same agents at every step of every episode;
:class:`~rampgame_learning.merging_env.MergingEnv`'s agents are the CAVs themselves, which come and go. A
:class:`SlotEnv` gives the policy ``slots`` agents, ``cav_0`` … ``cav_{K-1}``, all present from ``reset()`` to the
episode's end: a CAV that enters takes the lowest free slot, and its slot is free again from the step it leaves.

- An **absent** slot (no CAV in it) observes zeros, its first entry (``present``) 0; its action is ignored and its
  reward is 0. A present slot observes ``[1, the CAV's observation vector]`` and gets the CAV's reward.
- At the episode's end every slot ends: ``truncated`` when the run was cut with CAVs still in it (``end_time``),
  else ``terminated``.
- ``state()`` is every slot's observation in slot order (``state_space``): the input of a centralised critic.
- More CAVs at once than slots is an error naming ``slots`` (the CAV beyond them would have no agent).
"""

from __future__ import annotations

import numpy as np
from gymnasium import spaces
from pettingzoo import ParallelEnv

from rampgame_cav.strategy.model import check_count
from rampgame_learning.merging_env import MergingEnv

DEFAULT_SLOTS = 64  # above the CAVs seen at once on the calibrated road at 3400 veh/h and 100 % CAVs


class SlotEnv(ParallelEnv):
    """``env`` with a fixed agent set of ``slots`` agents (PettingZoo parallel API)."""

    metadata = {"name": "rampgame_merging_slots_v0", "render_modes": []}
    render_mode = None  # nothing to render (the vector wrappers read it)

    def __init__(self, env: MergingEnv, slots: int = DEFAULT_SLOTS) -> None:
        check_count("slots", slots)
        self.env = env
        self.possible_agents = [f"cav_{k}" for k in range(slots)]
        self.agents: list[str] = []
        inner = env.observation_space(None)
        low, high = np.concatenate(([0.0], inner.low)), np.concatenate(([1.0], inner.high))
        self._observation_space = spaces.Box(low, high, dtype=np.float64)
        self._action_space = env.action_space(None)
        self.state_space = spaces.Box(np.tile(low, slots), np.tile(high, slots), dtype=np.float64)
        self._absent = np.zeros(len(low))
        self._vehicle: list[str | None] = [None] * slots  # slot -> the CAV it drives
        self._observations: dict[str, np.ndarray] = {}

    def observation_space(self, agent: str) -> spaces.Box:
        """Every slot's: ``[present, the CAV's observation vector]``."""
        return self._observation_space

    def action_space(self, agent: str) -> spaces.Box:
        """Every slot's: the CAV's action (ignored while the slot is absent)."""
        return self._action_space

    def reset(self, seed: int | None = None, options: dict | None = None) -> tuple[dict, dict]:
        """Start an episode (``seed`` as :meth:`MergingEnv.reset`): every slot an agent, the first CAVs seated."""
        observations, _ = self.env.reset(seed=seed, options=options)
        self._vehicle = [None] * len(self.possible_agents)
        self._seat(self.env.agents)
        self.agents = list(self.possible_agents) if self.env.agents else []
        self._observe(observations)
        return dict(self._observations), {a: {} for a in self.agents}

    def step(self, actions: dict[str, np.ndarray]) -> tuple[dict, dict, dict, dict, dict]:
        """Every present slot's action to its CAV; the CAVs that left free their slots, the new ones take some."""
        if not self.agents:
            raise ValueError("the episode is over (or was never started): call reset()")
        seated = [(slot, vehicle) for slot, vehicle in zip(self.possible_agents, self._vehicle) if vehicle]
        missing = [slot for slot, _ in seated if slot not in actions]
        if missing:
            raise ValueError(f"no action for present slots {missing}")
        observations, rewards, terminations, truncations, _ = self.env.step(
            {vehicle: actions[slot] for slot, vehicle in seated})
        slot_rewards = dict.fromkeys(self.possible_agents, 0.0)
        slot_rewards.update((slot, rewards[vehicle]) for slot, vehicle in seated)
        self._vehicle = [None if v is not None and (terminations[v] or truncations[v]) else v for v in self._vehicle]
        self._seat(self.env.agents)
        self._observe(observations)
        over = not self.env.agents
        cut = over and any(truncations.values())
        ended = {slot: over and not cut for slot in self.possible_agents}
        truncated = {slot: cut for slot in self.possible_agents}
        if over:
            self.agents = []
        return dict(self._observations), slot_rewards, ended, truncated, {a: {} for a in self.possible_agents}

    def state(self) -> np.ndarray:
        """Every slot's current observation, in slot order."""
        return np.concatenate([self._observations[slot] for slot in self.possible_agents])

    def close(self) -> None:
        """End the episode's simulation."""
        self.env.close()
        self.agents = []

    def vehicle_of(self, slot: str) -> str | None:
        """The CAV ``slot`` drives now, or None while it is absent."""
        return self._vehicle[self.possible_agents.index(slot)]

    def _seat(self, vehicles: list[str]) -> None:
        """Give each CAV of ``vehicles`` without a slot the lowest free one."""
        seated = set(self._vehicle)
        for vehicle in vehicles:
            if vehicle in seated:
                continue
            try:
                free = self._vehicle.index(None)
            except ValueError:
                raise ValueError(f"more CAVs at once than the {len(self._vehicle)} slots (slots=...): "
                                 f"{len(vehicles)} in the network") from None
            self._vehicle[free] = vehicle

    def _observe(self, observations: dict[str, np.ndarray]) -> None:
        self._observations = {slot: self._absent.copy() if vehicle is None
                              else np.concatenate(([1.0], observations[vehicle]))
                              for slot, vehicle in zip(self.possible_agents, self._vehicle)}
