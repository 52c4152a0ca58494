"""The game's own moves, chosen by a policy instead of by the game's solution (issue 41).

A :class:`MovesStrategy` perceives as the learned policy does (:class:`~rampgame_cav.strategy.policy.PolicyStrategy`:
the track memory, the observation vector, the filter's bounds) and acts on one of the game's moves, each made with
the game's own code:

* ``FOLLOW``: the lane's car following (speed tracking and Eq. 1); an unmerged ramp CAV asks for no merge and brakes
  to stop before the end of the zone;
* ``YIELD`` / ``LEAD``: against the nearest competitor of module 1 (Eq. 2's conflicts and the CAVs that invited the
  ego), the follower's or the leader's acceleration of that pair's game (modules 4-5's actions, ``_play``), never
  above the car following; without a competitor the car following. An unmerged ramp CAV also seeks its merge
  through module 6 (the gap test, the liveness rules), with a competitor or without, as the game's always does;
* ``MOVE_LEFT``: a lane-0 CAV with a competitor changes into lane 1 once module 2's gap test confirms it; else
  ``FOLLOW``;
* ``MERGE``: an unmerged ramp CAV merges at the car-following acceleration once module 6's gap test confirms it
  (signalling meanwhile); else ``FOLLOW``.

At a stand-off at the end of the zone (``zone_end_standoff``, default on) the move is not made: the CAV makes the
game's own decision, modules 1-6 with the liveness rules, as long as it lasts. A stand-off is the ego, or a CAV
competitor by its fresh V2V state, standing at the end of the zone unmerged
(:func:`~rampgame_cav.strategy.conflict.stands_at_zone_end`): there a stopped CAV's observation repeats, so a
deterministic policy repeats its move, and a move the game would not make (leading a queue that does not open)
holds the ramp for as long as the queue stands (docs/algorithm.md #22).

The zone end's liveness is the game's by construction (``zone_end_takeover``, default on): from the step an unmerged
ramp CAV halts near the end of the zone until it has merged, it makes the game's own decisions with their liveness
rules, whatever the policy chooses, also once it moves again; so does a CAV while a CAV competitor halts there by
the state it shared, and both play the game's cooperative game (docs/algorithm.md #23). Near: its front within
``ZONE_END_REACH`` of the end (where the bridge counts a zone-end wait) plus one place of a standing queue
(``min_gap`` and its length), so that a CAV halted behind a vehicle waiting at the very end is covered too
(:func:`~rampgame_cav.strategy.conflict.halts_near_zone_end`).

The V2V exchange is the game's: an invitation to every competitor not identified as legacy (module 3), with the
ego's costs for the pair it plays, its state only for the others, and the answers to invitations. The move is the
policy's choice every ``interval_steps`` steps and held in between (``choose``: a perception to a move).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from rampgame_cav.strategy.config import StrategyConfig
from rampgame_cav.strategy.conflict import (ZONE_END_REACH, halts_near_zone_end, is_unmerged_ramp,
                                            stands_at_zone_end)
from rampgame_cav.strategy.consensus import clamp_acceleration
from rampgame_cav.strategy.game_theory import Competitor, responses_to_invitations
from rampgame_cav.strategy.model import Decision, EgoState, Geometry, Move, Observation, OutgoingV2V, check_count
from rampgame_cav.strategy.network import PolicyNetwork
from rampgame_cav.strategy.players import PlayerKind
from rampgame_cav.strategy.policy import Perception, PolicyStrategy
from rampgame_wire.enums import Role, V2VKind


MoveChooser = Callable[[Perception], Move]


def network_move(network: PolicyNetwork, vector: np.ndarray) -> Move:
    """The move a ``"moves"`` network chooses for an observation vector: its largest logit (the first of equals)."""
    return Move(int(np.argmax(network.outputs(vector))))


@dataclass(frozen=True)
class NetworkChooser:
    """A ``"moves"`` network as a :data:`MoveChooser`."""

    network: PolicyNetwork

    def __post_init__(self) -> None:
        if self.network.actions != "moves":
            raise ValueError(f"a move chooser needs a 'moves' policy, this one's actions are {self.network.actions!r}")

    def __call__(self, perception: Perception) -> Move:
        return network_move(self.network, perception.vector)


class MovesStrategy(PolicyStrategy):
    """The game's moves, one chosen by ``choose`` every ``interval_steps`` steps (0.5 s at 0.02 s by default)."""

    name = "moves"

    def __init__(self, config: StrategyConfig | None = None, choose: MoveChooser | None = None,
                 interval_steps: int = 25) -> None:
        super().__init__(config)
        check_count("interval_steps", interval_steps)
        self.choose, self.interval_steps = choose, interval_steps
        self._move: tuple[Move, int] | None = None  # the move held and the step it was chosen at
        self._taken_over = False  # halted near the end of the zone and not merged since: the game decides

    def decide(self, observation: Observation) -> Decision:
        """Perceive; at a decision step ask ``choose`` for the move, else hold the last one; make it."""
        if self.choose is None:
            raise ValueError("this MovesStrategy has no chooser: give it one, or call perceive() and act_move()")
        return self.decide_perceived(self.perceive(observation))

    def decide_perceived(self, perception: Perception) -> Decision:
        """:meth:`decide` once this step's inputs are perceived."""
        step = perception.observation.step
        if self._move is None or step - self._move[1] >= self.interval_steps:
            self._move = (Move(self.choose(perception)), step)
        return self.act_move(perception, self._move[0])

    def act_move(self, perception: Perception, move: Move) -> Decision:
        """The decision that makes ``move`` now, with the game's code (module docstring)."""
        cfg, observation, tracks = self.config, perception.observation, perception.tracks
        ego, geometry, step = observation.ego, observation.geometry, observation.step
        competitors = self.competitors(ego, tracks, observation.v2v, geometry)
        if self.game_decides(ego, competitors, step, geometry):
            return self.decide_observed(observation, tracks)
        nearest = min(competitors, key=lambda c: abs(c.s - ego.s), default=None)
        acceleration, role, games, costs = perception.follow_bound, Role.FREE, (), {}
        if move in (Move.YIELD, Move.LEAD) and nearest is not None:
            kind = self.players.kind(nearest.track_id, step)
            record, cost_lead, cost_follow = self._play(
                ego, nearest, kind, self._lead_acceleration(ego, tracks, nearest, perception.follow_bound), step,
                geometry.step_length, geometry.merge_zone_length)
            role = Role.FOLLOWER if move == Move.YIELD else Role.LEADER
            acceleration = min(acceleration, record.acceleration_follow if role == Role.FOLLOWER
                               else record.acceleration_lead)
            games, costs = (dataclasses.replace(record, role=role),), {nearest.track_id: (cost_lead, cost_follow)}
        outgoing = []
        for competitor in competitors:  # the game's invitations: costs for the pair played, the state for others
            if self.players.kind(competitor.track_id, step) != PlayerKind.LEGACY:
                cost_lead, cost_follow = costs.get(competitor.track_id, (math.nan, math.nan))
                outgoing.append(OutgoingV2V(V2VKind.INVITATION, competitor.track_id, cost_lead, cost_follow))
                self.players.record_sent(competitor.track_id, step, ego.s, cost_lead, cost_follow)
        outgoing.extend(responses_to_invitations(observation.v2v, {c.track_id for c in competitors}))
        if move == Move.MOVE_LEFT and competitors:
            avoiding = self._avoidance(step, ego, tracks, geometry, perception.follow_bound)
            if avoiding is not None:
                return Decision(clamp_acceleration(cfg, avoiding), target_lane=1, outgoing=tuple(outgoing))
        target_lane = signal_lane = None
        if is_unmerged_ramp(ego.lane, ego.s, geometry):
            if move in (Move.YIELD, Move.LEAD, Move.MERGE):
                yielding = role == Role.FOLLOWER and nearest.s <= ego.s
                acceleration, target_lane, signal_lane = self._merge(step, ego, tracks, geometry, acceleration,
                                                                     yielding)
            else:
                self._safe_streak = (None, 0)
                acceleration = min(acceleration, perception.zone_end_bound)
        return Decision(clamp_acceleration(cfg, acceleration), target_lane, role, tuple(outgoing), games,
                        signal_lane)

    def game_decides(self, ego: EgoState, competitors: list[Competitor], step: int, geometry: Geometry) -> bool:
        """Whether this step is the game's to decide, not the move's: the ego halted near the end of the zone and
        has not merged since, or a CAV competitor halts there by the fresh state it shared (``zone_end_takeover``);
        a stand-off at the end of the zone (``zone_end_standoff``). Called once a step: it keeps the takeover's
        state."""
        cfg = self.config
        if cfg.zone_end_takeover:
            def halts_near(lane: int, s: float, speed: float, length: float) -> bool:
                return halts_near_zone_end(lane, s, speed, geometry, ZONE_END_REACH + cfg.min_gap + length)

            self._taken_over = is_unmerged_ramp(ego.lane, ego.s, geometry) and (
                self._taken_over or halts_near(ego.lane, ego.s, ego.speed, ego.length))
            if self._taken_over or self._a_competitor_shares(competitors, step, halts_near):
                return True
        return cfg.zone_end_standoff and self.in_zone_end_standoff(ego, competitors, step, geometry)

    def in_zone_end_standoff(self, ego: EgoState, competitors: list[Competitor], step: int,
                             geometry: Geometry) -> bool:
        """Whether the ego, or a competitor by the fresh state it shared over V2V, stands at the end of the zone
        (:func:`~rampgame_cav.strategy.conflict.stands_at_zone_end`; a radar return's speed is too noisy)."""
        cfg = self.config
        if stands_at_zone_end(cfg, ego.lane, ego.s, ego.speed, geometry):
            return True
        return self._a_competitor_shares(
            competitors, step, lambda lane, s, speed, length: stands_at_zone_end(cfg, lane, s, speed, geometry))

    def _a_competitor_shares(self, competitors: list[Competitor], step: int,
                             state_holds: Callable[[int, float, float, float], bool]) -> bool:
        """Whether a competitor's fresh V2V state (lane, s, speed, length) satisfies ``state_holds``."""
        for competitor in competitors:
            shared = self._fresh_state(competitor.track_id, step)
            if shared is not None and state_holds(shared.lane, shared.s, shared.speed, shared.length):
                return True
        return False
