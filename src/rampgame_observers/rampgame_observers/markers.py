"""The game as ``visualization_msgs/MarkerArray`` (RViz, Foxglove): vehicles, roles, game links.

One array per shown step, frame ``map`` (SUMO's x/y, m): a DELETEALL first, then per vehicle a
box (legacy white, human yellow, CAV coloured by its role, a CAV that SUMO drives grey) and a
label over each CAV and the human ("main.12 leader"), and one line per game from the CAV to
its competitor (green cooperative, magenta against a legacy vehicle).
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

from builtin_interfaces.msg import Duration, Time
from geometry_msgs.msg import Point
from std_msgs.msg import ColorRGBA
from visualization_msgs.msg import Marker, MarkerArray

from rampgame_wire.enums import FALLBACK_RGBA, ROLE_RGBA, GameType, Role

FRAME = "map"
LEGACY_RGBA = (0.9, 0.9, 0.9, 1.0)
HUMAN_RGBA = (1.0, 1.0, 0.0, 1.0)
GAME_RGBA = {GameType.COOPERATIVE: (0.0, 0.8, 0.0, 1.0), GameType.NON_COOPERATIVE: (0.8, 0.0, 0.8, 1.0)}
WIDTH, HEIGHT = 1.8, 1.5  # m, vehicle box


@dataclass(frozen=True, slots=True)
class VehicleView:
    """What the markers show of one vehicle."""

    vehicle_id: str
    x: float          # m, front bumper
    y: float
    heading: float    # rad, counter-clockwise from +x
    length: float
    is_cav: bool
    controlled: bool  # driven by its agent's command in the last step


def _rgba(values: tuple[float, float, float, float]) -> ColorRGBA:
    return ColorRGBA(r=values[0], g=values[1], b=values[2], a=values[3])


def _marker(stamp: Time, namespace: str, marker_id: int, kind: int) -> Marker:
    marker = Marker(ns=namespace, id=marker_id, type=kind, action=Marker.ADD, lifetime=Duration())
    marker.header.frame_id = FRAME
    marker.header.stamp = stamp
    marker.pose.orientation.w = 1.0
    return marker


def game_markers(stamp: Time, vehicles: Sequence[VehicleView], roles: dict[str, int],
                 games: Iterable[tuple[str, str, int]], human: str = "") -> MarkerArray:
    """The MarkerArray of one step: ``roles`` CAV -> CavCommands.ROLE_*, ``games`` (ego, competitor, type)."""
    clear = Marker(action=Marker.DELETEALL)
    clear.header.frame_id = FRAME
    out = MarkerArray(markers=[clear])
    centre: dict[str, Point] = {}
    for i, v in enumerate(vehicles):
        box = _marker(stamp, "vehicles", i, Marker.CUBE)
        # SUMO's position is the front bumper: the box centre is half a length behind it
        box.pose.position.x = v.x - 0.5 * v.length * math.cos(v.heading)
        box.pose.position.y = v.y - 0.5 * v.length * math.sin(v.heading)
        box.pose.position.z = 0.5 * HEIGHT
        box.pose.orientation.z, box.pose.orientation.w = math.sin(v.heading / 2), math.cos(v.heading / 2)
        box.scale.x, box.scale.y, box.scale.z = v.length, WIDTH, HEIGHT
        if v.vehicle_id == human:
            rgba, label = HUMAN_RGBA, f"{v.vehicle_id} human"
        elif v.is_cav:
            role = roles.get(v.vehicle_id, Role.FREE)
            role = Role(role) if role in ROLE_RGBA else Role.FREE
            rgba = ROLE_RGBA[role] if v.controlled else FALLBACK_RGBA
            label = f"{v.vehicle_id} {role.name.lower()}" if v.controlled else f"{v.vehicle_id} SUMO"
        else:
            rgba, label = LEGACY_RGBA, ""
        box.color = _rgba(rgba)
        out.markers.append(box)
        centre[v.vehicle_id] = Point(x=box.pose.position.x, y=box.pose.position.y, z=HEIGHT)
        if label:
            text = _marker(stamp, "labels", i, Marker.TEXT_VIEW_FACING)
            text.pose.position.x, text.pose.position.y, text.pose.position.z = (box.pose.position.x,
                                                                                box.pose.position.y, 2.5 * HEIGHT)
            text.scale.z = 1.5
            text.color = _rgba(rgba)
            text.text = label
            out.markers.append(text)
    links = _marker(stamp, "games", 0, Marker.LINE_LIST)
    links.scale.x = 0.3
    for ego, competitor, game_type in games:
        if ego in centre and competitor in centre:
            links.points += [centre[ego], centre[competitor]]
            links.colors += [_rgba(GAME_RGBA.get(game_type, GAME_RGBA[GameType.NON_COOPERATIVE]))] * 2
    if links.points:
        out.markers.append(links)
    return out
