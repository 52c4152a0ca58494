"""Per-class metrics of one run from the per-step vehicle states (paper, Tables 4-5).

A :class:`MetricsCollector` observes every step's ground truth (from the bridge's own StepData,
in direct mode and in the ROS graph alike, or from a recorded bag) and accumulates:
vehicle-miles and vehicle-hours per class (ramp / mainline, by where the vehicle entered),
each vehicle's 1 Hz speed trace (for MOVESTAR fuel: the mean speed of each whole second of simulation
time it was seen in, as MOVESTAR's ``sbsSpd.m`` makes second-by-second data of sub-second data), stops,
time-to-collision to the leader, and where ramp vehicles merged. Sums are exact per step
(``math.fsum``), so the result does not depend on the order vehicles arrive in: both modes give the
same bytes.
"""

from __future__ import annotations

import json
import math
import xml.etree.ElementTree as ET
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from rampgame_wire.enums import LANE_RAMP, Origin
from rampgame_wire.records import StepData

from rampgame_fuel import METERS_PER_MILE, FuelModel

CLASSES = {Origin.MAINLINE: "mainline", Origin.RAMP: "ramp"}
STOP_SPEED = 0.1  # m/s
TTC_LOW = 1.5     # s, counted as a low-TTC vehicle-step
COLLECTED_FILE = "collected_metrics.json"
TRAJECTORIES_FILE = "trajectories.npz"
VEHICLES_FILE = "vehicles.json"  # the ramp vehicles of a graph run, for the classes of SUMO's tripinfo
ZONE_END_REACH = 10.0  # m: an unmerged ramp vehicle this close to the end of the merging zone is "at the end"


NO_LANE = np.iinfo(np.int16).max  # a vehicle's lane before it was first seen


class MetricsCollector:
    """Accumulates one run's metrics step by step.

    Each vehicle gets an integer code when first seen; its running state (the current second's speed sum, whether
    it stands, its last lane, since when it waits at the zone end) lives in arrays indexed by that code, so a step
    costs a few array operations, not a loop over its vehicles. What is kept per second (a vehicle's mean speed and
    its first position in that second) is appended as one block of rows per second."""

    def __init__(self, step_length: float, merge_zone_length: float) -> None:
        self.step_length = step_length
        self.merge_zone_length = merge_zone_length
        self._per_second = max(1, round(1.0 / step_length))
        self._distance: dict[str, list[float]] = {name: [] for name in CLASSES.values()}  # m, per step
        self._time: dict[str, list[float]] = {name: [] for name in CLASSES.values()}      # s, per step
        self._codes: dict[str, int] = {}
        self._ids: list[str] = []
        size = 0
        self._origin = np.zeros(size, dtype=np.int8)
        self._second_sum = np.zeros(size)                     # the current second's speeds so far
        self._second_steps = np.zeros(size, dtype=np.int64)
        self._stopped = np.zeros(size, dtype=bool)
        self._stops = np.zeros(size, dtype=np.int64)
        self._last_lane = np.zeros(size, dtype=np.int16)
        self._merged = np.zeros(size, dtype=bool)
        self._merge_s = np.zeros(size)
        self._waiting_since = np.zeros(size, dtype=np.int64)  # first step of a zone-end wait, -1: not waiting
        self._trace_rows: list[tuple[np.ndarray, np.ndarray]] = []  # (codes, mean speed) of each finished second
        self._position_rows: list[tuple[np.ndarray, float, np.ndarray, np.ndarray]] = []  # (codes, t, s, lane)
        self.min_ttc = math.inf
        self.low_ttc_steps = 0
        self.max_zone_end_wait_steps = 0
        self.cav_max_zone_end_wait_steps = 0  # the same, CAVs only (the strategy's liveness)

    def _encode(self, ids: Sequence[str], origin: np.ndarray) -> np.ndarray:
        """The vehicles' codes; a new vehicle gets the next one, with its origin."""
        codes = self._codes
        try:
            return np.fromiter(map(codes.__getitem__, ids), dtype=np.int64, count=len(ids))
        except KeyError:
            pass
        fresh = [i for i, vid in enumerate(ids) if vid not in codes]
        first = len(self._ids)
        for i in fresh:
            codes[ids[i]] = len(self._ids)
            self._ids.append(ids[i])
        if len(self._ids) > len(self._origin):
            self._grow(max(64, 2 * len(self._ids)))
        self._origin[first:len(self._ids)] = origin[fresh]
        return np.fromiter(map(codes.__getitem__, ids), dtype=np.int64, count=len(ids))

    def _grow(self, size: int) -> None:
        def grown(a: np.ndarray, fill) -> np.ndarray:
            out = np.full(size, fill, dtype=a.dtype)
            out[:len(a)] = a
            return out
        self._origin, self._second_sum = grown(self._origin, 0), grown(self._second_sum, 0.0)
        self._second_steps, self._stopped = grown(self._second_steps, 0), grown(self._stopped, False)
        self._stops, self._last_lane = grown(self._stops, 0), grown(self._last_lane, NO_LANE)
        self._merged, self._merge_s = grown(self._merged, False), grown(self._merge_s, 0.0)
        self._waiting_since = grown(self._waiting_since, -1)

    def observe(self, step: int, ids: Sequence[str], origin: Sequence[int], lane: Sequence[int],
                s: Sequence[float], speed: Sequence[float], is_cav: Sequence[bool]) -> None:
        """One step's states (any vehicle order)."""
        dt = self.step_length
        if step % self._per_second == 0:
            self._finish_second()
        origin, lane = np.asarray(origin, dtype=np.int8), np.asarray(lane, dtype=np.int16)
        s, speed = np.asarray(s, dtype=np.float64), np.asarray(speed, dtype=np.float64)
        code = self._encode(ids, origin)
        for o, name in CLASSES.items():
            speeds = speed[origin == o].tolist()
            self._distance[name].append(math.fsum(speeds) * dt)
            self._time[name].append(len(speeds) * dt)
        first = self._second_steps[code] == 0  # its first step in this second: where it is
        if first.any():
            self._position_rows.append((code[first], step * dt, s[first], lane[first]))
        self._second_sum[code] += speed
        self._second_steps[code] += 1
        stopped = speed < STOP_SPEED
        self._stops[code[stopped & ~self._stopped[code]]] += 1
        self._stopped[code] = stopped
        merged = (self._last_lane[code] == LANE_RAMP) & (lane != LANE_RAMP)
        if merged.any():
            self._merged[code[merged]] = True
            self._merge_s[code[merged]] = s[merged]
        self._last_lane[code] = lane
        waiting = (lane == LANE_RAMP) & stopped & (s >= self.merge_zone_length - ZONE_END_REACH)
        since = self._waiting_since[code]
        since = np.where(waiting, np.where(since < 0, step, since), -1)
        self._waiting_since[code] = since
        if waiting.any():
            waited = step - since[waiting]
            self.max_zone_end_wait_steps = max(self.max_zone_end_wait_steps, int(waited.max()))
            cav = np.asarray(is_cav, dtype=bool)[waiting]
            if cav.any():
                self.cav_max_zone_end_wait_steps = max(self.cav_max_zone_end_wait_steps, int(waited[cav].max()))
        self._observe_ttc(lane, s, speed)

    def _finish_second(self) -> None:
        """Close the second that just ended: each vehicle seen in it gets its mean speed over it."""
        seen = np.flatnonzero(self._second_steps[:len(self._ids)])
        if len(seen):
            self._trace_rows.append((seen, self._second_sum[seen] / self._second_steps[seen]))
            self._second_sum[seen] = 0.0
            self._second_steps[seen] = 0

    def _by_vehicle(self, rows: list[tuple], columns: int) -> dict[str, list]:
        """Rows of (codes, column...) blocks grouped per vehicle id, each vehicle's in the order they came."""
        if not rows:
            return {}
        codes = np.concatenate([r[0] for r in rows])
        values = [np.concatenate([np.broadcast_to(r[k], r[0].shape) for r in rows]).tolist()
                  for k in range(1, 1 + columns)]
        grouped: dict[str, list] = {}
        ids = self._ids
        for j in np.argsort(codes, kind="stable").tolist():
            grouped.setdefault(ids[codes[j]], []).append(values[0][j] if columns == 1
                                                         else tuple(v[j] for v in values))
        return grouped

    @property
    def traces(self) -> dict[str, list[float]]:
        """Each vehicle's 1 Hz speed trace (m/s): its mean speed in each second it was seen in, the second
        still under way included."""
        under_way = np.flatnonzero(self._second_steps[:len(self._ids)])
        rows = self._trace_rows + ([(under_way, self._second_sum[under_way] / self._second_steps[under_way])]
                                   if len(under_way) else [])
        return self._by_vehicle(rows, 1)

    @property
    def positions(self) -> dict[str, list[tuple[float, float, int]]]:
        """Each vehicle's (t, s, lane) at its first step of each second it was seen in."""
        return self._by_vehicle(self._position_rows, 3)

    @property
    def origin(self) -> dict[str, int]:
        """Each vehicle's class (Origin), as first seen."""
        return dict(zip(self._ids, self._origin[:len(self._ids)].tolist()))

    @property
    def stops(self) -> dict[str, int]:
        """The stops of each vehicle that stopped."""
        counts = self._stops[:len(self._ids)]
        return {self._ids[c]: int(counts[c]) for c in np.flatnonzero(counts).tolist()}

    @property
    def merge_s(self) -> dict[str, float]:
        """Where each ramp vehicle that merged left the ramp lane (m, its front)."""
        return {self._ids[c]: float(self._merge_s[c]) for c in np.flatnonzero(self._merged[:len(self._ids)]).tolist()}

    def observe_data(self, data: StepData) -> None:
        """One step of the bridge's own data."""
        self.observe(data.step, data.ids, data.origin, data.lane, data.s, data.speed, data.is_cav)

    def _observe_ttc(self, lane: np.ndarray, s: np.ndarray, speed: np.ndarray) -> None:
        if len(s) < 2:
            return
        order = np.lexsort((s, lane))
        lane_o, s_o, v_o = lane[order], s[order], speed[order]
        same = lane_o[1:] == lane_o[:-1]
        gap = s_o[1:] - s_o[:-1] - 5.0  # leader's front minus follower's front minus a 5 m car
        closing = v_o[:-1] - v_o[1:]
        mask = same & (closing > 0)
        if mask.any():
            ttc = gap[mask] / closing[mask]
            self.min_ttc = min(self.min_ttc, float(ttc.min()))
            self.low_ttc_steps += int((ttc < TTC_LOW).sum())

    def write_trajectories(self, path: Path) -> None:
        """The 1 Hz trajectories of every vehicle, a row per second it was seen in: time, s and lane at its first
        step of that second, and its mean speed over the second (the trace its MOVESTAR fuel is computed from)."""
        positions, traces = self.positions, self.traces
        ids = sorted(positions)
        rows = [(k, t, s_, ln, v) for k, vid in enumerate(ids)
                for (t, s_, ln), v in zip(positions[vid], traces[vid])]
        data = np.array(rows, dtype=float).reshape(-1, 5)
        np.savez_compressed(path, ids=np.array(ids), origin=np.array([self.origin[v] for v in ids]),
                            vehicle=data[:, 0].astype(np.int32), time=data[:, 1], s=data[:, 2],
                            lane=data[:, 3].astype(np.int8), speed=data[:, 4])

    def result(self, moves: FuelModel) -> dict[str, dict[str, float]]:
        """Per-class speed, fuel, travel time and stops (the metrics.json class sections)."""
        out: dict[str, dict[str, float]] = {}
        traces, stops = self.traces, self.stops
        for o, name in CLASSES.items():
            vehicles = sorted(v for v, origin in self.origin.items() if origin == o)
            distance, time = math.fsum(self._distance[name]), math.fsum(self._time[name])
            out[name] = {
                "vehicles": len(vehicles),
                "avg_speed_mps": distance / time if time else math.nan,
                "fuel_g_per_mile": moves.fuel_g_per_mile(traces[v] for v in vehicles),
                "vmt_miles": distance / METERS_PER_MILE,
                "vht_hours": time / 3600.0,
                "stops_per_vehicle": (sum(stops.get(v, 0) for v in vehicles) / len(vehicles)
                                      if vehicles else math.nan),
            }
        merges = np.sort(self._merge_s[:len(self._ids)][self._merged[:len(self._ids)]])
        out["merge"] = {
            "merged": len(merges),
            "within_zone": int(((merges >= 0) & (merges < self.merge_zone_length)).sum()) if len(merges) else 0,
            "s_mean_m": float(merges.mean()) if len(merges) else math.nan,
            "s_min_m": float(merges.min()) if len(merges) else math.nan,
            "s_max_m": float(merges.max()) if len(merges) else math.nan,
        }
        out["safety"] = {"min_ttc_s": self.min_ttc, "low_ttc_vehicle_steps": self.low_ttc_steps,
                         "max_zone_end_wait_s": self.max_zone_end_wait_steps * self.step_length,
                         "cav_max_zone_end_wait_s": self.cav_max_zone_end_wait_steps * self.step_length}
        return out

    def write(self, folder: Path, moves: FuelModel) -> None:
        """The run's collected metrics (``COLLECTED_FILE``) and its 1 Hz trajectories into ``folder``."""
        (folder / COLLECTED_FILE).write_text(json.dumps(self.result(moves)) + "\n")
        self.write_trajectories(folder / TRAJECTORIES_FILE)


@dataclass(frozen=True)
class TripSummary:
    """SUMO's own view of a class (tripinfo): for cross-checks and HBEFA fuel."""

    vehicles: int
    avg_speed_mps: float       # sum routeLength / sum duration
    travel_time_s: float       # mean duration
    depart_delay_s: float      # mean insertion delay
    hbefa_fuel_g_per_mile: float


def tripinfo_summary(tripinfo: Path, origin_of) -> dict[str, TripSummary]:
    """Per-class summary of SUMO's tripinfo output (``origin_of(vehicle id) -> 0 or 1``)."""
    rows: dict[str, list[tuple[float, float, float, float]]] = {name: [] for name in CLASSES.values()}
    for trip in ET.parse(tripinfo).getroot().iter("tripinfo"):
        emissions = trip.find("emissions")
        fuel_mg = float(emissions.get("fuel_abs")) if emissions is not None else math.nan
        rows[CLASSES[origin_of(trip.get("id"))]].append(
            (float(trip.get("routeLength")), float(trip.get("duration")), float(trip.get("departDelay")), fuel_mg))
    out = {}
    for name, r in rows.items():
        if not r:
            out[name] = TripSummary(0, math.nan, math.nan, math.nan, math.nan)
            continue
        length, duration, delay, fuel = (math.fsum(c) for c in zip(*r))
        out[name] = TripSummary(len(r), length / duration, duration / len(r), delay / len(r),
                                (fuel / 1000.0) / (length / METERS_PER_MILE))
    return out
