"""The one module that talks to SUMO (libsumo, or TraCI to sumo-gui with the same API).

Everything SUMO reports is read once per step through subscriptions and turned into plain
records (:class:`StepCounts`, :class:`VehicleSample`); the rest of the project never
imports libsumo. CAV control: SUMO's safety checks and autonomous lane changes are switched
off for a controlled vehicle, and a commanded acceleration ``a`` is applied as the speed
``v + a dt`` for exactly the next step; releasing a vehicle hands it back to SUMO's own
driver model (Krauss, LC2013).

Signalling: SUMO's drivers make room for a vehicle whose own LC2013 model announces a blocked
strategic lane change (MSLCM_LC2013 ``informFollower`` / ``informLeader``, and the target lane's
``lastBlocked`` vehicle that followers slow down for); a vehicle with lane-change mode 0 never
announces. While a controlled vehicle signals, its mode keeps SUMO's strategic wish (bits 0-1 =
1) and nothing else. SUMO would also *execute* that wish once its own gap test passes, so the
owner switches the signal on only while that test cannot pass (see ``ScenarioRun._signal``).
"""

from __future__ import annotations

import importlib.metadata
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import sumo

DEFAULT_SPEED_MODE = 31          # SUMO's default: every safety check on
DEFAULT_LANE_CHANGE_MODE = 1621  # SUMO's default autonomous lane changing
CONTROLLED_SPEED_MODE = 0        # no checks: the strategy alone keeps the CAV safe
CONTROLLED_LANE_CHANGE_MODE = 0  # no autonomous changes, TraCI requests without safety checks
SIGNALLING_LANE_CHANGE_MODE = 1  # as above, but SUMO's strategic wish is kept: its drivers see it


@dataclass(frozen=True)
class SumoOptions:
    """How to start SUMO."""

    net_file: Path
    route_file: Path
    step_length: float = 0.02
    seed: int = 1
    gui: bool = False
    end_time: float | None = None
    tripinfo_file: Path | None = None
    collision_action: str = "warn"


@dataclass(slots=True)
class StepCounts:
    """What SUMO's simulation domain reported for the last step (a value built every step: slotted, not frozen,
    as :class:`VehicleSample`)."""

    time: float
    departed: tuple[str, ...]
    arrived: tuple[str, ...]
    colliding: tuple[str, ...]
    teleported: tuple[str, ...]
    min_expected: int
    collisions: tuple[tuple[str, str], ...]  # (collider, victim) of every collision SUMO saw this step


@dataclass(slots=True)
class VehicleSample:
    """One vehicle's subscribed variables after a step (a value: not frozen only because a frozen dataclass
    costs five times as much to build, and every vehicle gets one every step)."""

    edge: str
    lane_index: int
    lane_position: float  # m, front bumper along the lane
    speed: float          # m/s
    acceleration: float   # m/s^2
    length: float         # m
    x: float              # m, front bumper, network frame
    y: float
    angle: float          # degrees, SUMO's navigational angle (0 = north, clockwise)


def _api(gui: bool):
    if gui:
        import traci
        return traci
    import libsumo
    return libsumo


def sumo_version() -> str:
    """Version of the eclipse-sumo wheel in use (pinned in requirements.lock)."""
    return importlib.metadata.version("eclipse-sumo")


class SumoSimulation:
    """A running SUMO simulation, stepped explicitly by its owner."""

    def __init__(self, options: SumoOptions) -> None:
        self.options = options
        self._api = _api(options.gui)
        tc = self._api.constants
        binary = Path(sumo.SUMO_HOME) / "bin" / ("sumo-gui" if options.gui else "sumo")
        args = [
            str(binary),
            "--net-file", str(options.net_file),
            "--route-files", str(options.route_file),
            "--step-length", repr(options.step_length),
            "--seed", str(options.seed),
            "--collision.action", options.collision_action,
            "--collision.check-junctions", "true",
            # a collision is physical contact; SUMO's default also flags any gap below minGap (5 m here)
            "--collision.mingap-factor", "0",
            "--no-step-log", "true",
            "--no-warnings", "true",
            "--duration-log.disable", "true",
        ]
        if options.end_time is not None:
            args += ["--end", repr(options.end_time)]
        if options.tripinfo_file is not None:
            args += ["--tripinfo-output", str(options.tripinfo_file), "--device.emissions.probability", "1"]
        if options.gui:
            args += ["--start", "--quit-on-end", "--window-size", "1600,800", "--window-pos", "0,0"]
        try:
            self._api.start(args)
        except self._api.TraCIException as error:
            raise RuntimeError(f"SUMO refused the scenario (its error is printed above): {error}") from error
        self._sim_vars = (
            tc.VAR_TIME, tc.VAR_DEPARTED_VEHICLES_IDS, tc.VAR_ARRIVED_VEHICLES_IDS,
            tc.VAR_COLLIDING_VEHICLES_IDS, tc.VAR_TELEPORT_STARTING_VEHICLES_IDS,
            tc.VAR_MIN_EXPECTED_VEHICLES,
        )
        self._vehicle_vars = (
            tc.VAR_ROAD_ID, tc.VAR_LANE_INDEX, tc.VAR_LANEPOSITION, tc.VAR_SPEED, tc.VAR_ACCELERATION,
            tc.VAR_LENGTH, tc.VAR_POSITION, tc.VAR_ANGLE,
        )
        self._api.simulation.subscribe(self._sim_vars)
        self._held_speed: dict[str, float] = {}  # the speed SUMO holds for each controlled vehicle (setSpeed)
        self._closed = False

    @property
    def step_length(self) -> float:
        """Simulation step length, s."""
        return self.options.step_length

    def step(self) -> StepCounts:
        """Advance SUMO by one step and return what happened in it (new vehicles get subscribed)."""
        self._api.simulationStep()
        r = self._api.simulation.getSubscriptionResults()
        v = self._sim_vars
        counts = StepCounts(
            time=float(r[v[0]]),
            departed=tuple(r[v[1]]),
            arrived=tuple(r[v[2]]),
            colliding=tuple(r[v[3]]),
            teleported=tuple(r[v[4]]),
            min_expected=int(r[v[5]]),
            collisions=tuple((c.collider, c.victim) for c in self._api.simulation.getCollisions())
            if r[v[3]] else (),
        )
        for vehicle_id in counts.departed:
            self._api.vehicle.subscribe(vehicle_id, self._vehicle_vars)
        for vehicle_id in counts.arrived:
            self._held_speed.pop(vehicle_id, None)
        return counts

    def vehicles(self) -> dict[str, VehicleSample]:
        """Every vehicle in the network after the last step, by id (SUMO's insertion order)."""
        edge_v, lane_v, pos_v, speed_v, accel_v, length_v, xy_v, angle_v = self._vehicle_vars
        samples = {}
        for vehicle_id, r in self._api.vehicle.getAllSubscriptionResults().items():
            x, y = r[xy_v]
            samples[vehicle_id] = VehicleSample(r[edge_v], r[lane_v], r[pos_v], r[speed_v], r[accel_v],
                                                r[length_v], x, y, r[angle_v])
        return samples

    def take_control(self, vehicle_id: str) -> None:
        """Switch off SUMO's checks and autonomous lane changes: commands alone drive the vehicle."""
        self._api.vehicle.setSpeedMode(vehicle_id, CONTROLLED_SPEED_MODE)
        self._api.vehicle.setLaneChangeMode(vehicle_id, CONTROLLED_LANE_CHANGE_MODE)

    def release_control(self, vehicle_id: str) -> None:
        """Hand the vehicle back to SUMO's driver model (Krauss and LC2013 with their checks)."""
        self._held_speed.pop(vehicle_id, None)
        self._api.vehicle.setSpeed(vehicle_id, -1.0)
        self._api.vehicle.setSpeedMode(vehicle_id, DEFAULT_SPEED_MODE)
        self._api.vehicle.setLaneChangeMode(vehicle_id, DEFAULT_LANE_CHANGE_MODE)

    def signal(self, vehicle_id: str, on: bool) -> None:
        """Switch a controlled vehicle's strategic lane-change announcement on or off."""
        self._api.vehicle.setLaneChangeMode(vehicle_id, SIGNALLING_LANE_CHANGE_MODE if on
                                            else CONTROLLED_LANE_CHANGE_MODE)

    def hold_speeds(self, vehicle_ids: Sequence[str], end_speeds: Sequence[float]) -> None:
        """Reach each vehicle's end speed at the end of the next step (speed mode 0: exactly).

        SUMO holds a ``setSpeed`` value until it is changed (its speed time line runs to the end of time), so the
        call is made only for a speed that differs from the one held: a CAV cruising at its desired speed costs no
        call at all."""
        held, set_speed = self._held_speed, self._api.vehicle.setSpeed
        for vehicle_id, end_speed in zip(vehicle_ids, end_speeds):
            if held.get(vehicle_id) != end_speed:
                set_speed(vehicle_id, end_speed)
                held[vehicle_id] = end_speed

    def change_lane(self, vehicle_id: str, lane_index: int) -> None:
        """Start a change to SUMO lane ``lane_index`` of the vehicle's edge in the next step."""
        self._api.vehicle.changeLane(vehicle_id, lane_index, self.options.step_length)

    def set_color(self, vehicle_id: str, rgba: tuple[int, int, int, int]) -> None:
        """Colour a vehicle (seen in sumo-gui)."""
        self._api.vehicle.setColor(vehicle_id, rgba)

    def draw_range(self, vehicle_id: str, radius: float, rgba: tuple[int, int, int, int]) -> None:
        """Draw a circle of ``radius`` m that follows the vehicle in sumo-gui (its radar range)."""
        self._api.vehicle.highlight(vehicle_id, rgba, radius)

    def screenshot(self, path: Path, centre: tuple[float, float], zoom: float, size: tuple[int, int]) -> None:
        """sumo-gui only: save the view centred on ``centre`` (m) at ``zoom`` (%) after the next step."""
        view = self._api.gui.DEFAULT_VIEW
        self._api.gui.setOffset(view, *centre)
        self._api.gui.setZoom(view, zoom)
        self._api.gui.screenshot(view, str(path), *size)

    def close(self) -> None:
        """End the simulation (writes SUMO's output files); safe to call twice."""
        if not self._closed:
            self._closed = True
            self._api.close()

    def __enter__(self) -> "SumoSimulation":
        return self

    def __exit__(self, *exc) -> None:
        self.close()
