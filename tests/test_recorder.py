"""The recorder closes its bag only once it holds the whole run, whatever order the last messages come in."""

from __future__ import annotations

from rampgame_msgs.msg import RadarDetections, RunStatus
from rclpy.experimental import EventsExecutor
from rclpy.node import Node
from rclpy.parameter import Parameter

from rampgame_bringup.bag import read_messages
from rampgame_bringup.recorder_node import PER_STEP, RECORDED, RecorderNode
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
