"""Every enum value and sentinel of the wire, once, in pure Python (no ROS import).

The ``.msg`` constants of rampgame_msgs define the contract; these are their Python names, for
the strategy library (which must stay importable without ROS), the bridge and the viewers.
``tests/test_wire_constants.py`` checks each against its ``.msg`` constant. The role palette
is here too, so sumo-gui and the RViz markers show a role in the same colour.
"""

from __future__ import annotations

from enum import IntEnum

LANE_RAMP = -1  # VehicleStates.LANE_RAMP: the on-ramp or the acceleration lane (the merging zone)
NO_LANE_CHANGE = -128  # CavCommands.NO_LANE_CHANGE: no lane named (lower than any lane)


class Origin(IntEnum):
    """Where a vehicle entered the study section (VehicleStates.ORIGIN_*)."""

    MAINLINE = 0
    RAMP = 1


class Role(IntEnum):
    """A player's role in a game (CavCommands.ROLE_*)."""

    FREE = 0
    LEADER = 1
    FOLLOWER = 2


class GameType(IntEnum):
    """Kinds of two-player games (GameDecision.GAME_*)."""

    NON_COOPERATIVE = 0
    COOPERATIVE = 1


class V2VKind(IntEnum):
    """V2V message kinds (CavCommands.V2V_*)."""

    INVITATION = 0
    RESPONSE = 1


class Sensor(IntEnum):
    """The radar that saw a target (RadarDetections.SENSOR_*)."""

    FRONT = 0
    REAR = 1


Rgba = tuple[float, float, float, float]

# red, orange, blue: a CAV by its role, in sumo-gui and in the markers
ROLE_RGBA: dict[Role, Rgba] = {Role.FREE: (1.0, 0.0, 0.0, 1.0), Role.LEADER: (1.0, 0.55, 0.0, 1.0),
                               Role.FOLLOWER: (0.0, 0.47, 1.0, 1.0)}
FALLBACK_RGBA: Rgba = (0.6, 0.6, 0.6, 1.0)  # a CAV that SUMO's driver model drives (no command)
ROLE_FALLBACK = 3  # the live view's code, beside Role's, for a CAV that SUMO drives at a step (no command)


def rgba_255(rgba: Rgba) -> tuple[int, int, int, int]:
    """A 0-1 colour as SUMO's 0-255 colour."""
    return tuple(round(c * 255) for c in rgba)  # type: ignore[return-value]
