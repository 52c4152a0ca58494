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
from numba import njit

from rampgame_wire.enums import LANE_RAMP, Origin
from rampgame_wire.records import StepData

from rampgame_fuel import METERS_PER_MILE, FuelModel

CLASSES = {Origin.MAINLINE: "mainline", Origin.RAMP: "ramp"}
_CLASS_CODES = tuple((int(o), name) for o, name in CLASSES.items())  # plain integers: numpy compares them faster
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


NO_LANE = -(1 << 30)  # the last lane of a vehicle not seen yet
RAMP_LANE = int(LANE_RAMP)  # a plain integer, for the compiled kernel


class _VehicleState:
    """Every vehicle's per-step bookkeeping as arrays by its code (the kernels update them in place)."""

    def __init__(self, capacity: int) -> None:
        self.origin = np.full(capacity, -1, dtype=np.int64)     # where it entered (-1: not seen yet)
        self.second_sum = np.zeros(capacity)                     # the current second's speeds, summed
        self.second_steps = np.zeros(capacity, dtype=np.int64)   # and counted (0: not seen in this second)
        self.stopped = np.zeros(capacity, dtype=np.bool_)        # below STOP_SPEED at its last step
        self.stops = np.zeros(capacity, dtype=np.int64)
        self.last_lane = np.full(capacity, NO_LANE, dtype=np.int64)
        self.merged = np.zeros(capacity, dtype=np.bool_)
        self.merge_s = np.zeros(capacity)                        # its front's s when it left the ramp's lane
        self.waiting_since = np.full(capacity, -1, dtype=np.int64)  # first step of its zone-end wait (-1: none)

    def grown(self, capacity: int) -> "_VehicleState":
        """The same state with room for ``capacity`` vehicles."""
        bigger = _VehicleState(capacity)
        for name, values in vars(self).items():
            getattr(bigger, name)[:len(values)] = values
        return bigger


@njit(cache=True)
def observe_vehicles(step: int, codes: np.ndarray, origin: np.ndarray, lane: np.ndarray, s: np.ndarray,
                     speed: np.ndarray, is_cav: np.ndarray, zone: float, origin_of: np.ndarray,
                     second_sum: np.ndarray, second_steps: np.ndarray, stopped: np.ndarray, stops: np.ndarray,
                     last_lane: np.ndarray, merged: np.ndarray, merge_s: np.ndarray, waiting_since: np.ndarray,
                     max_waits: np.ndarray) -> np.ndarray:
    """One step of every vehicle's bookkeeping (the state arrays by code, in place): its class when first seen,
    the current second's speed sum, its stops (each standstill below ``STOP_SPEED`` counted once), where a ramp
    vehicle left the ramp's lane, how long an unmerged one has stood within ``ZONE_END_REACH`` of the zone's end
    (``max_waits``: the longest, any vehicle and CAVs only). Returns which rows are a vehicle's first step in
    this second (a 1 Hz position is kept for them)."""
    first_in_second = np.zeros(len(codes), dtype=np.bool_)
    for i in range(len(codes)):
        c, v, ln = codes[i], speed[i], lane[i]
        if origin_of[c] < 0:
            origin_of[c] = origin[i]
        if second_steps[c] > 0:
            second_sum[c] += v
            second_steps[c] += 1
        else:
            second_sum[c], second_steps[c] = v, 1
            first_in_second[i] = True
        if v < STOP_SPEED:
            if not stopped[c]:
                stopped[c] = True
                stops[c] += 1
        else:
            stopped[c] = False
        if last_lane[c] == RAMP_LANE and ln != RAMP_LANE:
            merged[c], merge_s[c] = True, s[i]
        last_lane[c] = ln
        if ln == RAMP_LANE and v < STOP_SPEED and s[i] >= zone - ZONE_END_REACH:
            if waiting_since[c] < 0:
                waiting_since[c] = step
            waited = step - waiting_since[c]
            max_waits[0] = max(max_waits[0], waited)
            if is_cav[i]:
                max_waits[1] = max(max_waits[1], waited)
        else:
            waiting_since[c] = -1
    return first_in_second


@njit(cache=True)
def step_ttc(lane: np.ndarray, s: np.ndarray, speed: np.ndarray, length: np.ndarray) -> tuple[float, int]:
    """The least time to collision of the step and how many pairs are below ``TTC_LOW``: every follower closing
    in on its leader in the same lane, the gap from its front to the leader's rear (the leader's front less the
    leader's own length) over the closing speed; a pair that touches or overlaps (a gap of 0 or less, as in a
    collision) has a TTC of 0 whatever the speeds. (inf, 0) without such a pair."""
    least, low = np.inf, 0
    if len(s) < 2:
        return least, low
    by_s = np.argsort(s, kind="mergesort")  # then by lane, stably: sorted by (lane, s)
    order = by_s[np.argsort(lane[by_s], kind="mergesort")]
    for k in range(len(order) - 1):
        follower, leader = order[k], order[k + 1]
        if lane[follower] != lane[leader]:
            continue
        gap = s[leader] - s[follower] - length[leader]
        closing = speed[follower] - speed[leader]
        if gap <= 0:
            ttc = 0.0
        elif closing > 0:
            ttc = gap / closing
        else:
            continue
        least = min(least, ttc)
        if ttc < TTC_LOW:
            low += 1
    return least, low


def _load_kernels() -> None:
    """Call the kernels once on the argument types the collector passes: loaded from numba's disk cache (or
    compiled) before a run's first step."""
    state, none, values = _VehicleState(1), np.zeros(0, dtype=np.int64), np.zeros(0)
    observe_vehicles(0, none, none, none, values, values, np.zeros(0, dtype=np.bool_), 1.0, state.origin,
                     state.second_sum, state.second_steps, state.stopped, state.stops, state.last_lane, state.merged,
                     state.merge_s, state.waiting_since, np.zeros(2, dtype=np.int64))
    step_ttc(none, values, values, values)


class MetricsCollector:
    """Accumulates one run's metrics step by step.

    Every vehicle gets an integer code when first seen; its per-step bookkeeping (stops, merges, zone-end waits,
    the current second's speeds) is kept in arrays by code and updated by the compiled :func:`observe_vehicles`,
    the time to collision by :func:`step_ttc`; the exact per-class sums and the 1 Hz outputs stay here."""

    def __init__(self, step_length: float, merge_zone_length: float) -> None:
        self.step_length = step_length
        self.merge_zone_length = merge_zone_length
        self._per_second = max(1, round(1.0 / step_length))
        self._totals = {name: _ClassTotals() for name in CLASSES.values()}
        self._codes: dict[str, int] = {}
        self._ids: list[str] = []  # code -> vehicle id
        self._state = _VehicleState(0)
        # per vehicle, one entry per second (the run's outputs, kept as C doubles: 32 bytes a vehicle-second, where
        # Python floats in tuples cost about 190)
        self._traces: dict[str, array] = {}                 # mean speed of each finished second
        self._positions: dict[str, array] = {}              # t, s, lane at its first step of each second, flat
        self.min_ttc = math.inf
        self.low_ttc_steps = 0
        self._max_waits = np.zeros(2, dtype=np.int64)  # the longest zone-end wait (steps): any vehicle, CAVs only
        _load_kernels()

    @property
    def origin(self) -> dict[str, int]:
        """Every vehicle seen, by id: where it entered (:class:`~rampgame_wire.enums.Origin`)."""
        return dict(zip(self._ids, self._state.origin[:len(self._ids)].tolist()))

    @property
    def stops(self) -> dict[str, int]:
        """The vehicles that stopped (below ``STOP_SPEED``), by id: how many times."""
        counts = self._state.stops[:len(self._ids)]
        return {self._ids[code]: int(counts[code]) for code in np.flatnonzero(counts)}

    @property
    def merge_s(self) -> dict[str, float]:
        """The ramp vehicles that merged, by id: their front's s at the step they left the ramp's lane."""
        state = self._state
        return {self._ids[code]: float(state.merge_s[code]) for code in np.flatnonzero(state.merged[:len(self._ids)])}

    @property
    def max_zone_end_wait_steps(self) -> int:
        """The longest any vehicle stood at the end of the merging zone, in steps."""
        return int(self._max_waits[0])

    @property
    def cav_max_zone_end_wait_steps(self) -> int:
        """The same, CAVs only (the strategy's liveness)."""
        return int(self._max_waits[1])

    def observe(self, step: int, ids: Sequence[str], origin: Sequence[int], lane: Sequence[int],
                s: Sequence[float], speed: Sequence[float], length: Sequence[float], is_cav: Sequence[bool]) -> None:
        """One step's states (any vehicle order; ``s`` the front bumpers, ``length`` each vehicle's own)."""
        dt = self.step_length
        if step % self._per_second == 0:
            self._finish_second()
        if len(ids) == 0:  # an empty road adds nothing: its sums would gain 0.0, its TTC none
            return
        codes = self._encode(ids)
        origin_a, lane_a = np.asarray(origin, dtype=np.int64), np.asarray(lane, dtype=np.int64)
        s_a, speed_a = np.asarray(s, dtype=np.float64), np.asarray(speed, dtype=np.float64)
        state = self._state
        first_in_second = observe_vehicles(
            step, codes, origin_a, lane_a, s_a, speed_a, np.asarray(is_cav, dtype=np.bool_), self.merge_zone_length,
            state.origin, state.second_sum, state.second_steps, state.stopped, state.stops, state.last_lane,
            state.merged, state.merge_s, state.waiting_since, self._max_waits)
        for i in np.flatnonzero(first_in_second).tolist():
            self._positions.setdefault(ids[i], array("d")).extend((step * dt, float(s_a[i]), int(lane_a[i])))
        for o, name in _CLASS_CODES:
            speeds = speed_a[origin_a == o]
            totals = self._totals[name]
            totals.distance.add(math.fsum(speeds.tolist()) * dt)
            totals.time.add(len(speeds) * dt)
        ttc, low = step_ttc(lane_a, s_a, speed_a, np.asarray(length, dtype=np.float64))
        self.min_ttc = min(self.min_ttc, ttc)
        self.low_ttc_steps += low

    def _encode(self, ids: Sequence[str]) -> np.ndarray:
        codes = self._codes
        for vehicle_id in ids:
            if vehicle_id not in codes:
                codes[vehicle_id] = len(self._ids)
                self._ids.append(vehicle_id)
        if len(self._ids) > len(self._state.origin):
            self._state = self._state.grown(2 * len(self._ids))
        return np.fromiter(map(codes.__getitem__, ids), dtype=np.int64, count=len(ids))

    def _finish_second(self) -> None:
        """Close the second that just ended: each vehicle seen in it gets its mean speed over it."""
        state = self._state
        for code in np.flatnonzero(state.second_steps).tolist():
            self._traces.setdefault(self._ids[code], array("d")).append(
                float(state.second_sum[code]) / int(state.second_steps[code]))
        state.second_steps[:] = 0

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
        state = self._state
        for code in np.flatnonzero(state.second_steps).tolist():
            traces.setdefault(self._ids[code], []).append(float(state.second_sum[code]) / int(state.second_steps[code]))
        return traces

    def observe_data(self, data: StepData) -> None:
        """One step of the bridge's own data."""
        self.observe(data.step, data.ids, data.origin, data.lane, data.s, data.speed, data.length, data.is_cav)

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
