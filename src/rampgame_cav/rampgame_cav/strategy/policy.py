"""A learned merging policy as a strategy, inside a safety filter.

Each step a CAV's :class:`PolicyStrategy` *perceives* (the track memory of the game, then the observation vector
of :mod:`rampgame_cav.strategy.features`) and *acts* on an action ``[acceleration, merge request]``: from its
network (``--strategy policy:FILE``) or, during training, from the environment's caller
(:mod:`rampgame_learning.merging_env`), through the same code. The filter around the action is the game's own:

* the acceleration is at most the car-following bound (speed tracking and Eq. 1 behind the own lane's leader),
  clamped to the vehicle's range: the policy may brake or yield, never close in faster than Eq. 1 allows;
* a ramp CAV in the zone changes lanes only when it requests the merge *and* the game's gap test confirms it
  (module 6, with the liveness rules); it signals while it requests and waits;
* an unmerged ramp CAV brakes to stop before the end of the zone as the game's does.

Mainline CAVs never change lanes (the policy has no conflict-avoidance action). V2V: a CAV where merges happen
sends its state (an invitation without costs) to every track in conflict with it (Eq. 2) until module 3
identifies the track as legacy; what is delivered enters the next observation. docs/learning.md has the spaces
and the filter.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from rampgame_cav.strategy.config import StrategyConfig
from rampgame_cav.strategy.conflict import find_conflicts, is_unmerged_ramp, plays_merging_games
from rampgame_cav.strategy.consensus import clamp_acceleration, stop_before_acceleration
from rampgame_cav.strategy.features import FEATURE_SIZE, observation_vector
from rampgame_cav.strategy.game_theory import GameTheoryStrategy
from rampgame_cav.strategy.model import Decision, Detection, EgoState, Geometry, Observation, OutgoingV2V
from rampgame_cav.strategy.network import PolicyNetwork
from rampgame_cav.strategy.players import PlayerKind
from rampgame_wire.enums import V2VKind


@dataclass(slots=True)
class Perception:
    """What a CAV perceived at one step: the observation, its tracks, its vector and the filter's bounds."""

    observation: Observation
    tracks: tuple[Detection, ...]
    vector: np.ndarray
    follow_bound: float    # m/s^2, the car-following bound, clamped
    zone_end_bound: float  # m/s^2, the braking that stops before the end of the zone (+inf: none needed)


def network_action(config: StrategyConfig, network: PolicyNetwork, vector: np.ndarray) -> np.ndarray:
    """The action a network gives for an observation vector: its first output squashed into
    ``[accel_min, accel_max]`` (a logistic), its second clipped to [-1, 1] (> 0: request the merge)."""
    z = network.outputs(vector)
    span = config.accel_max - config.accel_min
    return np.array((config.accel_min + span / (1.0 + math.exp(-float(z[0]))), min(1.0, max(-1.0, float(z[1])))))


class PolicyStrategy(GameTheoryStrategy):
    """A learned policy inside the game's safety filter (a ``MergingStrategy`` when it has a network)."""

    name = "policy"

    def __init__(self, config: StrategyConfig | None = None, network: PolicyNetwork | None = None) -> None:
        super().__init__(config)
        if network is not None:
            check_observation_size(network, "the policy")
            if network.actions != "continuous":
                raise ValueError(f"a PolicyStrategy needs a 'continuous' policy, this one's actions are "
                                 f"{network.actions!r} (a 'moves' policy drives a MovesStrategy)")
        self.network = network

    def decide(self, observation: Observation) -> Decision:
        """Perceive, ask the network, act through the filter."""
        if self.network is None:
            raise ValueError("this PolicyStrategy has no network: give it one, or call perceive() and act()")
        perception = self.perceive(observation)
        return self.act(perception, network_action(self.config, self.network, perception.vector))

    def perceive(self, observation: Observation) -> Perception:
        """Update the track memory and the V2V bookkeeping with this step's inputs; the observation vector."""
        tracks = self.tracked(observation)
        self.observe(observation.step, observation.ego.lane, observation.v2v)
        return self.perception_of(observation, tracks)

    def perception_of(self, observation: Observation, tracks: tuple[Detection, ...]) -> Perception:
        """The perception of this step's ``tracks`` (the track memory's output), changing no state."""
        cfg, ego, geometry = self.config, observation.ego, observation.geometry
        follow = clamp_acceleration(cfg, self._lane_acceleration(ego, tracks, ego.lane))
        zone_end = stop_before_acceleration(cfg, ego.speed, geometry.merge_zone_length - ego.s) \
            if is_unmerged_ramp(ego.lane, ego.s, geometry) else math.inf
        vector = observation_vector(cfg, ego, tracks, observation.v2v, geometry, follow, zone_end)
        return Perception(observation, tracks, vector, follow, zone_end)

    def act(self, perception: Perception, action: np.ndarray) -> Decision:
        """The decision for ``action`` (``[acceleration, merge request]``) through the safety filter."""
        requested, merge = float(action[0]), float(action[1])
        if not (math.isfinite(requested) and math.isfinite(merge)):
            raise ValueError(f"a policy action must be finite, got {list(action)}")
        cfg, observation, tracks = self.config, perception.observation, perception.tracks
        ego, geometry, step = observation.ego, observation.geometry, observation.step
        acceleration = min(clamp_acceleration(cfg, requested), perception.follow_bound)
        target_lane = signal_lane = None
        if is_unmerged_ramp(ego.lane, ego.s, geometry):
            if merge > 0.0:
                acceleration, target_lane, signal_lane = self._merge(step, ego, tracks, geometry, acceleration)
            else:
                self._safe_streak = (None, 0)
                acceleration = min(acceleration, perception.zone_end_bound)
        outgoing = self._share_state(step, ego, tracks, geometry) if plays_merging_games(ego, geometry) else ()
        return Decision(clamp_acceleration(cfg, acceleration), target_lane, outgoing=outgoing,
                        signal_lane=signal_lane)

    def _share_state(self, step: int, ego: EgoState, tracks: tuple[Detection, ...],
                     geometry: Geometry) -> tuple[OutgoingV2V, ...]:
        """An invitation without costs (the channel adds the ego's state) to each track in conflict with the ego
        (Eq. 2) not yet identified as legacy (module 3's timeout: no message back)."""
        outgoing = []
        for d in find_conflicts(self.config, ego, tracks, geometry):
            if self.players.kind(d.track_id, step) != PlayerKind.LEGACY:
                outgoing.append(OutgoingV2V(V2VKind.INVITATION, d.track_id, math.nan, math.nan))
                self.players.record_sent(d.track_id, step, ego.s, math.nan, math.nan)
        return tuple(outgoing)


def check_observation_size(network: PolicyNetwork, what: str) -> None:
    """``ValueError`` unless ``network`` takes this version's observation vector."""
    if network.observation_size != FEATURE_SIZE:
        raise ValueError(f"{what} takes {network.observation_size} observation entries, this version's "
                         f"observation has {FEATURE_SIZE} (docs/learning.md): retrain it")
