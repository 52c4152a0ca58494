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
from array import array
import xml.etree.ElementTree as ET
from collections.abc import Sequence
from dataclasses import dataclass, field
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


class ExactSum:
    """A running sum kept exactly, in constant memory: Shewchuk's non-overlapping partials (the algorithm behind
    ``math.fsum``), so ``value()`` is the correctly rounded sum of everything added, the same float as ``math.fsum``
    of the whole list would give, without keeping the list (a run of hours adds 200 values a second)."""

    def __init__(self) -> None:
        self._partials: list[float] = []

    def add(self, x: float) -> None:
        """Add one finite value."""
        partials, i = self._partials, 0
        for y in partials:
            if abs(x) < abs(y):
                x, y = y, x
            high = x + y
            low = y - (high - x)
            if low:
                partials[i] = low
                i += 1
            x = high
        partials[i:] = [x]

    def value(self) -> float:
        """The correctly rounded sum."""
        return math.fsum(self._partials)


@dataclass
class _ClassTotals:
    distance: ExactSum = field(default_factory=ExactSum)  # m, over the steps
    time: ExactSum = field(default_factory=ExactSum)      # s, over the steps


class MetricsCollector:
    """Accumulates one run's metrics step by step."""

    def __init__(self, step_length: float, merge_zone_length: float) -> None:
        self.step_length = step_length
        self.merge_zone_length = merge_zone_length
        self._per_second = max(1, round(1.0 / step_length))
        self._totals = {name: _ClassTotals() for name in CLASSES.values()}
        self.origin: dict[str, int] = {}
        # per vehicle, one entry per second (the run's outputs, kept as C doubles: 32 bytes a vehicle-second, where
        # Python floats in tuples cost about 190)
        self._traces: dict[str, array] = {}                 # mean speed of each finished second
        self._second_sum: dict[str, float] = {}             # the current second's speeds so far
        self._second_steps: dict[str, int] = {}
        self._positions: dict[str, array] = {}              # t, s, lane at its first step of each second, flat
        self.stops: dict[str, int] = {}
        self._stopped: set[str] = set()
        self._last_lane: dict[str, int] = {}
        self.merge_s: dict[str, float] = {}
        self.min_ttc = math.inf
        self.low_ttc_steps = 0
        self._waiting_since: dict[str, int] = {}  # vehicle standing at the zone end -> first step of the wait
        self.max_zone_end_wait_steps = 0
        self.cav_max_zone_end_wait_steps = 0  # the same, CAVs only (the strategy's liveness)

    def observe(self, step: int, ids: Sequence[str], origin: Sequence[int], lane: Sequence[int],
                s: Sequence[float], speed: Sequence[float], length: Sequence[float], is_cav: Sequence[bool]) -> None:
        """One step's states (any vehicle order; ``s`` the front bumpers, ``length`` each vehicle's own)."""
        dt = self.step_length
        if step % self._per_second == 0:
            self._finish_second()
        second_sum, second_steps = self._second_sum, self._second_steps
        per_class: dict[int, list[float]] = {0: [], 1: []}
        for i, vid in enumerate(ids):
            o, v = int(origin[i]), float(speed[i])
            self.origin.setdefault(vid, o)
            per_class[o].append(v)
            if vid in second_steps:
                second_sum[vid] += v
                second_steps[vid] += 1
            else:
                second_sum[vid], second_steps[vid] = v, 1
                self._positions.setdefault(vid, array("d")).extend((step * dt, float(s[i]), int(lane[i])))
            if v < STOP_SPEED:
                if vid not in self._stopped:
                    self._stopped.add(vid)
                    self.stops[vid] = self.stops.get(vid, 0) + 1
            else:
                self._stopped.discard(vid)
            previous = self._last_lane.get(vid)
            ln = int(lane[i])
            if previous == LANE_RAMP and ln != LANE_RAMP:
                self.merge_s[vid] = float(s[i])
            self._last_lane[vid] = ln
            if ln == LANE_RAMP and v < STOP_SPEED and float(s[i]) >= self.merge_zone_length - ZONE_END_REACH:
                waited = step - self._waiting_since.setdefault(vid, step)
                self.max_zone_end_wait_steps = max(self.max_zone_end_wait_steps, waited)
                if is_cav[i]:
                    self.cav_max_zone_end_wait_steps = max(self.cav_max_zone_end_wait_steps, waited)
            else:
                self._waiting_since.pop(vid, None)
        for o, speeds in per_class.items():
            totals = self._totals[CLASSES[o]]
            totals.distance.add(math.fsum(speeds) * dt)
            totals.time.add(len(speeds) * dt)
        self._observe_ttc(np.asarray(lane), np.asarray(s), np.asarray(speed), np.asarray(length, dtype=np.float64))

    def _finish_second(self) -> None:
        """Close the second that just ended: each vehicle seen in it gets its mean speed over it."""
        for vid, total in self._second_sum.items():
            self._traces.setdefault(vid, array("d")).append(total / self._second_steps[vid])
        self._second_sum, self._second_steps = {}, {}

    @property
    def positions(self) -> dict[str, list[tuple[float, float, int]]]:
        """Each vehicle's (t, s, lane) at its first step of each second it was seen in."""
        return {vid: [(flat[k], flat[k + 1], int(flat[k + 2])) for k in range(0, len(flat), 3)]
                for vid, flat in self._positions.items()}

    @property
    def traces(self) -> dict[str, list[float]]:
        """Each vehicle's 1 Hz speed trace (m/s): its mean speed in each second it was seen in, the second
        still under way included."""
        traces = {vid: list(trace) for vid, trace in self._traces.items()}
        for vid, total in self._second_sum.items():
            traces.setdefault(vid, []).append(total / self._second_steps[vid])
        return traces

    def observe_data(self, data: StepData) -> None:
        """One step of the bridge's own data."""
        self.observe(data.step, data.ids, data.origin.tolist(), data.lane.tolist(), data.s.tolist(),
                     data.speed.tolist(), data.length, data.is_cav.tolist())

    def _observe_ttc(self, lane: np.ndarray, s: np.ndarray, speed: np.ndarray, length: np.ndarray) -> None:
        """The time to collision of every follower closing in on its leader in the same lane: the gap between the
        leader's rear (its front less its own length) and the follower's front over the closing speed; a pair that
        touches or overlaps (a gap of 0 or less, as in a collision) has a TTC of 0 whatever the speeds."""
        if len(s) < 2:
            return
        order = np.lexsort((s, lane))
        lane_o, s_o, v_o, length_o = lane[order], s[order], speed[order], length[order]
        same = lane_o[1:] == lane_o[:-1]
        gap = s_o[1:] - s_o[:-1] - length_o[1:]  # leader's front minus follower's front minus the leader's length
        closing = v_o[:-1] - v_o[1:]
        touching = same & (gap <= 0)
        mask = same & (closing > 0) | touching
        if mask.any():
            ttc = np.where(touching[mask], 0.0, gap[mask] / np.where(touching[mask], 1.0, closing[mask]))
            self.min_ttc = min(self.min_ttc, float(ttc.min()))
            self.low_ttc_steps += int((ttc < TTC_LOW).sum())

    def write_trajectories(self, path: Path) -> None:
        """The 1 Hz trajectories of every vehicle, a row per second it was seen in: time, s and lane at its first
        step of that second, and its mean speed over the second (the trace its MOVESTAR fuel is computed from)."""
        positions, traces = self.positions, self.traces
        ids = sorted(positions)
        rows = [(k, t, s_, ln, v) for k, vid in enumerate(ids) for (t, s_, ln), v in zip(positions[vid], traces[vid])]
        data = np.array(rows, dtype=float).reshape(-1, 5)
        np.savez_compressed(path, ids=np.array(ids), origin=np.array([self.origin[v] for v in ids]),
                            vehicle=data[:, 0].astype(np.int32), time=data[:, 1], s=data[:, 2],
                            lane=data[:, 3].astype(np.int8), speed=data[:, 4])

    def result(self, moves: FuelModel) -> dict[str, dict[str, float]]:
        """Per-class speed, fuel, travel time and stops (the metrics.json class sections)."""
        out: dict[str, dict[str, float]] = {}
        traces = self.traces
        for o, name in CLASSES.items():
            vehicles = sorted(v for v, origin in self.origin.items() if origin == o)
            totals = self._totals[name]
            distance, time = totals.distance.value(), totals.time.value()
            out[name] = {
                "vehicles": len(vehicles),
                "avg_speed_mps": distance / time if time else math.nan,
                "fuel_g_per_mile": moves.fuel_g_per_mile(traces[v] for v in vehicles),
                "vmt_miles": distance / METERS_PER_MILE,
                "vht_hours": time / 3600.0,
                "stops_per_vehicle": (sum(self.stops.get(v, 0) for v in vehicles) / len(vehicles)
                                      if vehicles else math.nan),
            }
        merges = np.array(sorted(self.merge_s.values()))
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
    depart_delay_total_s: float  # sum of the insertion delays: the time the class waited before the network


def speed_with_entry_wait(vmt_miles: float, vht_hours: float, entry_wait_s: float) -> float:
    """A class's average speed with its vehicles' insertion delays counted in its time: VMT / (VHT + the waits
    before SUMO could insert them), in m/s (the paper's measure is VMT / VHT, which leaves the wait out)."""
    time = vht_hours * 3600.0 + entry_wait_s
    return vmt_miles * METERS_PER_MILE / time if time > 0 else math.nan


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
            out[name] = TripSummary(0, math.nan, math.nan, math.nan, math.nan, 0.0)
            continue
        length, duration, delay, fuel = (math.fsum(c) for c in zip(*r))
        out[name] = TripSummary(len(r), length / duration, duration / len(r), delay / len(r),
                                (fuel / 1000.0) / (length / METERS_PER_MILE), delay)
    return out
