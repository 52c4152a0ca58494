"""A bag holds the whole run, and gives its metrics, whatever order its messages came in."""

from __future__ import annotations

import pytest

from rampgame_msgs.msg import RadarDetections, RunStatus, ScenarioInfo, VehicleStates
from rclpy.experimental import EventsExecutor
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.serialization import serialize_message

from rampgame_experiments.analysis import metrics_from_bag
from rampgame_observers.bag import BagWriter, read_messages
from rampgame_observers.recorder_node import PER_STEP, RECORDED, RecorderNode
from rampgame_wire import protocol as p
from ros_helpers import spin_until


def test_the_final_status_before_the_last_steps_messages_still_gives_a_whole_bag(ros_context, tmp_path):
    executor = EventsExecutor(context=ros_context)
    recorder = RecorderNode(context=ros_context, parameter_overrides=[Parameter("bag", value=str(tmp_path / "bag"))])
    bridge = Node("fake_bridge", context=ros_context)
    publishers = {topic: bridge.create_publisher(RECORDED[topic][0], topic, RECORDED[topic][2]) for topic in PER_STEP}
    status = bridge.create_publisher(RunStatus, p.TOPIC_RUN_STATUS, p.STEP_QOS)
    for node in (recorder, bridge):
        executor.add_node(node)
    try:
        everyone = [*publishers.values(), status]
        assert spin_until(executor, lambda: all(pub.get_subscription_count() for pub in everyone), timeout_sec=10)
        for topic, pub in publishers.items():  # step 0 whole, step 1 on all topics but one
            pub.publish(RECORDED[topic][0]())
            if topic != p.TOPIC_RADAR:
                pub.publish(RECORDED[topic][0]())
        assert spin_until(executor, lambda: recorder.counts[p.TOPIC_STEP] == 2, timeout_sec=10)
        status.publish(RunStatus(step=1, finished=True))  # the run ended at step 1 ...
        assert not spin_until(executor, lambda: recorder.done, timeout_sec=0.5)  # ... so step 1's radar is awaited
        publishers[p.TOPIC_RADAR].publish(RadarDetections())
        assert spin_until(executor, lambda: recorder.done, timeout_sec=10)
    finally:
        for node in (recorder, bridge):
            node.destroy_node()
    counts = dict.fromkeys(PER_STEP, 0)
    for topic, _, _ in read_messages(tmp_path / "bag", list(PER_STEP)):
        counts[topic] += 1
    assert counts == dict.fromkeys(PER_STEP, 2)


def _bag(path, scenario_last: bool):
    """Three steps of a ramp CAV at 10 m/s and a mainline human at 20 m/s, the latched /scenario first or last."""
    writer = BagWriter(path)
    scenario = serialize_message(ScenarioInfo(merge_zone_length=89.0, step_length=0.02, mainline_lanes=2))
    if not scenario_last:
        writer.write(p.TOPIC_SCENARIO, RECORDED[p.TOPIC_SCENARIO][1], 0, scenario)
    for k in range(3):
        for topic, vehicle, origin, lane, speed in ((p.TOPIC_LEGACY_STATES, "main.0", 0, 0, 20.0),
                                                    (p.TOPIC_CAV_STATES, "ramp.0", 1, -1, 10.0)):
            msg = VehicleStates(step=k, id=[vehicle], origin=[origin], lane=[lane], s=[10.0 + speed * 0.02 * k],
                                speed=[speed], acceleration=[0.0], length=[5.0], x=[0.0], y=[0.0], heading=[0.0],
                                controlled=[origin == 1])
            writer.write(topic, RECORDED[topic][1], 2 * k + origin + 1, serialize_message(msg))
    if scenario_last:
        writer.write(p.TOPIC_SCENARIO, RECORDED[p.TOPIC_SCENARIO][1], 10, scenario)
    writer.close()
    return path


def test_a_bag_whose_scenario_was_recorded_after_the_first_states_gives_the_same_metrics(tmp_path):
    # a latched /scenario reaches a recorder when its reader is matched, which can be after steps have gone out
    first = metrics_from_bag(_bag(tmp_path / "first", scenario_last=False))
    assert first["ramp"]["vehicles"] == 1 and first["ramp"]["avg_speed_mps"] == pytest.approx(10.0)
    assert metrics_from_bag(_bag(tmp_path / "last", scenario_last=True)) == first
