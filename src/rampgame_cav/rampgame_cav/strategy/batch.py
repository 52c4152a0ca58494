"""Deciding every CAV a host holds in one call: compiled kernels over the CAVs, the game code only where games are.

:class:`GameTheoryBatch` gives each CAV exactly the decision its own
:class:`~rampgame_cav.strategy.game_theory.GameTheoryStrategy` would (tests/test_batch.py
replays full runs both ways), from its own radar returns and its own delivered V2V only:
the agents stay decentralised, they are merely computed together. Per step it

1. keeps every CAV's track memory in arrays (the same coasting rule as
   :class:`~rampgame_cav.strategy.tracking.TrackMemory`; :func:`~.batch_kernels.update_tracks`),
2. computes the lane-following acceleration of Eq. 1 for all CAVs at once, and
3. screens every track for a merging conflict (Eq. 2) at once (:func:`~.batch_kernels.follow_and_screen`, with the
   strategy's own equation functions compiled into it), and hands to their own
   ``GameTheoryStrategy.decide_tracked`` only the CAVs that may play a game or merge: an unmerged
   ramp or mainline right-lane CAV with a competitor in conflict among its tracks or an invitation
   in its inbox, and an unmerged ramp CAV in the acceleration lane or braking for the end of the
   zone. Every other CAV's decision is that acceleration, exactly what ``decide_tracked`` would
   return for it.

:class:`PerVehicleBatch` is the same interface over any per-CAV ``MergingStrategy``: the
reference, and the path of plug-in strategies.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING

import numpy as np

from rampgame_cav.strategy.batch_kernels import (MEMORY_COLUMNS, OWNER, TRACK, follow_and_screen, load_kernels,
                                                 update_tracks)
from rampgame_cav.strategy.config import StrategyConfig
from rampgame_cav.strategy.game_theory import GameTheoryStrategy, free_road_decision
from rampgame_cav.strategy.model import Decision, Detection, Geometry, Observation, V2VMessage
from rampgame_cav.strategy.rows import CavRows, Inbox, RadarRows, detections_of, ego_of
from rampgame_wire.enums import V2VKind

if TYPE_CHECKING:
    from rampgame_cav.strategy.interface import MergingStrategy

NO_MESSAGES: tuple[V2VMessage, ...] = ()
# codes handed out before the ones the track memory no longer holds are dropped (then: twice those kept): the
# codes, and the per-step arrays indexed by them, stay of the size of the traffic around the CAVs, not of every
# vehicle a run ever saw
COMPACT_AT = 1024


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
        self._params = config.kernel_params()
        load_kernels(self._params)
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
        first, counts = _column(radar.first, np.int64), _column(radar.count, np.int64)
        track = self._encode(radar.track_id)
        lane, distance, range_rate, length = (_column(values, np.float64) for values in (
            radar.lane, radar.distance, radar.range_rate, radar.length))
        self.memory, c_track, c_lane, c_distance, c_range_rate, c_length, coasted_from = update_tracks(
            step, owners, first, counts, track, lane, distance, range_rate, length, self.memory, self._rank,
            cfg.track_coast_steps, geometry.step_length)
        ego_s, ego_speed = _column(cavs.s, np.float64), _column(cavs.speed, np.float64)
        ego_lane = _column(cavs.lane, np.int64)
        acceleration, in_conflict, unmerged, mainline_right, merging = follow_and_screen(
            self._params, geometry.merge_zone_length, ego_lane, ego_s, ego_speed,
            _column(cavs.length, np.float64), first, counts, lane, distance, range_rate, length,
            coasted_from, c_lane, c_distance, c_range_rate, c_length)
        # where merging games are played (an unmerged ramp CAV, a mainline right-lane CAV), only a CAV with a
        # competitor in conflict (Eq. 2) among its tracks or an invitation (below) has a non-empty conflict list;
        # an unmerged ramp CAV also decides its merge (module 6) in the acceleration lane, and brakes for the
        # end of the zone when that binds
        clamped, in_conflict, merging = acceleration.tolist(), in_conflict.tolist(), merging.tolist()
        in_games = (unmerged | mainline_right).tolist()
        lanes, coasted_from = ego_lane.tolist(), coasted_from.tolist()

        decisions = []
        for i, vehicle_id in enumerate(cavs.vehicle_id):
            strategy = self.strategies.get(vehicle_id)
            if strategy is None:
                strategy = self.strategies[vehicle_id] = GameTheoryStrategy(cfg)
            v2v = inbox.get(vehicle_id, NO_MESSAGES)
            if not (merging[i] or in_games[i] and (in_conflict[i] or _invited(v2v))):
                # no competitor, no merge yet: decide_tracked would follow the lane (the free-road decision)
                strategy.observe(step, lanes[i], v2v)
                decisions.append(free_road_decision(clamped[i], v2v) if v2v else Decision(clamped[i]))
                continue
            own = detections_of(radar, i)
            tracked = own + tuple(Detection(self._ids[int(c_track[j])], int(c_lane[j]), float(c_distance[j]),
                                            float(c_range_rate[j]), float(c_length[j]))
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


def _invited(v2v: tuple[V2VMessage, ...]) -> bool:
    return any(m.kind == V2VKind.INVITATION for m in v2v)


def _column(values, dtype) -> np.ndarray:
    """A column as the kernels take it: of ``dtype`` and writable (a read-only column, as the wire decodes them,
    is another numba type: its first call would compile a second signature inside a run's first steps)."""
    return np.require(values, dtype=dtype, requirements="W")
