"""Every Python copy of a wire constant equals the .msg constant it stands for.

The messages define the contract (rampgame_msgs); the strategy library (no ROS import), the bridge
and the viewers keep their own enums and tables for it. A value changed on one side only would
silently mislabel roles, origins or lanes: this test names the copy that drifted.
"""

from __future__ import annotations

from rampgame_msgs.msg import CavCommands, DriverInput, GameDecision, RadarDetections, VehicleStates

from rampgame_bringup import markers
from rampgame_cav.strategy import model
from sumo_bridge import core, demand, frame, metrics, radar


def test_roles_v2v_kinds_and_game_types_match_the_messages():
    assert {r.name: r.value for r in model.Role} == {
        "FREE": CavCommands.ROLE_FREE, "LEADER": CavCommands.ROLE_LEADER, "FOLLOWER": CavCommands.ROLE_FOLLOWER}
    assert {k.name: k.value for k in model.V2VKind} == {
        "INVITATION": CavCommands.V2V_INVITATION, "RESPONSE": CavCommands.V2V_RESPONSE}
    assert {g.name: g.value for g in model.GameType} == {
        "NON_COOPERATIVE": GameDecision.GAME_NON_COOPERATIVE, "COOPERATIVE": GameDecision.GAME_COOPERATIVE}


def test_origins_lanes_and_sensors_match_the_messages():
    assert {o.name: o.value for o in model.Origin} == {
        "MAINLINE": VehicleStates.ORIGIN_MAINLINE, "RAMP": VehicleStates.ORIGIN_RAMP}
    assert (demand.ORIGIN_MAINLINE, demand.ORIGIN_RAMP) == (VehicleStates.ORIGIN_MAINLINE, VehicleStates.ORIGIN_RAMP)
    assert model.LANE_RAMP == frame.LANE_RAMP == metrics.LANE_RAMP == VehicleStates.LANE_RAMP
    assert (radar.SENSOR_FRONT, radar.SENSOR_REAR) == (RadarDetections.SENSOR_FRONT, RadarDetections.SENSOR_REAR)
    # the sentinel must not be a lane a command can name
    assert CavCommands.NO_LANE_CHANGE < model.LANE_RAMP
    assert (DriverInput.LANE_RIGHT, DriverInput.LANE_KEEP, DriverInput.LANE_LEFT) == (-1, 0, 1)


def test_the_role_colour_tables_cover_exactly_the_roles():
    roles = {r.value for r in model.Role}
    assert set(core.ROLE_COLORS) == roles
    assert set(markers.ROLE_RGBA) == roles
    # sumo-gui and the markers show a role in the same colour (0-255 against 0-1)
    for role in roles:
        assert tuple(round(c * 255) for c in markers.ROLE_RGBA[role]) == core.ROLE_COLORS[role]
