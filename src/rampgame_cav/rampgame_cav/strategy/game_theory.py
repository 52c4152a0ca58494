"""The game-theory merging strategy: the six modules of the paper's Figure 1 in one ``decide``.

One :class:`GameTheoryStrategy` per CAV; it keeps that vehicle's V2V memory between steps
and reads nothing but the :class:`~rampgame_cav.strategy.model.Observation` it is given.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from rampgame_cav.strategy.config import StrategyConfig
from rampgame_cav.strategy.conflict import find_conflicts, is_game_pair, is_unmerged_ramp, plays_merging_games
from rampgame_cav.strategy.consensus import (clamp_acceleration, consensus_acceleration,
                                             speed_tracking_acceleration, stop_before_acceleration)
from rampgame_cav.strategy.costs import (cost_mainline, cost_ramp, eco, mobility, passenger_car, predicted,
                                         predicted_fuel, risk_1, risk_d2e)
from rampgame_cav.strategy.game import UNREACHABLE_COST, solve_cooperative, solve_non_cooperative
from rampgame_cav.strategy.lanes import (fits_behind, is_clear_of_entry, is_lane_change_safe, leader_ahead_of,
                                         neighbours)
from rampgame_cav.strategy.model import (Decision, Detection, EgoState, GameRecord, Geometry, Observation,
                                         OutgoingV2V, V2VMessage)
from rampgame_cav.strategy.players import PlayerKind, PlayerRegistry
from rampgame_cav.strategy.tracking import TrackMemory
from rampgame_wire.enums import LANE_RAMP, GameType, Role, V2VKind

NAN = math.nan


@dataclass(slots=True)
class Competitor:
    """A competitor's state as the ego knows it now."""

    track_id: str
    lane: int
    s: float             # m
    speed: float         # m/s
    acceleration: float  # m/s^2 (0 when unknown: radar measures no acceleration)
    length: float        # m


class GameTheoryStrategy:
    """The paper's decentralized strategy for one CAV (a ``MergingStrategy``)."""

    name = "game_theory"

    def __init__(self, config: StrategyConfig | None = None) -> None:
        self.config = config or StrategyConfig()
        self.players = PlayerRegistry(self.config.identification_timeout_steps,
                                      self.config.cooperative_info_max_age_steps)
        self.tracks: TrackMemory | None = None
        self._lane: int | None = None           # the ego's lane at the previous step
        self._last_lane_change = -(10 ** 9)     # step of the ego's last lane change
        self._safe_streak = (None, 0)           # (target lane, steps in a row its gap tested safe)

    def decide(self, observation: Observation) -> Decision:
        """Run modules 1-6 for one step: the command, the V2V to send and the games played."""
        return self.decide_tracked(observation, self.tracked(observation))

    def tracked(self, observation: Observation) -> tuple[Detection, ...]:
        """This step's radar returns through the track memory: the returns, then the coasted tracks."""
        if self.tracks is None:
            self.tracks = TrackMemory(self.config.track_coast_steps, observation.geometry.step_length)
        return self.tracks.update(observation.step, observation.detections)

    def decide_tracked(self, observation: Observation, detections: tuple[Detection, ...]) -> Decision:
        """:meth:`decide` once the radar returns went through the track memory: ``detections`` are
        this step's returns followed by the coasted tracks (the batched decide keeps that memory itself)."""
        self.observe(observation.step, observation.ego.lane, observation.v2v)
        return self.decide_observed(observation, detections)

    def decide_observed(self, observation: Observation, detections: tuple[Detection, ...]) -> Decision:
        """:meth:`decide_tracked` once this step's inputs are in the V2V bookkeeping (:meth:`observe`)."""
        cfg, ego, geometry, step = self.config, observation.ego, observation.geometry, observation.step
        base = self._lane_acceleration(ego, detections, ego.lane)
        if not plays_merging_games(ego, geometry):
            return free_road_decision(clamp_acceleration(cfg, base), observation.v2v)

        # Module 1: the conflict list; CAVs that invited the ego to their game join it
        competitors = self.competitors(ego, detections, observation.v2v, geometry)
        playing = {c.track_id for c in competitors}

        # Module 2: conflict avoidance, a mainline vehicle changes lanes instead of playing
        avoiding = self._avoidance(step, ego, detections, geometry, base) if competitors else None
        if avoiding is not None:
            return Decision(clamp_acceleration(cfg, avoiding), target_lane=1,
                            outgoing=responses_to_invitations(observation.v2v, set()))

        # Modules 3-5: identify each player, form and solve its game
        acceleration = base
        outgoing: list[OutgoingV2V] = []
        games: list[GameRecord] = []
        for competitor in competitors:
            kind = self.players.kind(competitor.track_id, step)
            record, cost_lead, cost_follow = self._play(ego, competitor, kind, self._lead_acceleration(
                ego, detections, competitor, base), step, geometry.step_length, geometry.merge_zone_length)
            games.append(record)
            acceleration = min(acceleration, record.acceleration_follow if record.role == Role.FOLLOWER
                               else record.acceleration_lead)
            if kind != PlayerKind.LEGACY:
                outgoing.append(OutgoingV2V(V2VKind.INVITATION, competitor.track_id, cost_lead, cost_follow))
                self.players.record_sent(competitor.track_id, step, ego.s, cost_lead, cost_follow)
        outgoing.extend(responses_to_invitations(observation.v2v, playing))

        # the signal informs the nearest lane-0 vehicle behind the ego's front: not one the ego has chosen to follow
        yielding = any(g.role == Role.FOLLOWER and c.s <= ego.s for g, c in zip(games, competitors))
        acceleration, target_lane, signal_lane = self._merge(step, ego, detections, geometry, acceleration,
                                                             yielding)
        role = Role.FREE
        if games:
            role = Role.FOLLOWER if any(g.role == Role.FOLLOWER for g in games) else Role.LEADER
        return Decision(clamp_acceleration(cfg, acceleration), target_lane, role, tuple(outgoing), tuple(games),
                        signal_lane)

    def competitors(self, ego: EgoState, detections: tuple[Detection, ...], v2v: tuple[V2VMessage, ...],
                    geometry: Geometry) -> list[Competitor]:
        """Module 1: the tracks in conflict with the ego (Eq. 2), then the CAVs that invited it to their game."""
        competitors = [_from_detection(ego, d) for d in find_conflicts(self.config, ego, detections, geometry)]
        playing = {c.track_id for c in competitors}
        for message in v2v:
            if message.kind == V2VKind.INVITATION and message.sender not in playing:
                if is_game_pair(ego, message.lane, message.s, geometry):
                    competitors.append(Competitor(message.sender, message.lane, message.s, message.speed,
                                                  message.acceleration, message.length))
                    playing.add(message.sender)
        return competitors

    def _avoidance(self, step: int, ego: EgoState, detections: tuple[Detection, ...], geometry: Geometry,
                   base: float) -> float | None:
        """Module 2 for an ego with a conflict: in the right lane with a lane to its left, change into it once
        that is confirmed safe. Returns the acceleration for the change, or None (no change now)."""
        if ego.lane == 0 and geometry.mainline_lanes >= 2 and self._confirmed_safe(step, ego, detections, geometry, 1):
            return min(base, self._lane_acceleration(ego, detections, 1))
        return None

    def _merge(self, step: int, ego: EgoState, detections: tuple[Detection, ...], geometry: Geometry,
               acceleration: float, yielding: bool = False) -> tuple[float, int | None, int | None]:
        """Module 6 for an unmerged ramp ego: merge when the gap is safe, otherwise do not run past the end of
        the zone (in the acceleration lane the ego signals its merge until it makes it, unless, with
        ``zone_end_liveness``, it is ``yielding`` to the vehicle the signal would ask to make room).
        Returns the acceleration, the lane to change into and the lane signalled (None: none)."""
        if not is_unmerged_ramp(ego.lane, ego.s, geometry):
            return acceleration, None, None
        cfg = self.config
        zone_end_braking = stop_before_acceleration(cfg, ego.speed, geometry.merge_zone_length - ego.s)
        committing = zone_end_braking != math.inf
        in_lane = self._lane_acceleration(ego, detections, 0)
        pull_away = clamp_acceleration(cfg, in_lane) if cfg.zone_end_liveness else None
        if ego.s >= 0.0 and self._confirmed_safe(step, ego, detections, geometry, 0, committing, pull_away):
            return min(acceleration, in_lane), 0, None
        signal = ego.s >= 0.0 and not (yielding and cfg.zone_end_liveness)
        return min(acceleration, zone_end_braking), None, 0 if signal else None

    def observe(self, step: int, lane: int, v2v: tuple[V2VMessage, ...]) -> None:
        """The bookkeeping of every step, whatever is decided: the ego's lane changes and its V2V memory."""
        if self._lane is not None and lane != self._lane:
            self._last_lane_change = step
        self._lane = lane
        for message in v2v:
            self.players.receive(message)
        self.players.forget_old(step)

    def _confirmed_safe(self, step: int, ego: EgoState, detections: tuple[Detection, ...], geometry: Geometry,
                        target: int, committing: bool = False, pull_away: float | None = None) -> bool:
        """The lane change into ``target`` passed the gap test ``lane_change_confirm_steps`` steps in a row
        (one radar frame that misses a neighbour is not enough) and the cooldown since the last one is over;
        ``committing``, ``pull_away``: see :func:`~rampgame_cav.strategy.lanes.is_lane_change_safe`. Never while the
        road's entry is close behind (:func:`~rampgame_cav.strategy.lanes.is_clear_of_entry`)."""
        cfg = self.config
        if step - self._last_lane_change < cfg.lane_change_cooldown_steps \
                or not is_clear_of_entry(cfg, ego, geometry.mainline_entry_s):
            self._safe_streak = (target, 0)
            return False
        lane, streak = self._safe_streak
        safe = is_lane_change_safe(cfg, ego, detections, target, committing, pull_away)
        streak = (streak if lane == target else 0) + 1 if safe else 0
        self._safe_streak = (target, streak)
        return streak >= cfg.lane_change_confirm_steps

    def _lead_acceleration(self, ego: EgoState, detections: tuple[Detection, ...], competitor: Competitor,
                           base: float) -> float:
        """The ego's acceleration as the leader of ``competitor`` (Eq. 1 on the vehicle it would then follow):
        ``base`` in its own lane; an unmerged ramp ego also follows the first lane-0 vehicle ahead of the
        competitor, the one it must merge behind to lead it (docs/algorithm.md #2)."""
        if ego.lane != LANE_RAMP:
            return base
        leader = leader_ahead_of(detections, 0, competitor.s - ego.s, competitor.track_id)
        return min(base, self._acceleration_behind(ego, leader))

    def _lane_acceleration(self, ego: EgoState, detections: tuple[Detection, ...], lane: int) -> float:
        """Speed tracking, limited by consensus following (Eq. 1) of the nearest leader in ``lane``."""
        return self._acceleration_behind(ego, neighbours(detections, lane)[0])

    def _acceleration_behind(self, ego: EgoState, leader: Detection | None) -> float:
        """Speed tracking, limited by consensus following (Eq. 1) of ``leader`` (None: no leader)."""
        cfg = self.config
        a = speed_tracking_acceleration(cfg, ego.speed)
        if leader is not None:
            a = min(a, consensus_acceleration(cfg, ego.s, ego.speed, ego.s + leader.distance,
                                              max(0.0, ego.speed + leader.range_rate), leader.length))
        return a

    def _play(self, ego: EgoState, competitor: Competitor, kind: PlayerKind, base: float, step: int,
              step_length: float, zone_end: float) -> tuple[GameRecord, float, float]:
        """Module 4 (actions and costs) and module 5 (solution) of one game.

        Returns the record and the ego's present costs of leading and following (to share).
        """
        cfg = self.config
        shared_state = self._fresh_state(competitor.track_id, step) if kind == PlayerKind.CAV else None
        if shared_state is not None:
            # follow the state the CAV shared, tau = its age (Eq. 1); the game predicts it from that state too,
            # brought to now, not from the radar's noisier return (docs/algorithm.md #19)
            delay = (step - shared_state.sent_step) * step_length
            a_follow = consensus_acceleration(cfg, ego.s, ego.speed, shared_state.s, shared_state.speed,
                                              shared_state.length, delay)
            competitor = _from_shared_state(competitor, shared_state, delay)
        else:
            a_follow = consensus_acceleration(cfg, ego.s, ego.speed, competitor.s, competitor.speed,
                                              competitor.length)
        competitor_acceleration = competitor.acceleration
        a_lead, a_follow = clamp_acceleration(cfg, base), clamp_acceleration(cfg, a_follow)

        # what the competitor is assumed to do in the complementary role
        if kind == PlayerKind.CAV or cfg.legacy_competitor_model == "complementary":
            c_follow = clamp_acceleration(cfg, consensus_acceleration(
                cfg, competitor.s, competitor.speed, ego.s, ego.speed, ego.length))
        else:
            c_follow = 0.0
        c_lead = competitor_acceleration if kind == PlayerKind.CAV else 0.0

        cost_lead, cost_follow = self._action_costs(ego, competitor, a_lead, a_follow, c_lead, c_follow, zone_end)

        shared = self.players.shared_costs(competitor.track_id, step) if kind == PlayerKind.CAV else None
        if shared is None:
            role = solve_non_cooperative(cost_lead, cost_follow)
            record = GameRecord(competitor.track_id, GameType.NON_COOPERATIVE, role, cost_lead, cost_follow,
                                NAN, NAN, a_lead, a_follow)
        else:
            role = solve_cooperative(ego.vehicle_id, competitor.track_id, shared.ego_s, shared.competitor_s,
                                     shared.ego_cost_lead, shared.ego_cost_follow,
                                     shared.competitor_cost_lead, shared.competitor_cost_follow)
            record = GameRecord(competitor.track_id, GameType.COOPERATIVE, role, shared.ego_cost_lead,
                                shared.ego_cost_follow, shared.competitor_cost_lead, shared.competitor_cost_follow,
                                a_lead, a_follow)
        return record, cost_lead, cost_follow

    def _action_costs(self, ego: EgoState, competitor: Competitor, a_lead: float, a_follow: float,
                      c_lead: float, c_follow: float, zone_end: float) -> tuple[float, float]:
        """The ego's costs of leading and following (Eq. 7 or 8) on the predicted states."""
        cfg = self.config
        horizon = cfg.cost_horizon
        ego_leading = predicted(ego.s, ego.speed, a_lead, horizon)
        ego_following = predicted(ego.s, ego.speed, a_follow, horizon)
        competitor_following = predicted(competitor.s, competitor.speed, c_follow, horizon)
        competitor_leading = predicted(competitor.s, competitor.speed, c_lead, horizon)
        risk_lead = risk_1(cfg, ego_leading[0], ego_leading[1], ego.length, *competitor_following)
        risk_follow = risk_1(cfg, competitor_leading[0], competitor_leading[1], competitor.length, *ego_following)
        mobility_lead = cfg.mobility_weight * mobility(cfg, ego.speed, ego_leading[1])
        mobility_follow = cfg.mobility_weight * mobility(cfg, ego.speed, ego_following[1])
        eco_lead = eco_follow = 0.0
        if cfg.eco_weight > 0:
            moves = passenger_car()
            steady = predicted_fuel(moves, ego.speed, 0.0, horizon)
            eco_lead = cfg.eco_weight * eco(predicted_fuel(moves, ego.speed, a_lead, horizon), steady)
            eco_follow = cfg.eco_weight * eco(predicted_fuel(moves, ego.speed, a_follow, horizon), steady)
        # the ramp vehicle of the pair can only lead if the lane-0 one still fits min_gap behind it before the end
        # of the merging zone; otherwise that order is unreachable (a stand-off at the end of the zone)
        last_front = zone_end - cfg.zone_end_margin
        if ego.lane != LANE_RAMP:
            cost_lead = cost_mainline(risk_lead, mobility_lead, eco_lead)
            cost_follow = cost_mainline(risk_follow, mobility_follow, eco_follow)
            if competitor.lane == LANE_RAMP and not fits_behind(cfg, ego.s, ego.speed, ego_following[0],
                                                                competitor.length, last_front):
                cost_follow = UNREACHABLE_COST
            return cost_lead, cost_follow
        if cfg.d2e_mode == "predicted":
            d2e_lead = risk_d2e(cfg, *ego_leading, zone_end)
            d2e_follow = risk_d2e(cfg, *ego_following, zone_end)
        else:
            d2e_lead = d2e_follow = risk_d2e(cfg, ego.s, ego.speed, zone_end)
        cost_lead = cost_ramp(risk_lead, d2e_lead, mobility_lead, eco_lead)
        cost_follow = cost_ramp(risk_follow, d2e_follow, mobility_follow, eco_follow)
        if not fits_behind(cfg, competitor.s, competitor.speed, competitor_following[0], ego.length, last_front):
            cost_lead = UNREACHABLE_COST
        return cost_lead, cost_follow

    def _fresh_state(self, track_id: str, step: int) -> V2VMessage | None:
        latest = self.players.latest.get(track_id)
        if latest is None or step - latest.sent_step > self.config.cooperative_info_max_age_steps:
            return None
        return latest


def _from_detection(ego: EgoState, d: Detection) -> Competitor:
    return Competitor(d.track_id, d.lane, ego.s + d.distance, max(0.0, ego.speed + d.range_rate), 0.0, d.length)


def _from_shared_state(competitor: Competitor, shared: V2VMessage, age: float) -> Competitor:
    """``competitor`` at the position and speed its V2V state (``age`` s old) predicts for now, with the
    acceleration it shared."""
    s, speed = predicted(shared.s, shared.speed, shared.acceleration, age)
    return Competitor(competitor.track_id, competitor.lane, s, speed, shared.acceleration, competitor.length)


def free_road_decision(acceleration: float, v2v: tuple[V2VMessage, ...]) -> Decision:
    """The decision away from any merge: follow the lane at ``acceleration`` (clamped) and answer invitations."""
    return Decision(acceleration, outgoing=tuple(responses_to_invitations(v2v, set())) if v2v else ())


def responses_to_invitations(v2v: tuple[V2VMessage, ...], playing: set[str]) -> list[OutgoingV2V]:
    """Responses to invitations from CAVs the ego does not play against (nothing to share)."""
    return [OutgoingV2V(V2VKind.RESPONSE, m.sender, NAN, NAN) for m in v2v
            if m.kind == V2VKind.INVITATION and m.sender not in playing]
