"""rampgame_wire.enums equals the .msg constants it stands for.

The messages define the contract (rampgame_msgs); ``rampgame_wire.enums`` is their one Python
copy, so that the strategy library imports them without ROS. A value changed on one side only
would silently mislabel roles, origins or lanes: this test names the one that drifted.
"""

from __future__ import annotations

from rampgame_msgs.msg import CavCommands, GameDecision, RadarDetections, VehicleStates

from rampgame_wire import enums


def test_roles_v2v_kinds_and_game_types_match_the_messages():
    assert {r.name: r.value for r in enums.Role} == {
        "FREE": CavCommands.ROLE_FREE, "LEADER": CavCommands.ROLE_LEADER, "FOLLOWER": CavCommands.ROLE_FOLLOWER}
    assert {k.name: k.value for k in enums.V2VKind} == {
        "INVITATION": CavCommands.V2V_INVITATION, "RESPONSE": CavCommands.V2V_RESPONSE}
    assert {g.name: g.value for g in enums.GameType} == {
        "NON_COOPERATIVE": GameDecision.GAME_NON_COOPERATIVE, "COOPERATIVE": GameDecision.GAME_COOPERATIVE}


def test_origins_lanes_sensors_and_the_sentinel_match_the_messages():
    assert {o.name: o.value for o in enums.Origin} == {
        "MAINLINE": VehicleStates.ORIGIN_MAINLINE, "RAMP": VehicleStates.ORIGIN_RAMP}
    assert enums.LANE_RAMP == VehicleStates.LANE_RAMP
    assert {s.name: s.value for s in enums.Sensor} == {
        "FRONT": RadarDetections.SENSOR_FRONT, "REAR": RadarDetections.SENSOR_REAR}
    assert enums.NO_LANE_CHANGE == CavCommands.NO_LANE_CHANGE
    assert enums.NO_LANE_CHANGE < enums.LANE_RAMP  # the sentinel is no lane a command can name
