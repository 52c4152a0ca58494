"""A merging strategy to copy: IDM car following, and a ramp CAV that merges into a gap of 2 s ahead and 1.5 s behind.

Run it on the platform as any strategy, by import path (this folder on PYTHONPATH)::

    PYTHONPATH=examples rampgame run --mode direct --strategy my_strategy:IdmMerger \\
        --demand 2400 --penetration 0.3 --out results/my_strategy

One instance drives one CAV. Each step it gets an :class:`~rampgame_cav.strategy.Observation` (its own state, its
radar returns, the V2V delivered to it, the map's geometry) and returns a :class:`~rampgame_cav.strategy.Decision`
(an acceleration, a lane to change into or None). It plays no game: it answers no invitation and sends no V2V,
so the game-theory CAVs around it take it for a legacy vehicle. The platform's metrics judge it as any other
(collisions, TTC, zone-end waits); docs/algorithm.md, "Plug in another strategy".
"""

from __future__ import annotations

import math

from rampgame_cav.strategy import LANE_RAMP, Decision, Detection, Observation, StrategyConfig

FRONT_GAP_S = 2.0  # s of the ego's speed to the vehicle it merges behind
REAR_GAP_S = 1.5   # s of the follower's speed from the vehicle it merges ahead of
DELTA = 4.0        # IDM's acceleration exponent
COMFORT_DECEL = 2.0  # m/s^2, IDM's b


class IdmMerger:
    """The Intelligent Driver Model (Treiber et al., 2000) in the ego's lane, a gap-acceptance merge from the ramp."""

    name = "idm_merger"

    def __init__(self, config: StrategyConfig) -> None:
        self.config = config
        self._accepted_steps = 0  # steps in a row the gap in lane 0 was accepted (a radar frame may miss a vehicle)

    def decide(self, observation: Observation) -> Decision:
        """Follow the nearest vehicle ahead in the own lane (the end of the zone too, on the ramp); merge into lane 0
        once the gap there was wide enough ``lane_change_confirm_steps`` steps in a row."""
        ego, geometry = observation.ego, observation.geometry
        ahead = _nearest(observation.detections, ego.lane, ahead=True)
        acceleration = self._idm(ego.speed, ahead.distance - ahead.length if ahead else math.inf,
                                 ahead.range_rate if ahead else 0.0)
        target_lane = None
        if ego.lane == LANE_RAMP and ego.s < geometry.merge_zone_length:
            # the end of the acceleration lane is a standing obstacle until the ego has merged
            acceleration = min(acceleration, self._idm(ego.speed, geometry.merge_zone_length - ego.s, -ego.speed))
            self._accepted_steps = self._accepted_steps + 1 if ego.s >= 0.0 and self._gap_accepted(observation) else 0
            if self._accepted_steps >= self.config.lane_change_confirm_steps:
                target_lane = 0
                leader = _nearest(observation.detections, 0, ahead=True)
                if leader is not None:
                    acceleration = min(acceleration, self._idm(ego.speed, leader.distance - leader.length,
                                                               leader.range_rate))
        clamped = min(self.config.accel_max, max(self.config.accel_min, acceleration))
        return Decision(clamped, target_lane=target_lane)

    def _idm(self, speed: float, gap: float, range_rate: float) -> float:
        """IDM's acceleration at ``speed`` behind a gap of ``gap`` m closing at ``-range_rate`` m/s."""
        cfg = self.config
        free = 1.0 - (speed / cfg.desired_speed) ** DELTA
        if math.isinf(gap):
            return cfg.accel_max * free
        braking = 2.0 * math.sqrt(cfg.accel_max * COMFORT_DECEL)
        wanted = cfg.min_gap + speed * cfg.time_gap - speed * range_rate / braking
        return cfg.accel_max * (free - (max(cfg.min_gap, wanted) / max(gap, 0.1)) ** 2)

    def _gap_accepted(self, observation: Observation) -> bool:
        ego = observation.ego
        ahead = _nearest(observation.detections, 0, ahead=True)
        behind = _nearest(observation.detections, 0, ahead=False)
        front_ok = ahead is None or ahead.distance - ahead.length >= max(self.config.min_gap, FRONT_GAP_S * ego.speed)
        rear_ok = behind is None or -behind.distance - ego.length >= max(
            self.config.min_gap, REAR_GAP_S * max(0.0, ego.speed + behind.range_rate))
        return front_ok and rear_ok


def _nearest(detections: tuple[Detection, ...], lane: int, ahead: bool) -> Detection | None:
    """The nearest return in ``lane`` ahead of the ego's front (``ahead``) or behind it."""
    found = [d for d in detections if d.lane == lane and (d.distance >= 0.0) == ahead]
    return min(found, key=lambda d: abs(d.distance), default=None)
