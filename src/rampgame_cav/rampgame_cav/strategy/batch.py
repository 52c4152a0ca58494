"""Deciding every CAV a host holds in one call: numpy over the CAVs, the game code only where games are.

:class:`GameTheoryBatch` gives each CAV exactly the decision its own
:class:`~rampgame_cav.strategy.game_theory.GameTheoryStrategy` would (tests/test_batch.py
replays full runs both ways), from its own radar returns and its own delivered V2V only:
the agents stay decentralised, they are merely computed together. Per step it

1. keeps every CAV's track memory in arrays (the same coasting rule as
   :class:`~rampgame_cav.strategy.tracking.TrackMemory`),
2. computes the lane-following acceleration of Eq. 1 for all CAVs at once, and
3. screens every track for a merging conflict (Eq. 2) at once, and hands to their own
   ``GameTheoryStrategy.decide_tracked`` only the CAVs that may play a game or merge: an unmerged
   ramp or mainline right-lane CAV with a competitor in conflict among its tracks or an invitation
   in its inbox, and an unmerged ramp CAV in the acceleration lane or braking for the end of the
   zone. Every other CAV's decision is that acceleration, exactly what ``decide_tracked`` would
   return for it.

:class:`PerVehicleBatch` is the same interface over any per-CAV ``MergingStrategy``: the
reference, and the path of plug-in strategies.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from rampgame_cav.strategy.config import StrategyConfig
from rampgame_cav.strategy.conflict import stays_clear
from rampgame_cav.strategy.consensus import stop_before_acceleration
from rampgame_cav.strategy.model import Decision, Detection, EgoState, Geometry, Observation, V2VMessage
from rampgame_cav.strategy.game_theory import GameTheoryStrategy, free_road_decision
from rampgame_wire.enums import LANE_RAMP, Origin, V2VKind

if TYPE_CHECKING:
    from rampgame_cav.strategy.interface import MergingStrategy

NO_MESSAGES: tuple[V2VMessage, ...] = ()
KEY_BASE = 1 << 31  # (CAV code, track code) -> one int64 key
MEMORY_COLUMNS = OWNER, TRACK, STEP, LANE, DISTANCE, RANGE_RATE, LENGTH = range(7)
# codes handed out before the ones the track memory no longer holds are dropped (then: twice those kept): the
# codes, and the per-step arrays indexed by them, stay of the size of the traffic around the CAVs, not of every
# vehicle a run ever saw
COMPACT_AT = 1024


@dataclass(slots=True)
class CavRows:
    """The own states of the CAVs to decide, one entry per CAV (parallel arrays)."""

    vehicle_id: Sequence[str]
    origin: np.ndarray        # Origin values
    lane: np.ndarray          # logical lane
    s: np.ndarray             # m, front bumper in the merge frame
    speed: np.ndarray         # m/s
    acceleration: np.ndarray  # m/s^2
    length: np.ndarray        # m


@dataclass(slots=True)
class RadarRows:
    """Their radar returns: CAV i owns detections ``first[i] .. first[i] + count[i]`` of the flat arrays."""

    first: np.ndarray
    count: np.ndarray
    track_id: Sequence[str]
    lane: np.ndarray
    distance: np.ndarray      # m, noisy
    range_rate: np.ndarray    # m/s, noisy
    length: np.ndarray        # m


Inbox = Mapping[str, tuple[V2VMessage, ...]]


def ego_of(cavs: CavRows, i: int) -> EgoState:
    """CAV i's EgoState."""
    return EgoState(cavs.vehicle_id[i], Origin(int(cavs.origin[i])), int(cavs.lane[i]), float(cavs.s[i]),
                    float(cavs.speed[i]), float(cavs.acceleration[i]), float(cavs.length[i]))


def detections_of(radar: RadarRows, i: int) -> tuple[Detection, ...]:
    """CAV i's radar returns as Detections."""
    start = int(radar.first[i])
    return tuple([Detection(radar.track_id[j], int(radar.lane[j]), float(radar.distance[j]),
                            float(radar.range_rate[j]), float(radar.length[j]))
                  for j in range(start, start + int(radar.count[i]))])


class PerVehicleBatch:
    """Any per-CAV strategy behind the batch interface: one ``decide`` per CAV (the reference path)."""

    def __init__(self, factory: Callable[[StrategyConfig], MergingStrategy], config: StrategyConfig,
                 geometry: Geometry) -> None:
        self._factory, self._config, self.geometry = factory, config, geometry
        self.strategies: dict[str, MergingStrategy] = {}

    def decide(self, step: int, cavs: CavRows, radar: RadarRows, inbox: Inbox) -> list[Decision]:
        """Every CAV's decision at ``step``, in the order of ``cavs``."""
        decisions = []
        for i, vehicle_id in enumerate(cavs.vehicle_id):
            strategy = self.strategies.get(vehicle_id)
            if strategy is None:
                strategy = self.strategies[vehicle_id] = self._factory(self._config)
            observation = Observation(step, ego_of(cavs, i), detections_of(radar, i),
                                      inbox.get(vehicle_id, NO_MESSAGES), self.geometry)
            decisions.append(strategy.decide(observation))
        return decisions

    def forget(self, vehicle_id: str) -> None:
        """Drop a CAV that left."""
        self.strategies.pop(vehicle_id, None)


class GameTheoryBatch:
    """The game-theory strategy of many CAVs at once (identical decisions to one strategy per CAV)."""

    def __init__(self, config: StrategyConfig, geometry: Geometry) -> None:
        self.config, self.geometry = config, geometry
        self.strategies: dict[str, GameTheoryStrategy] = {}
        self._codes: dict[str, int] = {}  # vehicle id -> integer code, for array keys
        self._ids: list[str] = []         # code -> vehicle id
        self._rank = np.zeros(0, dtype=np.int64)  # code -> position of its id in sorted id order
        self._compact_at = COMPACT_AT
        # the track memory of every CAV: one row per (CAV, track) as last returned (columns: MEMORY_COLUMNS)
        self.memory = np.zeros((0, len(MEMORY_COLUMNS)))

    def forget(self, vehicle_id: str) -> None:
        """Drop a CAV that left, with its tracks."""
        self.strategies.pop(vehicle_id, None)
        code = self._codes.get(vehicle_id)
        if code is not None:
            self.memory = self.memory[self.memory[:, OWNER] != code]

    def decide(self, step: int, cavs: CavRows, radar: RadarRows, inbox: Inbox) -> list[Decision]:
        """Every CAV's decision at ``step``, in the order of ``cavs``."""
        cfg, geometry = self.config, self.geometry
        n = len(cavs.vehicle_id)
        if n == 0:
            return []
        if len(self._ids) >= self._compact_at:
            self._compact()
        owners = self._encode(cavs.vehicle_id)
        counts = np.asarray(radar.count, dtype=np.int64)
        rows = _block_rows(np.asarray(radar.first, dtype=np.int64), counts, len(radar.track_id))
        slot = np.repeat(np.arange(n), counts)
        returned = np.empty((len(slot), len(MEMORY_COLUMNS)))
        returned[:, OWNER] = owners[slot]
        track_ids = radar.track_id if rows is None else [radar.track_id[j] for j in rows.tolist()]
        returned[:, TRACK] = self._encode(track_ids)
        returned[:, STEP] = step
        for column, values in ((LANE, radar.lane), (DISTANCE, radar.distance), (RANGE_RATE, radar.range_rate),
                               (LENGTH, radar.length)):
            returned[:, column] = values if rows is None else np.asarray(values)[rows]
        coasted, keep = self._coast_and_keep(step, owners, returned)
        c = self.memory[coasted]
        slot_of_code = np.full(len(self._ids), -1, dtype=np.int64)
        slot_of_code[owners] = np.arange(n)
        c_slot = slot_of_code[c[:, OWNER].astype(np.int64)]
        # coasted tracks come after the returned ones, in track-id order (as TrackMemory has them)
        c_order = np.lexsort((self._rank[c[:, TRACK].astype(np.int64)], c_slot))
        c, c_slot = c[c_order], c_slot[c_order]
        c_distance = c[:, DISTANCE] + c[:, RANGE_RATE] * (step - c[:, STEP].astype(np.int64)) * geometry.step_length
        self.memory = np.concatenate((self.memory[keep], returned))

        ego_lane = np.asarray(cavs.lane, dtype=np.int64)
        ego_s = np.asarray(cavs.s, dtype=np.float64)
        all_slot = np.concatenate((slot, c_slot))
        all_lane = np.concatenate((returned[:, LANE], c[:, LANE]))
        all_distance = np.concatenate((returned[:, DISTANCE], c_distance))
        ego_speed = np.asarray(cavs.speed, dtype=np.float64)
        all_range_rate = np.concatenate((returned[:, RANGE_RATE], c[:, RANGE_RATE]))
        all_length = np.concatenate((returned[:, LENGTH], c[:, LENGTH]))
        acceleration = _lane_following(cfg, ego_s, ego_speed, ego_lane, all_slot, all_lane, all_distance,
                                       all_range_rate, all_length)
        clamped = np.minimum(cfg.accel_max, np.maximum(cfg.accel_min, acceleration)).tolist()
        # where merging games are played (an unmerged ramp CAV, a mainline right-lane CAV), only a CAV with a
        # competitor in conflict (Eq. 2) among its tracks or an invitation (below) has a non-empty conflict list
        zone = geometry.merge_zone_length
        in_zone = ego_s < zone
        unmerged, mainline_right = (ego_lane == LANE_RAMP) & in_zone, (ego_lane == 0) & in_zone
        track_speed = ego_speed[all_slot]
        competes = np.where(unmerged[all_slot], all_lane == 0, all_lane == LANE_RAMP) \
            & (ego_s[all_slot] + all_distance < zone)
        conflict = competes & ~stays_clear(cfg, track_speed, np.asarray(cavs.length, dtype=np.float64)[all_slot],
                                           all_distance, np.maximum(0.0, track_speed + all_range_rate), all_length)
        in_conflict = (np.bincount(all_slot[conflict], minlength=n) > 0).tolist()
        # an unmerged ramp CAV also decides its merge (module 6) in the acceleration lane, and brakes for the
        # end of the zone when that binds
        merging = (unmerged & (ego_s >= 0.0)).tolist()
        unmerged, mainline_right, lanes = unmerged.tolist(), mainline_right.tolist(), ego_lane.tolist()
        coasted_from = np.searchsorted(c_slot, np.arange(n + 1)).tolist()

        decisions = []
        for i, vehicle_id in enumerate(cavs.vehicle_id):
            strategy = self.strategies.get(vehicle_id)
            if strategy is None:
                strategy = self.strategies[vehicle_id] = GameTheoryStrategy(cfg)
            v2v = inbox.get(vehicle_id, NO_MESSAGES)
            playing = (unmerged[i] or mainline_right[i]) and (in_conflict[i] or _invited(v2v))
            if unmerged[i] and not playing:
                playing = merging[i] or stop_before_acceleration(cfg, float(ego_speed[i]),
                                                                 zone - float(ego_s[i])) != math.inf
            if not playing:  # no competitor, no merge yet: decide_tracked would follow the lane (free-road decision)
                strategy.observe(step, lanes[i], v2v)
                decisions.append(free_road_decision(clamped[i], v2v))
                continue
            own = detections_of(radar, i)
            tracked = own + tuple(Detection(self._ids[int(c[j, TRACK])], int(c[j, LANE]), float(c_distance[j]),
                                            float(c[j, RANGE_RATE]), float(c[j, LENGTH]))
                                  for j in range(coasted_from[i], coasted_from[i + 1]))
            decisions.append(strategy.decide_tracked(Observation(step, ego_of(cavs, i), own, v2v, geometry),
                                                     tracked))
        return decisions

    def _encode(self, vehicle_ids: Sequence[str]) -> np.ndarray:
        codes = self._codes
        try:
            return np.fromiter(map(codes.__getitem__, vehicle_ids), dtype=np.int64, count=len(vehicle_ids))
        except KeyError:  # new ids: numbered in order of first appearance, ranked in id order
            for vehicle_id in vehicle_ids:
                if vehicle_id not in codes:
                    codes[vehicle_id] = len(self._ids)
                    self._ids.append(vehicle_id)
            self._rank_ids()
            return np.fromiter(map(codes.__getitem__, vehicle_ids), dtype=np.int64, count=len(vehicle_ids))

    def _rank_ids(self) -> None:
        self._rank = np.empty(len(self._ids), dtype=np.int64)
        self._rank[np.argsort(np.array(self._ids))] = np.arange(len(self._ids))

    def _compact(self) -> None:
        """Renumber the codes of the vehicles the track memory holds (owners and tracks) and drop the others; the
        order of the kept ids (their ranks) is unchanged, so are the decisions."""
        memory = self.memory
        kept = np.unique(memory[:, [OWNER, TRACK]].astype(np.int64))
        for column in (OWNER, TRACK):
            memory[:, column] = np.searchsorted(kept, memory[:, column].astype(np.int64))
        self._ids = [self._ids[code] for code in kept.tolist()]
        self._codes = {vehicle_id: code for code, vehicle_id in enumerate(self._ids)}
        self._rank_ids()
        self._compact_at = max(COMPACT_AT, 2 * len(self._ids))

    def _coast_and_keep(self, step: int, deciding: np.ndarray, returned: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Memory rows to coast this step (tracks of the deciding CAVs not returned now, seen within the coast
        window), and the rows to keep: those, and the rows of CAVs that do not decide now. The others (returned
        again, or too old) go, as TrackMemory replaces or drops them."""
        memory = self.memory
        member = np.zeros(len(self._ids), dtype=bool)
        member[deciding] = True
        mine = member[memory[:, OWNER].astype(np.int64)]
        if self.config.track_coast_steps == 0 or not len(memory):
            return np.zeros(len(memory), dtype=bool), ~mine
        keys = memory[:, OWNER].astype(np.int64) * KEY_BASE + memory[:, TRACK].astype(np.int64)
        now = np.sort(returned[:, OWNER].astype(np.int64) * KEY_BASE + returned[:, TRACK].astype(np.int64))
        again = now[np.minimum(np.searchsorted(now, keys), len(now) - 1)] == keys if len(now) \
            else np.zeros(len(keys), dtype=bool)
        coasted = mine & ~again & (step - memory[:, STEP] <= self.config.track_coast_steps)
        return coasted, coasted | ~mine


def _invited(v2v: tuple[V2VMessage, ...]) -> bool:
    return any(m.kind == V2VKind.INVITATION for m in v2v)


def _block_rows(first: np.ndarray, count: np.ndarray, flat: int) -> np.ndarray | None:
    """The flat indices of blocks ``[first[i], first[i] + count[i])``, block after block; None when that is
    every one of the ``flat`` entries in order (nothing to gather)."""
    total = int(count.sum())
    shift = first - np.concatenate(([0], np.cumsum(count)[:-1]))
    if total == flat and not shift[count > 0].any():
        return None
    return np.repeat(shift, count) + np.arange(total)


def _lane_following(cfg: StrategyConfig, ego_s: np.ndarray, ego_speed: np.ndarray, ego_lane: np.ndarray,
                    slot: np.ndarray, lane: np.ndarray, distance: np.ndarray, range_rate: np.ndarray,
                    length: np.ndarray) -> np.ndarray:
    """Each CAV's speed tracking, limited by Eq. 1 behind its nearest tracked leader in its own lane
    (``GameTheoryStrategy._lane_acceleration``, same operations in the same order)."""
    a = cfg.speed_gain * (cfg.desired_speed - ego_speed)
    ahead = np.flatnonzero((lane == ego_lane[slot]) & (distance >= 0))
    if not len(ahead):
        return a
    # the nearest per CAV; on a tie the first in track order, as lanes.neighbours takes it
    order = ahead[np.lexsort((ahead, distance[ahead], slot[ahead]))]
    ordered_slot = slot[order]
    first = np.flatnonzero(np.concatenate(([True], ordered_slot[1:] != ordered_slot[:-1])))
    leaders_slot, leader = ordered_slot[first], order[first]
    s, v = ego_s[leaders_slot], ego_speed[leaders_slot]
    target_s = s + distance[leader]
    target_speed = np.maximum(0.0, v + range_rate[leader])
    desired_gap = np.maximum(cfg.min_gap, v * (cfg.time_gap + 0.0))
    spacing_error = s - target_s + length[leader] + desired_gap
    following = -cfg.consensus_k * (spacing_error + cfg.consensus_gamma * (v - target_speed))
    a[leaders_slot] = np.minimum(a[leaders_slot], following)
    return a
