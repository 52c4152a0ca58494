"""A person at the keyboard, simulated with tmux send-keys: keys in -> the human-driven vehicle's
speed and lane change in the recorded bag, while the bridge runs in real time among CAVs."""

from __future__ import annotations

import shutil
import subprocess
import uuid

import pytest
from rampgame_msgs.msg import VehicleStates
from rclpy.experimental import EventsExecutor
from rclpy.parameter import Parameter

from rampgame_observers.bag import read_messages
from rampgame_observers.recorder_node import RecorderNode
from rampgame_cav.fleet_node import CavFleetNode
from rampgame_wire.enums import Origin
from ros_helpers import installed_executable, spin_until
from sumo_bridge.bridge_node import SumoBridgeNode
from rampgame_wire.config import flatten
from sumo_bridge.demand import departures
from rampgame_wire.protocol import STEP_QOS, TOPIC_DRIVER_INPUT, TOPIC_LEGACY_STATES
from sumo_bridge.scenario import ScenarioConfig

pytestmark = pytest.mark.skipif(shutil.which("tmux") is None, reason="tmux is not installed")


def _tmux(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run(["tmux", *args], capture_output=True, text=True, check=False, timeout=10)


def test_keys_drive_the_human_vehicle_in_the_recorded_states(ros_context, tmp_path):
    scenario = ScenarioConfig().replace("demand", flow_veh_per_h=2400.0, duration=40.0, penetration=0.5, seed=4)
    human = next(d for d in departures(scenario.demand, 2)
                 if d.origin == Origin.MAINLINE and not d.is_cav and d.time > 1.0 and d.depart_lane == 0)
    scenario = scenario.replace("bridge", realtime=True, end_time=human.time + 14.0, human_vehicle=human.vehicle_id)
    values = {f"scenario.{k}": v for k, v in flatten(scenario).items()}
    values.update({"output_dir": str(tmp_path / "bridge"), "startup_timeout": 10.0, "observer_names": ["run_recorder"]})
    executor = EventsExecutor(context=ros_context)
    recorder = RecorderNode(context=ros_context, parameter_overrides=[
        Parameter("bag", value=str(tmp_path / "bag"))])
    fleet = CavFleetNode(context=ros_context)
    bridge = SumoBridgeNode(context=ros_context, parameter_overrides=[Parameter(k, value=v) for k, v in values.items()])
    speeds: dict[int, tuple[float, int]] = {}

    def on_states(msg: VehicleStates) -> None:
        if human.vehicle_id in msg.id:
            i = msg.id.index(human.vehicle_id)
            speeds[msg.step] = (msg.speed[i], msg.lane[i])

    watcher = fleet.create_subscription(VehicleStates, TOPIC_LEGACY_STATES, on_states, STEP_QOS)
    nodes = (recorder, fleet, bridge)
    for node in nodes:
        executor.add_node(node)
    session = f"teleop_{uuid.uuid4().hex[:8]}"
    teleop = (f"ROS_DOMAIN_ID={ros_context.get_domain_id()} {installed_executable('rampgame_observers', 'teleop')} "
              f"--ros-args -p vehicle_id:={human.vehicle_id}; echo teleop-exit-$?; sleep 30")
    assert _tmux("new-session", "-d", "-s", session, "-x", "160", "-y", "10", teleop).returncode == 0
    try:
        assert spin_until(executor, lambda: len(speeds) > 25, timeout_sec=60), "the human's vehicle never entered"
        start = max(speeds)
        v0, lane0 = speeds[start]
        _tmux("send-keys", "-t", session, "s", "s", "s", "s")  # brake at -4 m/s^2
        assert spin_until(executor, lambda: speeds[max(speeds)][0] < v0 - 4.0, timeout_sec=10), speeds[max(speeds)]
        _tmux("send-keys", "-t", session, "Space", "a")  # coast, then one lane to the left
        assert spin_until(executor, lambda: speeds[max(speeds)][1] == lane0 + 1, timeout_sec=10)
        _tmux("send-keys", "-t", session, "q")
        assert spin_until(executor, lambda: "teleop-exit-130" in _tmux("capture-pane", "-p", "-t", session).stdout,
                          timeout_sec=10), _tmux("capture-pane", "-p", "-t", session).stdout
        assert spin_until(executor, lambda: recorder.done, timeout_sec=60)
    finally:
        _tmux("kill-session", "-t", session)
        fleet.destroy_subscription(watcher)
        for node in nodes:
            node.destroy_node()
    assert bridge.core.counters.human_steps > 0 and bridge.core.counters.collisions == 0
    # the recorded bag holds the person's inputs and what they did to the vehicle
    inputs = [msg for _, _, msg in read_messages(tmp_path / "bag", [TOPIC_DRIVER_INPUT])]
    assert [m.acceleration for m in inputs if m.lane_change == 1] == [0.0]
    assert min(m.acceleration for m in inputs) == -4.0
    recorded = {}
    for _, _, msg in read_messages(tmp_path / "bag", [TOPIC_LEGACY_STATES]):
        if human.vehicle_id in msg.id:
            i = msg.id.index(human.vehicle_id)
            recorded[msg.step] = (msg.speed[i], msg.lane[i])
    after = [recorded[k] for k in sorted(recorded) if k > start]
    assert min(v for v, _ in after) < v0 - 4.0 and any(lane == lane0 + 1 for _, lane in after)
    # braking was held at -4 m/s^2: speed falls by 0.08 m/s per step while braking
    drops = [round(after[i][0] - after[i + 1][0], 6) for i in range(len(after) - 1)]
    assert drops.count(0.08) > 20


def test_a_lane_change_survives_a_newer_input_within_one_step(tmp_path):
    from sumo_bridge.scenario_run import ScenarioRun, DriverInput

    scenario = ScenarioConfig().replace("demand", flow_veh_per_h=1400.0, duration=30.0, penetration=0.0, seed=4)
    human = next(d for d in departures(scenario.demand, 2) if d.origin == Origin.MAINLINE and d.depart_lane == 0)
    core = ScenarioRun(scenario.replace("bridge", human_vehicle=human.vehicle_id), tmp_path)
    try:
        while human.vehicle_id not in core.current.ids:
            core.advance([])
        # "a" then "w" pressed within one step: the second input must not cancel the lane change
        core.drive_human(DriverInput(0.0, 1))
        core.drive_human(DriverInput(1.0, 0))
        for _ in range(10):
            core.advance([])
        i = core.current.index[human.vehicle_id]
        assert core.current.lane[i] == 1
        assert core.counters.human_steps == 10
    finally:
        core.close()
