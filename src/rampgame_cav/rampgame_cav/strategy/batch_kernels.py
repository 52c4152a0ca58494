"""The batched decide's per-step kernels: compiled by numba from this Python source (``NUMBA_DISABLE_JIT=1`` runs
the same code interpreted), on plain arrays, with the strategy's own equations (:mod:`.consensus`,
:mod:`.conflict`) called inside them on :meth:`StrategyConfig.kernel_params`.

Each CAV's rows are its radar returns of this step (the block ``first[i] .. first[i] + count[i]`` of the flat
return arrays, anywhere in them: a fleet's share of the bridge's radar message holds other CAVs' too) followed
by its coasted tracks (``coasted_from[i] .. coasted_from[i + 1]`` of the coasted arrays, in track-id order), as
:class:`~rampgame_cav.strategy.tracking.TrackMemory` lists them.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from rampgame_cav.strategy.conflict import stays_clear
from rampgame_cav.strategy.consensus import (clamp_acceleration, consensus_acceleration,
                                             speed_tracking_acceleration, stop_before_acceleration)
from rampgame_wire.enums import LANE_RAMP

RAMP = int(LANE_RAMP)
KEY_BASE = 1 << 31  # (CAV code, track code) -> one int64 key
MEMORY_COLUMNS = OWNER, TRACK, STEP, LANE, DISTANCE, RANGE_RATE, LENGTH = range(7)
MEMORY_WIDTH = len(MEMORY_COLUMNS)


@njit(cache=True)
def update_tracks(step: int, owners: np.ndarray, first: np.ndarray, count: np.ndarray, track: np.ndarray,
                  lane: np.ndarray,
                  distance: np.ndarray, range_rate: np.ndarray, length: np.ndarray, memory: np.ndarray,
                  rank: np.ndarray, coast_steps: int, step_length: float) -> tuple:
    """The track memory of every CAV through one step (the coasting rule of ``TrackMemory``).

    ``owners``: the deciding CAVs' codes; ``first``, ``count``: their blocks of returns this step; ``track`` ...
    ``length``: the flat returns (track codes, lane, m, m/s, m); ``memory``: one row per (CAV, track) as last returned
    (:data:`MEMORY_COLUMNS`); ``rank``: code -> position of its id in sorted id order. A deciding CAV's track not
    returned now and seen within ``coast_steps`` is coasted: extrapolated at its last range rate.

    Returns the new memory (kept rows, then this step's returns), the coasted tracks' codes, lanes, distances,
    range rates and lengths (per CAV in id order), and ``coasted_from`` (n + 1 offsets into them)."""
    n, n_codes, m, returned = len(owners), len(rank), memory.shape[0], int(count.sum())
    member = np.zeros(n_codes, dtype=np.bool_)
    slot_of_code = np.full(n_codes, -1, dtype=np.int64)
    for i in range(n):
        member[owners[i]] = True
        slot_of_code[owners[i]] = i
    now = np.empty(returned, dtype=np.int64)  # the (CAV, track) keys returned now, sorted
    q = 0
    for i in range(n):
        for j in range(first[i], first[i] + count[i]):
            now[q] = owners[i] * KEY_BASE + track[j]
            q += 1
    now.sort()
    coasted = np.zeros(m, dtype=np.bool_)
    keep = np.empty(m, dtype=np.bool_)
    for k in range(m):
        owner = int(memory[k, OWNER])
        mine = member[owner]
        if mine and coast_steps > 0:
            key = owner * KEY_BASE + int(memory[k, TRACK])
            at = np.searchsorted(now, key)
            again = at < returned and now[at] == key
            coasted[k] = not again and step - memory[k, STEP] <= coast_steps
        keep[k] = coasted[k] or not mine
    rows = np.flatnonzero(coasted)
    order_key = np.empty(len(rows), dtype=np.int64)
    for q in range(len(rows)):
        k = rows[q]
        order_key[q] = slot_of_code[int(memory[k, OWNER])] * n_codes + rank[int(memory[k, TRACK])]
    rows = rows[np.argsort(order_key)]
    c_track = np.empty(len(rows), dtype=np.int64)
    c_lane = np.empty(len(rows), dtype=np.int64)
    c_distance, c_range_rate, c_length = np.empty(len(rows)), np.empty(len(rows)), np.empty(len(rows))
    coasted_from = np.zeros(n + 1, dtype=np.int64)
    for q in range(len(rows)):
        k = rows[q]
        c_track[q], c_lane[q] = int(memory[k, TRACK]), int(memory[k, LANE])
        c_distance[q] = memory[k, DISTANCE] + memory[k, RANGE_RATE] * (step - int(memory[k, STEP])) * step_length
        c_range_rate[q], c_length[q] = memory[k, RANGE_RATE], memory[k, LENGTH]
        coasted_from[slot_of_code[int(memory[k, OWNER])] + 1] += 1
    for i in range(n):
        coasted_from[i + 1] += coasted_from[i]
    kept = np.flatnonzero(keep)
    out = np.empty((len(kept) + returned, MEMORY_WIDTH))
    for q in range(len(kept)):
        out[q] = memory[kept[q]]
    q = len(kept)
    for i in range(n):
        for j in range(first[i], first[i] + count[i]):
            out[q, OWNER], out[q, TRACK], out[q, STEP], out[q, LANE] = owners[i], track[j], step, lane[j]
            out[q, DISTANCE], out[q, RANGE_RATE], out[q, LENGTH] = distance[j], range_rate[j], length[j]
            q += 1
    return out, c_track, c_lane, c_distance, c_range_rate, c_length, coasted_from


@njit(cache=True)
def follow_and_screen(config, zone: float, ego_lane: np.ndarray, ego_s: np.ndarray, ego_speed: np.ndarray,
                      ego_length: np.ndarray, first: np.ndarray, count: np.ndarray, lane: np.ndarray,
                      distance: np.ndarray,
                      range_rate: np.ndarray, length: np.ndarray, coasted_from: np.ndarray, c_lane: np.ndarray,
                      c_distance: np.ndarray, c_range_rate: np.ndarray, c_length: np.ndarray) -> tuple:
    """Each CAV's lane following and its place in the merge, from its rows (returns, then coasted tracks).

    Returns per CAV: its acceleration in its own lane (speed tracking limited by Eq. 1 behind the nearest row
    ahead in its lane, the first one on a tie; clamped), whether a row is in conflict with it (Eq. 2; a row
    competes when it is in the lane the ego merges with, ahead of the end of the zone), whether it is an unmerged
    ramp CAV, a mainline right-lane CAV in the zone, and an unmerged one that decides its merge whatever its
    conflicts (module 6): in the acceleration lane, or braking for the end of the zone where that binds."""
    n = len(ego_lane)
    acceleration = np.empty(n)
    in_conflict = np.zeros(n, dtype=np.bool_)
    unmerged, mainline_right, merging = (np.zeros(n, dtype=np.bool_), np.zeros(n, dtype=np.bool_),
                                         np.zeros(n, dtype=np.bool_))
    for i in range(n):
        s, v, own_lane = ego_s[i], ego_speed[i], ego_lane[i]
        unmerged[i] = own_lane == RAMP and s < zone
        mainline_right[i] = own_lane == 0 and s < zone
        merging[i] = unmerged[i] and (s >= 0.0 or stop_before_acceleration(config, v, zone - s) != np.inf)
        rivals = 0 if unmerged[i] else RAMP  # the lane whose vehicles compete with the ego
        nearest, leader_distance, leader_rate, leader_length = False, 0.0, 0.0, 0.0
        total = count[i] + coasted_from[i + 1] - coasted_from[i]
        for r in range(total):
            if r < count[i]:
                j = first[i] + r
                row_lane, d, rate, size = lane[j], distance[j], range_rate[j], length[j]
            else:
                j = coasted_from[i] + r - count[i]
                row_lane, d, rate, size = c_lane[j], c_distance[j], c_range_rate[j], c_length[j]
            if row_lane == own_lane and d >= 0 and (not nearest or d < leader_distance):
                nearest, leader_distance, leader_rate, leader_length = True, d, rate, size
            if row_lane == rivals and s + d < zone and not in_conflict[i]:
                in_conflict[i] = not stays_clear(config, v, ego_length[i], d, max(0.0, v + rate), size)
        a = speed_tracking_acceleration(config, v)
        if nearest:
            a = min(a, consensus_acceleration(config, s, v, s + leader_distance, max(0.0, v + leader_rate),
                                              leader_length))
        acceleration[i] = clamp_acceleration(config, a)
    return acceleration, in_conflict, unmerged, mainline_right, merging


def load_kernels(config) -> None:
    """Call the kernels once on the argument types the batched decide passes (``config``: its
    :meth:`~rampgame_cav.strategy.config.StrategyConfig.kernel_params`): they are loaded from numba's disk cache
    (or compiled) before the run, not inside its first step."""
    codes, values = np.zeros(0, dtype=np.int64), np.zeros(0)
    coasted = update_tracks(0, codes, codes, codes, codes, values, values, values, values,
                            np.zeros((0, MEMORY_WIDTH)), codes, 1, 0.02)[1:]
    follow_and_screen(config, 1.0, codes, values, values, values, codes, codes, values, values, values, values,
                      coasted[-1], *coasted[1:-1])
