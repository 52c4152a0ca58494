"""Seeded traffic demand: Poisson departures split between mainline and ramp, driver types, CAVs.

Three independent random streams are derived from the scenario seed, so that changing one
input does not reshuffle the others (common random numbers across the paper's grid):
departures (times, origin, lane), driver types, and CAV assignment. With the same seed a
vehicle is a CAV at penetration 0.7 whenever it is one at 0.3.
"""

from __future__ import annotations

import dataclasses

import math
from dataclasses import dataclass, field

import numpy as np

from rampgame_wire.enums import Origin

from sumo_bridge.frame import Routes

CAV_TYPE = "cav"
HUMAN_TYPE = "human"  # the vehicle a person drives (scenario.bridge.human_vehicle)
_STREAM_DEPARTURES, _STREAM_DRIVERS, _STREAM_CAVS = 1, 2, 3


@dataclass(frozen=True)
class DriverTypeRange:
    """Uniform ranges ``(low, high)`` of the legacy drivers' SUMO parameters.

    Defaults are the baseline calibration of docs/scenario.md (sigma, lcCooperative and
    lcAssertive fitted so that the all-legacy runs approach the paper's baseline speeds);
    lcSpeedGain and lcStrategic are SUMO's defaults (1), drawn from a stream of their own so that
    setting them leaves the other parameters' draws as they were.
    """

    speed_factor: tuple[float, float] = (0.9, 1.1)
    sigma: tuple[float, float] = (0.5, 0.9)
    lc_cooperative: tuple[float, float] = (0.5, 1.0)
    lc_assertive: tuple[float, float] = (0.3, 0.3)
    lc_impatience: tuple[float, float] = (0.0, 0.0)
    lc_speed_gain: tuple[float, float] = (1.0, 1.0)
    lc_strategic: tuple[float, float] = (1.0, 1.0)

    def __post_init__(self) -> None:
        for name, (low, high) in self.__dict__.items():
            if not (math.isfinite(low) and math.isfinite(high)) or low > high:
                raise ValueError(f"drivers.{name} must be a finite range low <= high, got {(low, high)}")
        if self.speed_factor[0] <= 0:
            raise ValueError(f"drivers.speed_factor must be > 0, got {self.speed_factor}")
        if not (0.0 <= self.sigma[0] and self.sigma[1] <= 1.0):
            raise ValueError(f"drivers.sigma must lie in [0, 1], got {self.sigma}")
        if not (0.0 <= self.lc_cooperative[0] and self.lc_cooperative[1] <= 1.0):
            raise ValueError(f"drivers.lc_cooperative must lie in [0, 1], got {self.lc_cooperative}")
        for name in ("lc_assertive", "lc_speed_gain", "lc_strategic"):
            if getattr(self, name)[0] <= 0:
                raise ValueError(f"drivers.{name} must be > 0, got {getattr(self, name)}")


@dataclass(frozen=True)
class DemandSpec:
    """Demand of one scenario: flow (veh/h) over ``duration`` s, its ramp share, CAV share."""

    flow_veh_per_h: float = 3400.0
    duration: float = 1800.0
    ramp_share: float = 0.45  # calibrated (docs/scenario.md)
    penetration: float = 0.0
    seed: int = 1
    ramp_depart_speed: float = 15.0
    mainline_depart_speed: float = 20.0
    # False: each vehicle departs at its class's speed above (capped at its desired speed), and SUMO holds it back
    # until it can enter at that speed; True: SUMO's departSpeed="max", the highest speed that is safe behind the
    # traffic ahead, up to the vehicle's desired speed (docs/scenario.md, "Departure speed")
    adaptive_depart_speed: bool = False
    driver_types: int = 20
    drivers: DriverTypeRange = field(default_factory=DriverTypeRange)

    def __post_init__(self) -> None:
        if not math.isfinite(self.flow_veh_per_h) or self.flow_veh_per_h <= 0:
            raise ValueError(f"demand.flow_veh_per_h must be > 0, got {self.flow_veh_per_h}")
        if not math.isfinite(self.duration) or self.duration <= 0:
            raise ValueError(f"demand.duration must be > 0 s, got {self.duration}")
        if not 0.0 <= self.ramp_share <= 1.0:
            raise ValueError(f"demand.ramp_share must lie in [0, 1], got {self.ramp_share}")
        if not 0.0 <= self.penetration <= 1.0:
            raise ValueError(f"demand.penetration must lie in [0, 1], got {self.penetration}")
        if not 0 <= self.seed < 2 ** 31:
            raise ValueError(f"demand.seed must lie in [0, 2^31), got {self.seed}")
        if self.driver_types < 1:
            raise ValueError(f"demand.driver_types must be >= 1, got {self.driver_types}")
        if not isinstance(self.adaptive_depart_speed, bool):
            raise ValueError(f"demand.adaptive_depart_speed must be true or false, got {self.adaptive_depart_speed!r}")


@dataclass(frozen=True)
class Departure:
    """One vehicle of the demand."""

    vehicle_id: str
    time: float
    origin: int
    depart_lane: int
    depart_speed: float
    type_id: str
    is_cav: bool


def _stream(seed: int, stream: int) -> np.random.Generator:
    return np.random.default_rng(np.random.SeedSequence([seed, stream]))


def departures(spec: DemandSpec, mainline_lanes: int) -> list[Departure]:
    """Draw the scenario's vehicles, sorted by departure time (ties by id)."""
    rng = _stream(spec.seed, _STREAM_DEPARTURES)
    rate = spec.flow_veh_per_h / 3600.0
    times: list[float] = []
    t = rng.exponential(1.0 / rate)
    while t < spec.duration:
        times.append(t)
        t += rng.exponential(1.0 / rate)
    count = len(times)
    on_ramp = rng.random(count) < spec.ramp_share
    lanes = rng.integers(0, mainline_lanes, size=count)
    type_index = _stream(spec.seed, _STREAM_DRIVERS).integers(0, spec.driver_types, size=count)
    cav_draw = _stream(spec.seed, _STREAM_CAVS).random(count)
    result = []
    counters = {Origin.MAINLINE: 0, Origin.RAMP: 0}
    for i, time in enumerate(times):
        origin = Origin.RAMP if on_ramp[i] else Origin.MAINLINE
        counters[origin] += 1
        is_cav = bool(cav_draw[i] < spec.penetration)
        prefix = "ramp" if origin == Origin.RAMP else "main"
        result.append(Departure(
            vehicle_id=f"{prefix}.{counters[origin]}",
            time=round(time, 2),
            origin=origin,
            depart_lane=0 if origin == Origin.RAMP else int(lanes[i]),
            depart_speed=spec.ramp_depart_speed if origin == Origin.RAMP else spec.mainline_depart_speed,
            type_id=CAV_TYPE if is_cav else f"driver{int(type_index[i])}",
            is_cav=is_cav,
        ))
    return result


@dataclass(frozen=True)
class VehicleParameters:
    """SUMO vType parameters shared by every vehicle (paper, Table 3)."""

    accel: float = 3.0
    decel: float = 5.0
    emergency_decel: float = 9.0
    tau: float = 1.0
    min_gap: float = 5.0
    max_speed: float = 20.0
    length: float = 5.0
    emission_class: str = "HBEFA4/PC_petrol_Euro-4"

    def __post_init__(self) -> None:
        for name in ("accel", "decel", "emergency_decel", "tau", "min_gap", "max_speed", "length"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) \
                    or value <= 0:
                raise ValueError(f"vehicles.{name} must be a positive number, got {value!r}")
        if self.emergency_decel < self.decel:
            raise ValueError(f"vehicles.emergency_decel ({self.emergency_decel}) must be >= decel ({self.decel})")


# A demand up to this multiple of what the lanes carry is accepted: the over-capacity campaigns (scripts/stress.sh)
# run at 0.83-1.0x it; beyond, most vehicles would wait to enter for hours (SUMO inserts every one of them).
CAPACITY_MARGIN = 2.0


def lane_capacity(vehicles: VehicleParameters) -> float:
    """veh/h that one lane carries at most: a vehicle every ``tau + (length + min_gap) / max_speed`` s, the
    vehicles' own headway at their top speed (2400 veh/h with Table 3's 1 s, 5 m car, 5 m gap and 20 m/s)."""
    return 3600.0 / (vehicles.tau + (vehicles.length + vehicles.min_gap) / vehicles.max_speed)


def check_servable(spec: DemandSpec, vehicles: VehicleParameters, mainline_lanes: int) -> None:
    """``ValueError`` naming the field and the limit if the network cannot serve the demand within
    :data:`CAPACITY_MARGIN` times its capacity: the whole flow on the mainline lanes downstream of the merge,
    the ramp's share on its one lane."""
    capacity = lane_capacity(vehicles)
    total_limit = CAPACITY_MARGIN * mainline_lanes * capacity
    if spec.flow_veh_per_h > total_limit:
        raise ValueError(f"demand.flow_veh_per_h ({spec.flow_veh_per_h:g} veh/h) is beyond what this network can "
                         f"serve: at most {total_limit:.0f} veh/h, {CAPACITY_MARGIN:g} x the {mainline_lanes} "
                         f"mainline lanes downstream of the merge at {capacity:.0f} veh/h each (one vehicle per "
                         f"vehicles.tau + (length + min_gap) / max_speed); beyond it most vehicles would wait to "
                         f"enter for hours")
    ramp = spec.flow_veh_per_h * spec.ramp_share
    if ramp > CAPACITY_MARGIN * capacity:
        raise ValueError(f"demand.ramp_share ({spec.ramp_share:g}) x demand.flow_veh_per_h puts {ramp:.0f} veh/h "
                         f"on the ramp's one lane: at most {CAPACITY_MARGIN * capacity:.0f} veh/h "
                         f"({CAPACITY_MARGIN:g} x its {capacity:.0f} veh/h)")


def with_human_driver(deps: list[Departure], vehicle_id: str) -> list[Departure]:
    """The demand with vehicle ``vehicle_id`` (if not empty) driven by a person: a legacy vehicle of its
    own type; ``ValueError`` if the demand has no such vehicle."""
    if not vehicle_id:
        return deps
    if vehicle_id not in {d.vehicle_id for d in deps}:
        examples = ", ".join(d.vehicle_id for d in deps[:4])
        raise ValueError(f"bridge.human_vehicle {vehicle_id!r} is not a vehicle of the demand (e.g. {examples})")
    return [dataclasses.replace(d, type_id=HUMAN_TYPE, is_cav=False) if d.vehicle_id == vehicle_id else d
            for d in deps]


def driver_type_parameters(spec: DemandSpec) -> list[dict[str, float]]:
    """The SUMO parameters of the ``spec.driver_types`` legacy driver types, drawn from the seed."""
    d = spec.drivers
    draws = []
    for stream, ranges in ((_STREAM_DRIVERS + 100, (("speedFactor", d.speed_factor), ("sigma", d.sigma),
                                                    ("lcCooperative", d.lc_cooperative),
                                                    ("lcAssertive", d.lc_assertive),
                                                    ("lcImpatience", d.lc_impatience))),
                           (_STREAM_DRIVERS + 200, (("lcSpeedGain", d.lc_speed_gain),
                                                    ("lcStrategic", d.lc_strategic)))):
        rng = _stream(spec.seed, stream)
        draws.append([{name: round(float(rng.uniform(*bounds)), 4) for name, bounds in ranges}
                      for _ in range(spec.driver_types)])
    return [{**first, **second} for first, second in zip(*draws)]


def cav_lane_change_parameters(spec: DemandSpec) -> dict[str, float]:
    """SUMO's LC2013 parameters of the CAV type: the middle of the human drivers' ranges.

    They never move a commanded CAV: they decide how its signalled merge reads to SUMO's drivers
    (``lcAssertive`` scales the gap SUMO's test asks for before the wish stops being "blocked") and
    how SUMO drives it in fallback, so a CAV stands in SUMO's driver model as an average human does."""
    d = spec.drivers
    return {name: round((low + high) / 2.0, 4) for name, (low, high) in
            (("lcCooperative", d.lc_cooperative), ("lcAssertive", d.lc_assertive), ("lcImpatience", d.lc_impatience))}


def routes_xml(spec: DemandSpec, vehicles: VehicleParameters, deps: list[Departure], speed_limit: float,
               routes: Routes) -> str:
    """The SUMO route file: driver vTypes, the CAV vType, two routes and every vehicle.

    A departure speed above a driver's desired speed (speed factor x limit) is capped to it,
    since SUMO rejects a vehicle that departs faster than it may drive; with ``adaptive_depart_speed`` every
    vehicle departs at SUMO's "max" instead.
    """
    v = vehicles
    common = (f'accel="{v.accel}" decel="{v.decel}" emergencyDecel="{v.emergency_decel}" tau="{v.tau}" '
              f'minGap="{v.min_gap}" maxSpeed="{v.max_speed}" length="{v.length}" '
              f'emissionClass="{v.emission_class}" carFollowModel="Krauss" laneChangeModel="LC2013"')
    types = {f"driver{k}": params for k, params in enumerate(driver_type_parameters(spec))}
    types[CAV_TYPE] = {"speedFactor": 1.0, "sigma": 0.0, **cav_lane_change_parameters(spec)}
    types[HUMAN_TYPE] = {"speedFactor": 1.0, "sigma": 0.0}
    lines = ["<routes>"]
    for type_id, params in types.items():
        attrs = " ".join(f'{name}="{value}"' for name, value in params.items())
        color = {CAV_TYPE: "1,0,0", HUMAN_TYPE: "1,1,0"}.get(type_id, "1,1,1")
        lines.append(f'    <vType id="{type_id}" {common} {attrs} speedDev="0" color="{color}"/>')
    lines.append(f'    <route id="mainline" edges="{" ".join(routes.mainline)}"/>')
    lines.append(f'    <route id="ramp" edges="{" ".join(routes.ramp)}"/>')
    for dep in deps:
        route = "ramp" if dep.origin == Origin.RAMP else "mainline"
        desired = min(v.max_speed, types[dep.type_id]["speedFactor"] * speed_limit)
        depart_speed = "max" if spec.adaptive_depart_speed else f"{min(dep.depart_speed, desired):.2f}"
        lines.append(
            f'    <vehicle id="{dep.vehicle_id}" type="{dep.type_id}" route="{route}" depart="{dep.time:.2f}" '
            f'departLane="{dep.depart_lane}" departPos="base" '
            f'departSpeed="{depart_speed}"/>')
    lines.append("</routes>")
    return "\n".join(lines) + "\n"
