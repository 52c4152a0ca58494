"""The learning environment's reward: a documented, configurable sum over a step (no SUMO here).

Two kinds (docs/learning.md, "Reward"), from the simulator's true states after the step. ``own`` (the default):
per CAV,

    r = dt * (w_speed * v / v_desired - w_fuel * fuel(v, a) - w_ttc * max(0, 1 - TTC / TTC_threshold))
        - w_collision * [the CAV collided in this step]

``merge``: one reward shared by every CAV (a team reward), the merge's cost to all traffic around it: over every
vehicle i in the window from ``window_before`` m upstream of the merging zone to ``window_after`` m past its end,
humans included, and the W vehicles waiting at the entries (due but not yet inserted, each losing the step),

    r = -dt * (w_delay * (sum_i max(0, 1 - v_i / v_desired) + W) + w_fuel * sum_i fuel(v_i, a_i)
               + w_ttc * sum_i max(0, 1 - TTC_i / TTC_threshold)) - w_collision * (collisions in this step)

so its return is minus the vehicle-seconds the window's traffic lost against the desired speed, its fuel and its
close calls. ``fuel(v, a)`` is MOVES' passenger-car fuel rate (g/s) of the state's operating mode and TTC the time
to collision with the nearest vehicle ahead in the lane (merge frame; +inf when not closing). The terms are rates
multiplied by the step length, so an episode's return is an integral over simulated seconds.
"""

from __future__ import annotations

import math
from collections.abc import Collection, Sequence
from dataclasses import dataclass

import numpy as np

from rampgame_fuel import FuelModel
from rampgame_wire.records import StepData


REWARD_KINDS = ("own", "merge")


@dataclass(frozen=True)
class RewardConfig:
    """The weights of the reward's terms."""

    speed_weight: float = 1.0       # per second at the desired speed
    desired_speed: float = 20.0     # m/s (Table 3)
    fuel_weight: float = 0.5        # per g/s of fuel
    ttc_weight: float = 1.0         # per second spent at TTC 0
    ttc_threshold: float = 3.0      # s: below this TTC the penalty grows linearly (the 3-second rule, t_h)
    collision_weight: float = 100.0  # once per collision
    kind: str = "own"               # "own": each CAV's; "merge": one shared by all, the window's traffic
    delay_weight: float = 1.0       # merge: per vehicle-second lost against the desired speed
    window_before: float = 100.0    # merge: m upstream of the merging zone's start
    window_after: float = 100.0     # merge: m past the merging zone's end

    def __post_init__(self) -> None:
        if self.kind not in REWARD_KINDS:
            raise ValueError(f"reward.kind must be one of {REWARD_KINDS}, got {self.kind!r}")
        for name in ("speed_weight", "fuel_weight", "ttc_weight", "collision_weight", "delay_weight",
                     "window_before", "window_after"):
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
                 collided: Collection[str], step_length: float, zone_length: float = math.nan,
                 waiting: int = 0) -> dict[str, float]:
    """Each of ``agents``' reward for the step that led to ``data``: its own (0 but the collision term for one that
    left), or with ``kind = "merge"`` the merge's shared reward (``zone_length``: the merging zone's, m; ``waiting``:
    the vehicles due at the entries and not yet inserted)."""
    if config.kind == "merge":
        return dict.fromkeys(agents, merge_reward(config, fuel, data, collided, step_length, zone_length, waiting))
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


def merge_reward(config: RewardConfig, fuel: FuelModel, data: StepData, collided: Collection[str],
                 step_length: float, zone_length: float, waiting: int) -> float:
    """The reward every CAV shares for the step that led to ``data``: minus the window's lost time, fuel and close
    calls over the step, and the collisions' weight (``collided``: the vehicles of this step's collisions, two
    each)."""
    if not (math.isfinite(zone_length) and zone_length > 0):
        raise ValueError(f"the merge reward needs the merging zone's length > 0 m, got {zone_length}")
    near = (data.s >= -config.window_before) & (data.s <= zone_length + config.window_after)
    speed, accel = data.speed[near], data.acceleration[near]
    lost = float(np.maximum(0.0, 1.0 - speed / config.desired_speed).sum()) + waiting
    close = float(np.maximum(0.0, 1.0 - time_to_collision_ahead(data)[near] / config.ttc_threshold).sum())
    rate = config.delay_weight * lost + config.fuel_weight * float(fuel.fuel_rate(speed, accel).sum()) \
        + config.ttc_weight * close
    return -rate * step_length - config.collision_weight * (len(collided) // 2)
