"""The records that cross the lockstep, defined once: the bridge builds them, the wire carries them, the
agents, direct mode, the metrics and the tools read them. Plain Python and numpy (no ROS, no SUMO).

:class:`StepData` is one step's ground truth as parallel arrays, with its :class:`RadarReturns` and the
:class:`Delivery` entries of the V2V messages due at it; a :class:`V2VMessage` is one message as its
recipient gets it; a :class:`Command` is one CAV's command for a step.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from rampgame_wire.enums import Origin, V2VKind


@dataclass(slots=True)
class Command:
    """One CAV's command for step ``step`` (one CavCommands.msg entry; a value: not frozen only because a
    frozen dataclass costs five times as much to build, and every CAV sends one every step)."""

    step: int
    vehicle_id: str
    acceleration: float         # m/s^2
    target_lane: int | None     # logical lane, or None
    role: int = 0               # Role, for the live view
    host: str = ""              # the agent host that sent it (CavCommands.host)
    signal_lane: int | None = None  # logical lane the CAV signals it wants (its blinker), or None
    games: tuple[tuple[str, int], ...] = ()  # the games it played at the step: (competitor, GameType), for the view


@dataclass(frozen=True, slots=True, order=True)
class Delivery:
    """A V2V message due to its recipient (sorted by recipient, sender, kind, sent step)."""

    recipient: str
    sender: str
    kind: int
    sent_step: int


@dataclass(frozen=True)
class RadarReturns:
    """Every CAV's detections of one step, as parallel arrays (RadarDetections.msg layout)."""

    first: np.ndarray       # per CAV: index of its first detection
    count: np.ndarray       # per CAV: number of detections
    target: np.ndarray      # per detection: index of the detected vehicle in the step's arrays
    sensor: np.ndarray      # per detection: Sensor.FRONT or Sensor.REAR
    distance: np.ndarray    # m, noisy
    range_rate: np.ndarray  # m/s, noisy


@dataclass(frozen=True)
class StepData:
    """The state of step ``step`` as parallel arrays (index i of each array: vehicle ``ids[i]``)."""

    step: int
    time: float
    ids: tuple[str, ...]
    origin: np.ndarray        # uint8, VehicleStates.ORIGIN_*
    lane: np.ndarray          # int8, logical lane
    s: np.ndarray             # m, merge frame
    speed: np.ndarray
    acceleration: np.ndarray
    length: np.ndarray
    x: np.ndarray
    y: np.ndarray
    heading: np.ndarray       # rad, counter-clockwise from +x
    is_cav: np.ndarray        # bool
    controlled: np.ndarray    # bool: driven by an agent's command in the step that led here
    radar: RadarReturns       # indices into these arrays; one block per entry of active_cavs
    active_cavs: tuple[str, ...]
    entered: tuple[str, ...]
    left: tuple[str, ...]
    deliveries: tuple[Delivery, ...] = ()

    @cached_property
    def index(self) -> dict[str, int]:
        """Vehicle id -> array index (built once per step, read by the bridge and the agents)."""
        return {vid: i for i, vid in enumerate(self.ids)}


@dataclass(slots=True)
class V2VMessage:
    """A V2V message (invitation or response) as delivered to its recipient (a value: not frozen, as
    :class:`Command`)."""

    kind: V2VKind
    sender: str
    recipient: str
    sent_step: int
    s: float
    speed: float
    acceleration: float
    length: float
    origin: Origin
    lane: int
    cost_lead: float    # sender's cost of leading the recipient; NaN when it has none
    cost_follow: float  # sender's cost of following the recipient; NaN when it has none

    def __post_init__(self) -> None:
        if not all(map(math.isfinite, (self.s, self.speed, self.acceleration, self.length))):
            bad = {n: v for n, v in (("s", self.s), ("speed", self.speed), ("acceleration", self.acceleration),
                                     ("length", self.length)) if not math.isfinite(v)}
            raise ValueError(f"v2v: {', '.join(f'{n} must be finite, got {v}' for n, v in bad.items())}")
        for name in ("cost_lead", "cost_follow"):
            value = getattr(self, name)
            if math.isinf(value) or (not math.isnan(value) and value < 0):
                raise ValueError(f"v2v.{name} must be a cost >= 0 or NaN, got {value}")
        if self.sent_step < 0:
            raise ValueError(f"v2v.sent_step must be >= 0, got {self.sent_step}")

    @property
    def has_costs(self) -> bool:
        """Whether the sender shared both of its costs for the pair's game."""
        return not (math.isnan(self.cost_lead) or math.isnan(self.cost_follow))
