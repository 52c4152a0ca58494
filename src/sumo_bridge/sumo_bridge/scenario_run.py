"""One scenario run without ROS: SUMO, the radar and the V2V channel, stepped in lockstep with the CAVs.

:class:`ScenarioRun` owns the simulation. Each step ``k`` it exposes :class:`StepData` (the
ground truth of every vehicle, the radar returns of every CAV, the V2V messages due at k)
and takes the CAVs' commands for step k in :meth:`ScenarioRun.advance`: valid commands are
applied for exactly the next step, a CAV without one is handed to SUMO's driver model for
that step, bad ones are rejected and counted. The ``sumo_bridge`` node publishes StepData
over DDS; the direct runner hands it to the agents in-process. Both drive this same class.
"""

from __future__ import annotations

import dataclasses
import logging
import math
from dataclasses import dataclass, field
from itertools import chain
from pathlib import Path

import numpy as np

from rampgame_wire.enums import FALLBACK_RGBA, ROLE_RGBA, Origin, Role, rgba_255
from rampgame_wire.records import Command, Delivery, StepData

from sumo_bridge.command_checks import clamped, held_speed, rejection
from sumo_bridge.demand import CAV_TYPE, Departure, departures, routes_xml, with_human_driver
from sumo_bridge.frame import MergeFrame, build_frame
from sumo_bridge.network import build_network
from sumo_bridge.progress import Progress
from sumo_bridge.radar import Radar
from sumo_bridge.scenario import ScenarioConfig
from sumo_bridge.simulation import SumoOptions, SumoSimulation, VehicleSample
from sumo_bridge.v2v import V2VChannel

LOG = logging.getLogger("sumo_bridge")
ROLE_COLORS = {role: rgba_255(rgba) for role, rgba in ROLE_RGBA.items()}  # sumo-gui 0-255, as the markers
FALLBACK_COLOR = rgba_255(FALLBACK_RGBA)
RADAR_RANGE_COLOR = (0, 200, 255, 40)  # translucent: the road stays visible under it
EMERGENCY_MARGIN = 0.01  # m/s^2 beyond vehicles.decel before a braking counts as an emergency


@dataclass(frozen=True, slots=True)
class DriverInput:
    """A person's input for the human-driven vehicle (DriverInput.msg)."""

    acceleration: float = 0.0   # m/s^2, held until the next input
    lane_change: int = 0        # +1 left, -1 right, 0 keep: performed once


@dataclass
class RunCounters:
    """What happened in the run so far (the run's health figures)."""

    inserted: int = 0
    arrived: int = 0
    collisions: int = 0
    cav_collisions: int = 0
    teleports: int = 0
    cav_teleports: int = 0
    emergency_brakes: int = 0       # onsets of braking beyond vehicles.decel (into the emergency range)
    cav_emergency_brakes: int = 0
    fallback_steps: int = 0
    rejected_commands: int = 0
    clamped_commands: int = 0
    invalid_lane_changes: int = 0
    controlled_steps: int = 0
    human_steps: int = 0            # steps the human-driven vehicle was driven by its person's input
    signalled_steps: int = 0        # CAV-steps whose merge wish SUMO's drivers could see
    uncommanded_lane_changes: int = 0  # lane changes of a commanded vehicle that its command did not ask for
    speed_mismatches: int = 0       # commanded vehicle-steps whose end speed differs from the command


@dataclass(slots=True)
class AppliedCommands:
    """What :meth:`ScenarioRun.advance` did with one step's commands."""

    missing: list[str] = field(default_factory=list)
    rejected: list[tuple[str, str]] = field(default_factory=list)  # (vehicle id, reason)
    applied: list[Command] = field(default_factory=list)  # in the order of the step's active CAVs


class ScenarioRun:
    """One scenario run: SUMO, the radar and the V2V channel, advanced step by step."""

    def __init__(self, scenario: ScenarioConfig, work_dir: Path, demand: list[Departure] | None = None) -> None:
        """``demand``: the vehicles to run instead of the ones ``scenario.demand`` draws (a scripted case)."""
        self.scenario = scenario
        self.work_dir = Path(work_dir)
        self.work_dir.mkdir(parents=True, exist_ok=True)
        source = scenario.network
        net_file = Path(source.net_file) if source.net_file else build_network(source.geometry, self.work_dir)
        self.net_file = net_file.resolve()
        self.routes = source.routes()
        self.frame: MergeFrame = build_frame(net_file, self.routes)
        drawn = departures(scenario.demand, self.frame.mainline_lanes) if demand is None else demand
        self.departures: list[Departure] = with_human_driver(drawn, scenario.bridge.human_vehicle)
        self._origin = {d.vehicle_id: d.origin for d in self.departures}
        self._due = np.sort([d.time for d in self.departures])  # departure times, for the backlog
        self._cav_ids = {d.vehicle_id for d in self.departures if d.type_id == CAV_TYPE}
        route_file = self.work_dir / "scenario.rou.xml"
        route_file.write_text(routes_xml(scenario.demand, scenario.vehicles, self.departures,
                                         self.frame.speed_limit, self.routes))
        self.tripinfo_file = self.work_dir / "tripinfo.xml"
        bridge = scenario.bridge
        self.sim = SumoSimulation(SumoOptions(net_file=net_file, route_file=route_file, step_length=bridge.step_length,
                                              seed=scenario.demand.seed, gui=bridge.gui,
                                              tripinfo_file=self.tripinfo_file))
        self.radar = Radar(scenario.radar, scenario.demand.seed)
        self.channel = V2VChannel(scenario.v2v, scenario.demand.seed)
        self.counters = RunCounters()
        self.finished = False
        self.truncated = False
        self._controlled: set[str] = set()
        self._lease: dict[str, str] = {}  # CAV -> the host whose command drove it in the last step
        self._braking_hard: set[str] = set()
        self._signalling: set[str] = set()            # controlled CAVs whose merge wish SUMO shows
        self._held: dict[str, tuple[int, float, bool]] = {}  # vehicle -> (lane, end speed, lane change asked)
        self._seen_collisions: set[tuple[str, str]] = set()
        self.collided: tuple[str, ...] = ()  # the vehicles of the collisions first seen in the last step
        self._samples: dict[str, VehicleSample] = {}
        self.human_vehicle = scenario.bridge.human_vehicle
        self._driver_input: DriverInput | None = None  # SUMO drives the human's vehicle until the first input
        self._empty_road: tuple | None = None  # an empty road's columns and radar (the first step's, at least)
        self.current = self._step_data(0, 0.0, (), (), set(), ())
        self._index = self.current.index

    def progress(self) -> Progress:
        """How far the run is."""
        return Progress(self.current.time, self.scenario.demand.duration, self.counters.inserted,
                        len(self.departures), len(self.current.ids))

    def waiting(self) -> int:
        """The vehicles due at the entries by now and not yet inserted by SUMO (the backlog)."""
        return int(np.searchsorted(self._due, self.current.time, side="right")) - self.counters.inserted

    def host_of(self, vehicle_id: str) -> str | None:
        """The host whose command drove the CAV in the last step (its lease), or None."""
        return self._lease.get(vehicle_id)

    def drive_human(self, driver_input: DriverInput) -> None:
        """Take a person's input for the human-driven vehicle (applied from the next step on); a lane
        change asked for and not yet performed survives a newer input without one."""
        pending = self._driver_input.lane_change if self._driver_input is not None else 0
        self._driver_input = dataclasses.replace(driver_input, lane_change=driver_input.lane_change or pending)

    # -- stepping ---------------------------------------------------------------------
    def check(self, command: Command) -> str | None:
        """Why ``command`` cannot be applied at the current step, or None when it can."""
        vehicle_id = command.vehicle_id
        return rejection(command, self.current.step, vehicle_id in self._cav_ids, vehicle_id in self._samples,
                         self._lease.get(vehicle_id))

    def advance(self, commands: list[Command], declared_v2v: list[tuple[str, str, int]] = ()) -> AppliedCommands:
        """Apply step k's commands and V2V declarations, step SUMO once, and expose step k+1."""
        outcome = AppliedCommands()
        accepted: dict[str, Command] = {}
        for command in commands:
            reason = self.check(command)
            if reason is None and command.vehicle_id in accepted:
                reason = "duplicate command"
            if reason is not None:
                outcome.rejected.append((command.vehicle_id, reason))
                self.counters.rejected_commands += 1
                continue
            accepted[command.vehicle_id] = command
            self._lease[command.vehicle_id] = command.host
        applied = outcome.applied
        for vehicle_id in self.current.active_cavs:
            command = accepted.get(vehicle_id)
            if command is None:
                outcome.missing.append(vehicle_id)
                self._fall_back(vehicle_id)
            else:
                applied.append(command)
        self._apply(applied)
        if declared_v2v:  # the map positions of the vehicles that sent or are sent V2V (for the radio range)
            samples = self._samples
            involved = {v for sender, recipient, _ in declared_v2v for v in (sender, recipient) if v in samples}
            positions = {v: (samples[v].x, samples[v].y) for v in involved}
            self.channel.submit(self.current.step, list(declared_v2v), positions, set(self.current.active_cavs))
        self._step_sumo()
        return outcome

    def _apply(self, commands: list[Command]) -> None:
        """Hold the commanded CAVs (and the human-driven vehicle on its person's input) for the next step, start
        the lane changes asked for, show the signalled wishes. Plain Python over the step's few commands: numpy's
        fixed cost per call is more than this loop's at up to a few dozen CAVs (``bench_direct.py``)."""
        vehicles, samples = self.scenario.vehicles, self._samples
        if not commands and (self._driver_input is None or self.human_vehicle not in samples):
            self._held = {}  # nothing to hold, nothing to change or signal
            return
        vehicle_ids, accelerations = [], []
        lane_changes: dict[int, int] = {}  # position in vehicle_ids -> SUMO lane index
        for k, command in enumerate(commands):
            a = command.acceleration
            if clamped(a, vehicles) != a:
                self.counters.clamped_commands += 1
            vehicle_ids.append(command.vehicle_id)
            accelerations.append(a)
            if command.target_lane is not None:
                lane_index = self._lane_change_index(samples[command.vehicle_id], command.target_lane)
                if lane_index is None:
                    self.counters.invalid_lane_changes += 1
                else:
                    lane_changes[k] = lane_index
        if self._driver_input is not None and self.human_vehicle in samples:
            lane_index = self._human_lane_change()
            if lane_index is not None:
                lane_changes[len(vehicle_ids)] = lane_index
            vehicle_ids.append(self.human_vehicle)
            accelerations.append(self._driver_input.acceleration)
            self.counters.human_steps += 1
        end_speeds = self._hold(vehicle_ids, accelerations, lane_changes)
        for k, command in enumerate(commands):
            if command.signal_lane is not None or command.vehicle_id in self._signalling:  # else silent: nothing to do
                self._signal(command, k not in lane_changes, end_speeds[k])
        self.counters.controlled_steps += len(commands)
        if self.scenario.bridge.gui:
            for command in commands:
                self.sim.set_color(command.vehicle_id, ROLE_COLORS.get(command.role, ROLE_COLORS[Role.FREE]))

    def _hold(self, vehicle_ids: list[str], accelerations: list[float], lane_changes: dict[int, int]) -> list[float]:
        """Take the vehicles from SUMO's driver if needed, hold each one's acceleration (clamped) for one step
        within the vehicle's speed range (speed mode 0 does not cap it), start the lane changes; the end speeds."""
        vehicles, dt, samples, lanes = self.scenario.vehicles, self.scenario.bridge.step_length, self._samples, \
            self.frame.lane_tables
        end_speeds, held = [], {}
        for k, (vehicle_id, a) in enumerate(zip(vehicle_ids, accelerations)):
            if vehicle_id not in self._controlled:
                self.sim.take_control(vehicle_id)
                self._controlled.add(vehicle_id)
            sample = samples[vehicle_id]
            end_speed = held_speed(sample.speed, a, vehicles, dt)
            end_speeds.append(end_speed)
            held[vehicle_id] = (lanes[sample.edge][sample.lane_index], end_speed, k in lane_changes)
        self.sim.hold_speeds(vehicle_ids, end_speeds)
        for k, lane_index in lane_changes.items():
            self.sim.change_lane(vehicle_ids[k], lane_index)
        self._held = held
        return end_speeds

    def _signal(self, command: Command, may_signal: bool, end_speed: float) -> None:
        """Show the CAV's signalled wish to SUMO's drivers while SUMO cannot act on it itself.

        SUMO's LC2013 informs the target lane's follower (which then slows down, follows the CAV or moves
        over, as for any human) only while the change is blocked, and performs it as soon as its gap
        test passes: the CAV would no longer be moved by its strategy alone. So the wish is shown only
        while that test cannot pass at the next step (:meth:`_follower_cannot_stop`). With
        ``bridge.humans_yield_to_cavs`` off, no wish, or a lane change commanded now, the CAV is silent."""
        vehicle_id = command.vehicle_id
        on = False
        if may_signal and command.signal_lane is not None and self.scenario.bridge.humans_yield_to_cavs:
            on = self._follower_cannot_stop(vehicle_id, command.signal_lane, end_speed)
        if on != (vehicle_id in self._signalling):
            self.sim.signal(vehicle_id, on)
            if on:
                self._signalling.add(vehicle_id)
            else:
                self._signalling.discard(vehicle_id)
        self.counters.signalled_steps += on

    def _follower_cannot_stop(self, vehicle_id: str, lane: int, end_speed: float) -> bool:
        """Whether the nearest vehicle behind the CAV's front in logical ``lane`` could not stop behind the
        CAV (held at ``end_speed``) even at its full deceleration, after the next step whatever it does in that
        step.

        SUMO's gap test for the CAV's change then fails for sure: it asks the follower for at least
        ``minGap + (v_f^2 - v^2) / (2 decel)`` behind the CAV, and exactly that of a follower braking in
        the step (``MSCFModel::getSecureGap`` drops the headway term then), so the band is also the widest
        one: beyond it SUMO may let the CAV in, as it lets a human in. Bounds over the step: the CAV ends
        at its commanded speed, the follower brakes at most at its emergency deceleration; 0.5 m covers
        SUMO's discrete brake distance. Only while both are on the merging zone's edge, where SUMO pairs
        them directly."""
        data, vehicles = self.current, self.scenario.vehicles
        i = self._index[vehicle_id]
        candidates = np.flatnonzero((data.lane == lane) & (data.s <= data.s[i]))
        if len(candidates) == 0:
            return False
        f = candidates[np.argmax(data.s[candidates])]
        if data.s[i] - data.length[i] < 0.0 or data.s[f] < 0.0:
            return False  # either one (partly) upstream of the merging zone: SUMO may not pair them
        dt = self.scenario.bridge.step_length
        follower_speed = max(0.0, data.speed[f] - vehicles.emergency_decel * dt)
        gap = data.s[i] - data.length[i] - data.s[f] - vehicles.min_gap
        gap += max(0.0, (0.5 * (data.speed[i] + end_speed) - follower_speed) * dt)
        needed = (follower_speed ** 2 - end_speed ** 2) / (2.0 * vehicles.decel) - 0.5
        return bool(gap < max(0.0, needed))

    def _human_lane_change(self) -> int | None:
        """The SUMO lane index the person's input asks the human-driven vehicle into, once; None to keep its lane."""
        if not self._driver_input.lane_change:
            return None
        sample = self._samples[self.human_vehicle]
        target = self.frame.logical_lane(sample.edge, sample.lane_index) + self._driver_input.lane_change
        self._driver_input = dataclasses.replace(self._driver_input, lane_change=0)  # once
        return self._lane_change_index(sample, target)

    def _lane_change_index(self, sample: VehicleSample, target_lane: int) -> int | None:
        """SUMO lane index for a change into ``target_lane``: an existing lane next to the current one."""
        current = self.frame.logical_lane(sample.edge, sample.lane_index)
        if abs(target_lane - current) != 1:
            return None
        index = self.frame.sumo_lane(sample.edge, target_lane)
        lanes = self.frame.lanes_of(sample.edge)
        return index if 0 <= index < lanes and index != sample.lane_index else None

    def _fall_back(self, vehicle_id: str) -> None:
        self.counters.fallback_steps += 1
        self._lease.pop(vehicle_id, None)  # a silent host loses its CAV: any host may pick it up
        if vehicle_id in self._controlled:
            self.sim.release_control(vehicle_id)
            self._controlled.discard(vehicle_id)
            self._signalling.discard(vehicle_id)
            if self.scenario.bridge.gui:
                self.sim.set_color(vehicle_id, FALLBACK_COLOR)

    def _step_sumo(self) -> None:
        counts = self.sim.step()
        c = self.counters
        c.inserted += len(counts.departed)
        c.arrived += len(counts.arrived)
        self.collided = ()
        for pair in counts.collisions:
            if pair not in self._seen_collisions:
                self._seen_collisions.add(pair)
                self.collided += pair
                c.collisions += 1
                c.cav_collisions += any(v in self._cav_ids for v in pair)
        cav_ids = self._cav_ids
        if counts.teleported:
            c.teleports += len(counts.teleported)
            c.cav_teleports += sum(v in cav_ids for v in counts.teleported)
        left: tuple[str, ...] = ()
        if counts.arrived:
            self._controlled.difference_update(counts.arrived)
            self._signalling.difference_update(counts.arrived)
            for vehicle_id in counts.arrived:
                self._lease.pop(vehicle_id, None)
            left = tuple(v for v in counts.arrived if v in cav_ids)
        self._samples = self.sim.vehicles()
        if self._held:
            self._check_held()
        step = self.current.step + 1
        cavs_present = {vid for vid in self._samples if vid in cav_ids} if self._samples else set()
        entered = tuple(v for v in counts.departed if v in cav_ids) if counts.departed else ()
        if self.scenario.bridge.gui:
            for vehicle_id in entered:
                self.sim.draw_range(vehicle_id, self.scenario.radar.front_range, RADAR_RANGE_COLOR)
        self.current = self._step_data(step, counts.time, entered, left, cavs_present,
                                       tuple(self.channel.due(step, cavs_present)))
        self._index = self.current.index
        self._count_emergency_brakes()
        self._update_finished(counts.time, counts.min_expected)

    def _check_held(self) -> None:
        """Count held vehicles that SUMO moved otherwise than commanded (lane or end speed)."""
        lanes = self.frame.lane_tables
        for vehicle_id, (lane, end_speed, lane_change) in self._held.items():
            sample = self._samples.get(vehicle_id)
            if sample is None:
                continue
            if not lane_change and lanes[sample.edge][sample.lane_index] != lane:
                self.counters.uncommanded_lane_changes += 1
                LOG.warning("SUMO changed the lane of commanded vehicle %s (signalling: %s)", vehicle_id,
                            vehicle_id in self._signalling)
            if sample.speed != end_speed:
                self.counters.speed_mismatches += 1
        self._held = {}

    def _count_emergency_brakes(self) -> None:
        data = self.current
        if not data.ids and not self._braking_hard:
            return  # an empty road: no onsets, nobody braking
        limit = -self.scenario.vehicles.decel - EMERGENCY_MARGIN
        braking = {data.ids[i] for i in np.flatnonzero(data.acceleration < limit)}
        onsets = braking - self._braking_hard
        self.counters.emergency_brakes += len(onsets)
        self.counters.cav_emergency_brakes += sum(v in self._cav_ids for v in onsets)
        self._braking_hard = braking

    def _update_finished(self, time: float, min_expected: int) -> None:
        bridge = self.scenario.bridge
        if bridge.end_time > 0:
            self.finished = time >= bridge.end_time - 1e-9
        else:
            self.finished = min_expected == 0 and time >= self.scenario.demand.duration
        if not self.finished and time >= bridge.max_time - 1e-9:
            self.finished = self.truncated = True
            LOG.warning("max_time %.0f s reached with %d vehicles still expected", bridge.max_time, min_expected)

    def _step_data(self, step: int, time: float, entered: tuple[str, ...], left: tuple[str, ...],
                   cavs_present: set[str], deliveries: tuple[Delivery, ...]) -> StepData:
        samples = self._samples
        if not samples and self._empty_road is not None:  # arrays of no vehicle hold nothing: the same every step
            return StepData(step, time, (), *self._empty_road, (), entered, left, deliveries)
        ids = tuple(samples)
        n = len(ids)
        cav_ids, controlled_ids, origin_of = self._cav_ids, self._controlled, self._origin
        lanes, offset = self.frame.lane_tables, self.frame.edge_offset
        # one pass over the samples into one float table, then a column per field (lane and s: MergeFrame's); read
        # from a flat iterator (numpy converting a list of tuples costs twice as much)
        table = np.fromiter(chain.from_iterable(
            (origin_of.get(v, 0), lanes[p.edge][p.lane_index], offset[p.edge] + p.lane_position, p.speed,
             p.acceleration, p.length, p.x, p.y, math.radians(90.0 - p.angle), v in cav_ids, v in controlled_ids)
            for v, p in samples.items()), dtype=np.float64, count=11 * n).reshape(n, 11)
        columns = table.T.copy()  # one copy: each field a contiguous row of it
        origin, lane = columns[0].astype(np.uint8), columns[1].astype(np.int8)
        s, speed, accel, length, x, y, heading = columns[2:9]
        is_cav, controlled = columns[9] != 0, columns[10] != 0
        active = tuple(v for v in ids if v in cavs_present)
        cav_index = np.flatnonzero(is_cav)
        radar = self.radar.scan(s, lane, speed, cav_index)
        if n == 0:
            self._empty_road = (origin, lane, s, speed, accel, length, x, y, heading, is_cav, controlled, radar)
        return StepData(step, time, ids, origin, lane, s, speed, accel, length, x, y, heading, is_cav, controlled,
                        radar, active, entered, left, deliveries)

    def is_ramp_vehicle(self, vehicle_id: str) -> bool:
        """Whether the vehicle entered on the ramp."""
        return self._origin.get(vehicle_id) == Origin.RAMP

    def close(self) -> None:
        """End SUMO (writes tripinfo)."""
        self.sim.close()
