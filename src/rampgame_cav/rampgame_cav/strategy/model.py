"""Plain records that flow into and out of a merging strategy (no ROS, no SUMO).

Frame: the one-dimensional merge frame, ``s`` along the travel direction with the merge
point (start of the merging zone) at 0. Ramp vehicles and mainline vehicles live on the same
axis, which is the paper's projection of both roads onto one longitudinal axis (Figure 2).
Lanes: ``LANE_RAMP`` (-1) for the on-ramp and acceleration lane, 0..n-1 for the mainline
lanes counted from the right.

The per-step records are plain slotted dataclasses, not frozen ones (a frozen dataclass
costs four times as much to build, and decide() builds many): treat them as values and do
not mutate one after it is made.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from enum import IntEnum

from rampgame_wire.enums import LANE_RAMP, GameType, Origin, Role, V2VKind  # noqa: F401 (LANE_RAMP: see above)
from rampgame_wire.records import V2VMessage


def _not_finite(owner: str, **values: float) -> ValueError:
    bad = {name: value for name, value in values.items() if not math.isfinite(value)}
    return ValueError(f"{owner}: {', '.join(f'{n} must be finite, got {v}' for n, v in bad.items())}")


_isfinite = math.isfinite


def check_count(name: str, value: object) -> None:
    """``ValueError`` naming ``name`` unless ``value`` is an integer >= 1 (a bool is not one)."""
    if isinstance(value, bool) or not isinstance(value, int) or value < 1:
        raise ValueError(f"{name} must be an integer >= 1, got {value!r}")


@dataclass(slots=True)
class EgoState:
    """The ego vehicle's own state (its odometry)."""

    vehicle_id: str
    origin: Origin
    lane: int
    s: float             # m, front bumper in the merge frame
    speed: float         # m/s
    acceleration: float  # m/s^2
    length: float        # m

    def __post_init__(self) -> None:
        if not (_isfinite(self.s) and _isfinite(self.speed) and _isfinite(self.acceleration)
                and _isfinite(self.length)):
            raise _not_finite("ego", s=self.s, speed=self.speed, acceleration=self.acceleration, length=self.length)
        if self.speed < 0:
            raise ValueError(f"ego.speed must be >= 0, got {self.speed}")
        if self.length <= 0:
            raise ValueError(f"ego.length must be > 0, got {self.length}")


@dataclass(slots=True)
class Detection:
    """One radar return: a detected vehicle relative to the ego."""

    track_id: str
    lane: int
    distance: float    # m, detected front bumper minus ego front bumper (> 0: ahead)
    range_rate: float  # m/s, detected speed minus ego speed
    length: float      # m

    def __post_init__(self) -> None:
        if not (_isfinite(self.distance) and _isfinite(self.range_rate) and _isfinite(self.length)):
            raise _not_finite("detection", distance=self.distance, range_rate=self.range_rate, length=self.length)
        if self.length <= 0:
            raise ValueError(f"detection.length must be > 0, got {self.length}")


@dataclass(frozen=True)
class Geometry:
    """The scenario geometry a CAV knows (from the map)."""

    merge_zone_length: float = 89.0  # m, the merging zone spans s in [0, merge_zone_length)
    mainline_lanes: int = 2
    step_length: float = 0.02        # s
    # m, s of the mainline's upstream end, where the simulator inserts vehicles nobody saw coming
    # (-inf: an open road with no such boundary)
    mainline_entry_s: float = -math.inf

    def __post_init__(self) -> None:
        if not (_isfinite(self.merge_zone_length) and _isfinite(self.step_length)):
            raise _not_finite("geometry", merge_zone_length=self.merge_zone_length, step_length=self.step_length)
        if self.merge_zone_length <= 0 or self.step_length <= 0 or self.mainline_lanes < 1:
            raise ValueError(f"invalid geometry {self}")
        if math.isnan(self.mainline_entry_s) or self.mainline_entry_s >= 0.0:
            raise ValueError(f"geometry.mainline_entry_s must be upstream of the merge point (< 0), "
                             f"got {self.mainline_entry_s}")


@dataclass(slots=True)
class Observation:
    """Everything one CAV knows at one step: the input of ``decide``."""

    step: int
    ego: EgoState
    detections: tuple[Detection, ...] = ()
    v2v: tuple[V2VMessage, ...] = ()
    geometry: Geometry = field(default_factory=Geometry)


@dataclass(slots=True)
class OutgoingV2V:
    """A V2V message the ego sends at this step (the channel adds sender state and step)."""

    kind: V2VKind
    recipient: str
    cost_lead: float
    cost_follow: float


@dataclass(slots=True)
class GameRecord:
    """One two-player game as the ego played it (for analysis; mirrors GameDecision.msg)."""

    competitor: str
    game_type: GameType
    role: Role
    ego_cost_lead: float
    ego_cost_follow: float
    competitor_cost_lead: float
    competitor_cost_follow: float
    acceleration_lead: float
    acceleration_follow: float


class Move(IntEnum):
    """A move of the game, as a learned policy chooses it (:mod:`rampgame_cav.strategy.moves` makes each)."""

    FOLLOW = 0
    YIELD = 1
    LEAD = 2
    MOVE_LEFT = 3
    MERGE = 4


@dataclass(slots=True)
class Decision:
    """The output of ``decide``: the command and what to send and record."""

    acceleration: float                 # m/s^2, within the configured range
    target_lane: int | None = None      # lane to change into, or None
    role: Role = Role.FREE
    outgoing: tuple[OutgoingV2V, ...] = ()
    games: tuple[GameRecord, ...] = ()
    signal_lane: int | None = None      # lane the ego signals it wants (blinker on) without changing yet
