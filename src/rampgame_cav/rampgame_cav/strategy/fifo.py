"""A second merging strategy for contrast: first in, first out by virtual platooning (no game, no V2V).

The classic virtual-vehicle merge (A. Uno, T. Sakaguchi, S. Tsugawa, "A merging control algorithm
based on inter-vehicle communication", IEEE ITSC 1999, pp. 783-787; surveyed in J. Rios-Torres,
A. A. Malikopoulos, "A survey on the coordination of connected and automated vehicles at
intersections and merging at highway on-ramps", IEEE T-ITS 18(5), 2017): ramp and mainline
vehicles are mapped onto one axis by their distance to the merge point (the merge frame's ``s``
already is that projection, Figure 2 of the paper) and ordered by their projected arrival there:
``-s / v`` at the present speed upstream of it, and by position once past it (those arrived first).
Each CAV where merges happen follows, with the consensus law of Eq. 1, the nearest vehicle of the
other merging lane that arrives before it (its *virtual leader*), as well as its own lane's
leader. Only the merging order differs from the game-theory strategy (modules 3-5); the rest is
:class:`GameTheoryStrategy`'s: perception (track memory), conflict prediction (Eq. 2) and conflict
avoidance (a right-lane CAV with a conflict moves to the left lane when that is safe, module 2),
car following, the ramp CAV's merge with its gap test, zone-end braking and signal (module 6). No
V2V is sent or answered: the order needs none.
"""

from __future__ import annotations

from rampgame_cav.strategy.conflict import find_conflicts, is_game_pair, plays_merging_games
from rampgame_cav.strategy.consensus import clamp_acceleration, consensus_acceleration
from rampgame_cav.strategy.model import Decision, Detection, EgoState, Geometry, Observation
from rampgame_cav.strategy.game_theory import GameTheoryStrategy
from rampgame_wire.enums import Role


def arrival_key(s: float, speed: float, speed_floor: float) -> float:
    """The FIFO order, smaller first: upstream of the merge point (s = 0) the projected time to reach it at
    the present speed (s, > 0), past it minus the distance beyond it (m, <= 0: arrived, the furthest first;
    a slow vehicle in the zone must not come before one already alongside it)."""
    return -s / max(speed, speed_floor) if s < 0 else -s


def virtual_leader(ego: EgoState, detections: tuple[Detection, ...], geometry: Geometry,
                   speed_floor: float) -> Detection | None:
    """The vehicle of the other merging lane that arrives at the merge point just before the ego, if any."""
    own = arrival_key(ego.s, ego.speed, speed_floor)
    best, best_key = None, None
    for d in detections:
        s, speed = ego.s + d.distance, max(0.0, ego.speed + d.range_rate)
        if not is_game_pair(ego, d.lane, s, geometry):
            continue
        key = arrival_key(s, speed, speed_floor)
        if (key, d.track_id) < (own, ego.vehicle_id) and (best_key is None or (key, d.track_id) > best_key):
            best, best_key = d, (key, d.track_id)
    return best


class FifoStrategy(GameTheoryStrategy):
    """First in, first out: each CAV follows its virtual leader of the other merging lane (a ``MergingStrategy``)."""

    name = "fifo"

    def decide_tracked(self, observation: Observation, detections: tuple[Detection, ...]) -> Decision:
        """Avoid a conflict by a lane change if possible (module 2), else follow the own lane's leader and the
        virtual leader; merge when the gap is safe (module 6)."""
        cfg, ego, geometry, step = self.config, observation.ego, observation.geometry, observation.step
        self.observe(step, ego.lane, observation.v2v)
        acceleration = self._lane_acceleration(ego, detections, ego.lane)
        role = Role.FREE
        if plays_merging_games(ego, geometry):
            avoiding = self._avoidance(step, ego, detections, geometry, acceleration) \
                if find_conflicts(cfg, ego, detections, geometry) else None
            if avoiding is not None:
                return Decision(clamp_acceleration(cfg, avoiding), target_lane=1)
            leader = virtual_leader(ego, detections, geometry, cfg.speed_floor)
            role = Role.LEADER
            if leader is not None:
                role = Role.FOLLOWER
                acceleration = min(acceleration, consensus_acceleration(
                    cfg, ego.s, ego.speed, ego.s + leader.distance, max(0.0, ego.speed + leader.range_rate),
                    leader.length))
        yielding = role == Role.FOLLOWER and leader.distance <= 0  # its virtual leader is the vehicle signalled to
        acceleration, target_lane, signal_lane = self._merge(step, ego, detections, geometry, acceleration, yielding)
        return Decision(clamp_acceleration(cfg, acceleration), target_lane, role, signal_lane=signal_lane)
