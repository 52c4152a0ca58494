"""The learning environment's reward: a documented, configurable sum over each CAV's step (no SUMO here).

Per CAV and step, from the simulator's true states after the step (docs/learning.md, "Reward"):

    r = dt * (w_speed * v / v_desired - w_fuel * fuel(v, a) - w_ttc * max(0, 1 - TTC / TTC_threshold))
        - w_collision * [the CAV collided in this step]

with ``fuel(v, a)`` MOVES' passenger-car fuel rate (g/s) of the state's operating mode and TTC the time to
collision with the nearest vehicle ahead in the CAV's lane (merge frame; +inf when not closing). The terms are
rates multiplied by the step length, so an episode's return is an integral over simulated seconds.
"""

from __future__ import annotations

from collections.abc import Collection, Sequence
from dataclasses import dataclass

import numpy as np

from rampgame_fuel import FuelModel
from rampgame_wire.records import StepData


@dataclass(frozen=True)
class RewardConfig:
    """The weights of the reward's terms."""

    speed_weight: float = 1.0       # per second at the desired speed
    desired_speed: float = 20.0     # m/s (Table 3)
    fuel_weight: float = 0.5        # per g/s of fuel
    ttc_weight: float = 1.0         # per second spent at TTC 0
    ttc_threshold: float = 3.0      # s: below this TTC the penalty grows linearly (the 3-second rule, t_h)
    collision_weight: float = 100.0  # once per collision

    def __post_init__(self) -> None:
        for name in ("speed_weight", "fuel_weight", "ttc_weight", "collision_weight"):
            value = getattr(self, name)
            if not (np.isfinite(value) and value >= 0):
                raise ValueError(f"reward.{name} must be a finite number >= 0, got {value}")
        for name in ("desired_speed", "ttc_threshold"):
            value = getattr(self, name)
            if not (np.isfinite(value) and value > 0):
                raise ValueError(f"reward.{name} must be a finite number > 0, got {value}")


def time_to_collision_ahead(data: StepData) -> np.ndarray:
    """Each vehicle's TTC (s) with the nearest vehicle ahead in its lane: bumper gap over closing speed;
    +inf without a leader or when not closing, 0 for an overlap."""
    n = len(data.ids)
    ttc = np.full(n, np.inf)
    if n < 2:
        return ttc
    order = np.lexsort((data.s, data.lane))
    follower, leader = order[:-1], order[1:]
    same = data.lane[follower] == data.lane[leader]
    follower, leader = follower[same], leader[same]
    gap = data.s[leader] - data.length[leader] - data.s[follower]
    closing = data.speed[follower] - data.speed[leader]
    with np.errstate(divide="ignore", invalid="ignore"):
        value = np.where(gap <= 0, 0.0, np.where(closing > 0, gap / closing, np.inf))
    ttc[follower] = value
    return ttc


def step_rewards(config: RewardConfig, fuel: FuelModel, data: StepData, agents: Sequence[str],
                 collided: Collection[str], step_length: float) -> dict[str, float]:
    """Each of ``agents``' reward for the step that led to ``data`` (0 but the collision term for one that left)."""
    index = data.index
    present = [a for a in agents if a in index]
    rows = np.array([index[a] for a in present], dtype=np.int64)
    speed, accel = data.speed[rows], data.acceleration[rows]
    ttc = time_to_collision_ahead(data)[rows]
    rate = (config.speed_weight * speed / config.desired_speed - config.fuel_weight * fuel.fuel_rate(speed, accel)
            - config.ttc_weight * np.maximum(0.0, 1.0 - ttc / config.ttc_threshold))
    rewards = dict.fromkeys(agents, 0.0)
    rewards.update(zip(present, (rate * step_length).tolist()))
    for agent in agents:
        if agent in collided:
            rewards[agent] -= config.collision_weight
    return rewards
