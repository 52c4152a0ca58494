"""The live view: markers (pure and through the graph into the bag), the dashboard's arithmetic,
the teleop keys."""

from __future__ import annotations

import json
import math

import pytest
from rampgame_msgs.msg import RunStatus
from rclpy.experimental import EventsExecutor
from rclpy.parameter import Parameter
from visualization_msgs.msg import Marker

from rampgame_observers.bag import read_messages
from rampgame_bringup.cli import main
from rampgame_observers.dashboard import Dashboard
from rampgame_observers.keyboard import Pedals, split_keys
from rampgame_observers.markers import FALLBACK_RGBA, HUMAN_RGBA, ROLE_RGBA, VehicleView, game_markers
from rampgame_observers.markers_node import GameMarkersNode
from rampgame_experiments.merge_plots import merges, read_tracks
from rampgame_observers.recorder_node import RecorderNode
from rampgame_cav.fleet_node import CavFleetNode
from ros_helpers import spin_until
from sumo_bridge.bridge_node import SumoBridgeNode
from rampgame_wire.config import flatten
from rampgame_wire.protocol import TOPIC_MARKERS
from sumo_bridge.scenario import ScenarioConfig


def _rgba(marker: Marker) -> tuple[float, float, float, float]:
    c = marker.color
    return (c.r, c.g, c.b, c.a)


def test_markers_show_boxes_roles_and_game_links():
    vehicles = [VehicleView("ramp.1", 10.0, 2.0, 0.0, 5.0, True, True),
                VehicleView("main.1", 4.0, 5.0, math.pi / 2, 4.0, True, True),
                VehicleView("main.2", 0.0, 0.0, 0.0, 5.0, False, False),
                VehicleView("main.3", -20.0, 0.0, 0.0, 5.0, True, False),
                VehicleView("ramp.2", -40.0, 0.0, 0.0, 5.0, False, False)]
    roles = {"ramp.1": 2, "main.1": 1, "main.3": 1}
    array = game_markers(Marker().header.stamp, vehicles, roles, [("ramp.1", "main.1", 1), ("ramp.1", "gone", 0)],
                         human="ramp.2")
    assert array.markers[0].action == Marker.DELETEALL
    boxes = {m.id: m for m in array.markers if m.ns == "vehicles"}
    labels = [m.text for m in array.markers if m.ns == "labels"]
    # the box centre is half a length behind the front bumper, along the heading
    assert (boxes[0].pose.position.x, boxes[0].pose.position.y) == (7.5, 2.0)
    assert boxes[1].pose.position.x == pytest.approx(4.0) and boxes[1].pose.position.y == pytest.approx(3.0)
    assert boxes[1].pose.orientation.z == pytest.approx(math.sin(math.pi / 4))
    assert _rgba(boxes[0]) == pytest.approx(ROLE_RGBA[2]) and _rgba(boxes[1]) == pytest.approx(ROLE_RGBA[1])
    assert _rgba(boxes[3]) == pytest.approx(FALLBACK_RGBA) and _rgba(boxes[4]) == pytest.approx(HUMAN_RGBA)
    assert labels == ["ramp.1 follower", "main.1 leader", "main.3 SUMO", "ramp.2 human"]
    links = [m for m in array.markers if m.ns == "games"]
    assert len(links) == 1 and len(links[0].points) == 2  # the link to a vehicle not shown is left out
    assert (links[0].points[0].x, links[0].points[1].y) == (7.5, pytest.approx(3.0))


@pytest.fixture(scope="module")
def recorded_run(tmp_path_factory):
    """40 s of the graph in one process, with the markers node and a bag."""
    import uuid

    import rclpy
    from rclpy.context import Context

    tmp = tmp_path_factory.mktemp("live")
    context = Context()
    rclpy.init(context=context, domain_id=int(uuid.uuid4().int % 100) + 100)
    scenario = ScenarioConfig().replace("demand", flow_veh_per_h=3400.0, duration=40.0, penetration=0.7,
                                        seed=2).replace("bridge", end_time=40.0)
    values = {f"scenario.{k}": v for k, v in flatten(scenario).items()}
    values.update({"output_dir": str(tmp / "bridge"), "startup_timeout": 10.0, "observer_names": ["run_recorder"]})
    executor = EventsExecutor(context=context)
    recorder = RecorderNode(context=context, parameter_overrides=[
        Parameter("bag", value=str(tmp / "bag"))])
    markers = GameMarkersNode(context=context, parameter_overrides=[Parameter("period_steps", value=10)])
    fleet = CavFleetNode(context=context)
    bridge = SumoBridgeNode(context=context, parameter_overrides=[Parameter(k, value=v) for k, v in values.items()])
    nodes = (recorder, markers, fleet, bridge)
    for node in nodes:
        executor.add_node(node)
    try:
        assert spin_until(executor, lambda: recorder.done and markers.done, timeout_sec=300)
        yield tmp / "bag", markers.published
    finally:
        for node in nodes:
            node.destroy_node()
        rclpy.try_shutdown(context=context)


def test_markers_reach_the_bag_through_the_graph(recorded_run):
    bag, published = recorded_run
    arrays = [msg for _, _, msg in read_messages(bag, [TOPIC_MARKERS])]
    # steps 0, 10, ..., 1990 (step 2000 is the last: no step after it)
    assert len(arrays) == published == 200
    kinds = {m.ns for a in arrays for m in a.markers}
    assert {"vehicles", "labels", "games"} <= kinds
    assert all(a.markers[0].action == Marker.DELETEALL for a in arrays)
    assert all(m.header.frame_id == "map" for a in arrays for m in a.markers)
    # what Foxglove needs to decode the topic: the schema in ros2msg form, Marker's definition included
    from rosbags.rosbag2 import Reader
    with Reader(bag) as reader:
        (connection,) = [c for c in reader.connections if c.topic == TOPIC_MARKERS]
    assert connection.msgtype == "visualization_msgs/msg/MarkerArray" and connection.msgdef.format.name == "MSG"
    assert "MSG: visualization_msgs/Marker\n" in connection.msgdef.data


def test_time_space_and_merge_figures_from_the_bag(recorded_run, tmp_path, capsys):
    bag, _ = recorded_run
    tracks = read_tracks(bag)
    events = merges(tracks)
    assert events and all(0.0 <= m.s <= 89.0 + 1.0 and m.lane == 0 for m in events)
    merged_cav = next(m.vehicle_id for m in events if tracks[m.vehicle_id].is_cav)
    assert main(["analyze", str(bag), "--merge", merged_cav, "--plot", str(tmp_path / "merge.png"),
                 "--time-space", str(tmp_path / "ts.png")]) == 0
    summary = json.loads(capsys.readouterr().out.split("\n", 1)[1])
    assert summary["vehicle_id"] == merged_cav and summary["competitor"] in tracks
    assert summary["merge_time_s"] == pytest.approx(next(m.time for m in events if m.vehicle_id == merged_cav))
    for png in ("merge.png", "ts.png"):
        assert (tmp_path / png).stat().st_size > 20_000
    assert main(["analyze", str(bag), "--merge", "ramp.999"]) == 2
    assert "is not in" in capsys.readouterr().err


def test_dashboard_rates_from_status_messages():
    board = Dashboard(step_length=0.02)
    assert board.line() == "waiting for /run_status ..."
    board.add_status(RunStatus(step=0, vehicles_in_network=3), wall=100.0)
    board.add_games(40)
    board.add_status(RunStatus(step=500, vehicles_in_network=12, cavs_controlled=5, orphaned_cavs=1,
                               collisions=0, fallback_steps=7), wall=102.0)
    rtf, games = board.rates()
    assert rtf == pytest.approx(5.0) and games == pytest.approx(4.0)  # 10 s simulated in 2 s; 40 games in 10 s
    assert board.line() == ("t    10.0 s | RTF   5.0x | vehicles  12 | CAVs controlled   5 (orphaned 1) | "
                            "games/s    4.0 | collisions 0 | fallback steps 7")


def test_teleop_keys():
    assert split_keys("w\x1b[A\x1b[Bsa d\x1b[D\x1b[Cq") == ["w", "w", "s", "s", "a", " ", "d", "a", "d", "q"]
    pedals = Pedals(step=1.0)
    assert [pedals.press("w") for _ in range(4)][-1] == (3.0, 0)  # capped at +3
    assert pedals.press("a") == (3.0, 1) and pedals.press("d") == (3.0, -1)
    assert pedals.press(" ") == (0.0, 0)
    assert [pedals.press("s") for _ in range(7)][-1] == (-5.0, 0)  # capped at -5
    assert pedals.press("x") == (-5.0, 0) and pedals.press("q") is None
