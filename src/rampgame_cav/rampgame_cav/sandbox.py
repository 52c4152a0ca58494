"""A kinematic sandbox: try a merging strategy on a few vehicles without SUMO or ROS.

Used by the scenario tests and by benchmarks/conflict_horizon_experiment.py.

Vehicles move on the merge frame with SUMO's Euler update (speed first, then position with
the new speed). CAVs are driven by a strategy; legacy vehicles hold their speed or follow a scripted profile. The radar
is perfect within range on the ego's lane and the adjacent ones (the ramp lane is adjacent
to mainline lane 0); V2V is delivered one step after sending, lossless.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

from rampgame_cav.strategy import (Detection, EgoState, GameRecord, GameTheoryStrategy, Geometry,
                                   MergingStrategy, Observation, Origin, Role, StrategyConfig, V2VMessage)


@dataclass
class Vehicle:
    """A vehicle of the sandbox; a CAV gets a strategy from its world unless given one."""

    vehicle_id: str
    origin: Origin
    lane: int
    s: float
    speed: float
    is_cav: bool
    length: float = 5.0
    acceleration: float = 0.0
    strategy: MergingStrategy | None = None
    role: Role = Role.FREE
    merged_at: float | None = None
    speed_profile: Callable[[float], float] | None = None  # legacy only: speed (m/s) at time t (s)


@dataclass
class World:
    """Vehicles on the merge frame, stepped together; records every game played."""

    vehicles: list[Vehicle]
    config: StrategyConfig = field(default_factory=StrategyConfig)
    geometry: Geometry = field(default_factory=Geometry)
    radar_range: float = 150.0
    step: int = 0
    games: list[tuple[int, str, GameRecord]] = field(default_factory=list)
    _inbox: dict[str, list[V2VMessage]] = field(default_factory=dict)

    def __post_init__(self) -> None:
        for v in self.vehicles:
            if v.is_cav and v.strategy is None:
                v.strategy = GameTheoryStrategy(self.config)

    def by_id(self, vehicle_id: str) -> Vehicle:
        """The vehicle with this id."""
        return next(v for v in self.vehicles if v.vehicle_id == vehicle_id)

    def detections(self, ego: Vehicle) -> tuple[Detection, ...]:
        """What a perfect radar of ``ego`` returns."""
        seen = []
        for other in self.vehicles:
            if other is ego or abs(other.s - ego.s) > self.radar_range:
                continue
            if abs(other.lane - ego.lane) <= 1:  # LANE_RAMP = -1 is beside lane 0
                seen.append(Detection(other.vehicle_id, other.lane, other.s - ego.s, other.speed - ego.speed,
                                      other.length))
        return tuple(seen)

    def advance(self) -> None:
        """One step: every CAV decides on the present state, then everybody moves."""
        dt = self.geometry.step_length
        decisions = {}
        for v in self.vehicles:
            if v.strategy is None:
                continue
            ego = EgoState(v.vehicle_id, v.origin, v.lane, v.s, v.speed, v.acceleration, v.length)
            inbox = tuple(self._inbox.pop(v.vehicle_id, []))
            decisions[v.vehicle_id] = v.strategy.decide(
                Observation(self.step, ego, self.detections(v), inbox, self.geometry))
        for v in self.vehicles:
            decision = decisions.get(v.vehicle_id)
            if decision is None:
                continue
            v.role = decision.role
            for record in decision.games:
                self.games.append((self.step, v.vehicle_id, record))
            for out in decision.outgoing:
                recipient = self.by_id(out.recipient)
                if recipient.is_cav:
                    self._inbox.setdefault(out.recipient, []).append(V2VMessage(
                        out.kind, v.vehicle_id, out.recipient, self.step, v.s, v.speed, v.acceleration,
                        v.length, v.origin, v.lane, out.cost_lead, out.cost_follow))
            v.acceleration = decision.acceleration
            if decision.target_lane is not None:
                v.lane = decision.target_lane
                if v.origin == Origin.RAMP and v.merged_at is None:
                    v.merged_at = v.s
        for v in self.vehicles:
            if v.speed_profile is not None:
                v.speed = v.speed_profile(self.step * dt)
            else:
                v.speed = max(0.0, v.speed + v.acceleration * dt)
            v.s += v.speed * dt
        self.step += 1

    def run(self, seconds: float) -> None:
        """Advance for ``seconds`` of simulated time."""
        for _ in range(round(seconds / self.geometry.step_length)):
            self.advance()

    def min_gap_same_lane(self) -> float:
        """The smallest bumper-to-bumper gap between consecutive vehicles of any lane now."""
        best = float("inf")
        for lane in {v.lane for v in self.vehicles}:
            ordered = sorted((v for v in self.vehicles if v.lane == lane), key=lambda v: v.s)
            for follower, leader in zip(ordered, ordered[1:]):
                best = min(best, leader.s - leader.length - follower.s)
        return best
