"""The sumo_bridge node in lockstep with a trivial client node, in one process."""

from __future__ import annotations

import json
import math

import pytest
from rampgame_msgs.msg import CavCommands, RunStatus, StepInfo, VehicleStates
from rclpy.exceptions import InvalidParameterValueException
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.serialization import serialize_message

from ros_helpers import spin_until
from sumo_bridge.bridge_node import SumoBridgeNode
from rampgame_wire.protocol import STEP_QOS, TOPIC_CAV_STATES, TOPIC_COMMANDS, TOPIC_RUN_STATUS, TOPIC_STEP


ACTIVE = "<an active CAV>"  # placeholder in a bad batch: replaced by the first active CAV of the step


class ConstantClient(Node):
    """Answers every step with one acceleration for every active CAV (or stays silent)."""

    def __init__(self, context, acceleration: float) -> None:
        super().__init__("constant_client", context=context)
        self.acceleration = acceleration
        self.silent_steps: range = range(0)
        self.bad_batches: list[CavCommands] = []
        self.garbage: list[bytes] = []  # published as they are: bytes that are no CavCommands
        self.steps: list[StepInfo] = []
        self.cav_states: dict[int, VehicleStates] = {}
        self.status: list[RunStatus] = []
        self._pub = self.create_publisher(CavCommands, TOPIC_COMMANDS, STEP_QOS)
        self.create_subscription(StepInfo, TOPIC_STEP, self._on_step, STEP_QOS)
        self.create_subscription(VehicleStates, TOPIC_CAV_STATES, lambda m: self.cav_states.__setitem__(m.step, m),
                                 STEP_QOS)
        self.create_subscription(RunStatus, TOPIC_RUN_STATUS, self.status.append, STEP_QOS)

    def _on_step(self, msg: StepInfo) -> None:
        self.steps.append(msg)
        if msg.active_cavs:
            for bad in self.bad_batches:
                bad.step = msg.step if bad.step == 0 else bad.step
                bad.vehicle_id = [msg.active_cavs[0] if v == ACTIVE else v for v in bad.vehicle_id]
                self._pub.publish(bad)
            for data in self.garbage:
                self._pub.publish(data)
            self.bad_batches, self.garbage = [], []
        if not msg.active_cavs or msg.step in self.silent_steps:
            return
        out = CavCommands(step=msg.step, host=self.get_fully_qualified_name())
        out.vehicle_id = list(msg.active_cavs)
        out.acceleration = [self.acceleration] * len(msg.active_cavs)
        out.target_lane = [CavCommands.NO_LANE_CHANGE] * len(msg.active_cavs)
        out.role = [CavCommands.ROLE_FREE] * len(msg.active_cavs)
        self._pub.publish(out)


def _bridge(context, tmp_path, **overrides) -> SumoBridgeNode:
    # seed 2: the first CAV departs at 0.45 s
    params = {"scenario.demand.flow_veh_per_h": 3600.0, "scenario.demand.duration": 20.0,
              "scenario.demand.penetration": 1.0, "scenario.demand.seed": 2,
              "scenario.bridge.end_time": 8.0, "output_dir": str(tmp_path / "bridge"),
              "startup_timeout": 10.0}
    params.update(overrides)
    return SumoBridgeNode(context=context, parameter_overrides=[Parameter(k, value=v) for k, v in params.items()])


@pytest.fixture
def graph(ros_context, tmp_path):
    nodes = []

    def make(acceleration: float = 1.0, **overrides):
        bridge = _bridge(ros_context, tmp_path, **overrides)
        client = ConstantClient(ros_context, acceleration)
        executor = SingleThreadedExecutor(context=ros_context)
        for node in (bridge, client):
            executor.add_node(node)
            nodes.append(node)
        return bridge, client, executor

    yield make
    for node in nodes:
        node.destroy_node()


def _speeds(states: VehicleStates) -> dict[str, float]:
    return dict(zip(states.id, states.speed))


def test_lockstep_commands_change_cav_speeds(graph):
    bridge, client, executor = graph(acceleration=1.0)
    assert spin_until(executor, lambda: bridge.core.current.step >= 100, timeout_sec=60)
    assert bridge.core.counters.fallback_steps == 0
    assert bridge.core.counters.rejected_commands == 0
    # every CAV present at two steps 50 apart gained exactly 50 * 0.02 * 1 m/s^2 = 1 m/s
    first = next(k for k in sorted(client.cav_states) if client.cav_states[k].id)
    later = first + 50
    assert spin_until(executor, lambda: later in client.cav_states, timeout_sec=30)
    before, after = _speeds(client.cav_states[first]), _speeds(client.cav_states[later])
    common = set(before) & set(after)
    assert common
    for vid in common:
        assert after[vid] - before[vid] == pytest.approx(1.0, abs=1e-6)
    # steps were published in order, one id each
    ids = [s.step for s in client.steps]
    assert ids == list(range(ids[0], ids[0] + len(ids)))


def test_braking_command_slows_cavs_against_sumo(graph):
    bridge, client, executor = graph(acceleration=-2.0)
    assert spin_until(executor, lambda: bridge.core.current.step >= 150, timeout_sec=60)
    # 25 steps of -2 m/s^2 take exactly 1 m/s off every CAV, whatever SUMO's driver would do
    before, after = client.cav_states[100], client.cav_states[125]
    drops = [after_v - dict(zip(before.id, before.speed))[vid]
             for vid, after_v in zip(after.id, after.speed) if vid in before.id]
    assert drops and all(d == pytest.approx(-1.0, abs=1e-6) for d in drops)
    assert all(c for vid, c in zip(after.id, after.controlled) if vid in before.id)


def test_silent_cavs_become_orphans_and_return_when_their_host_answers(graph):
    # a 3 s timeout: if the bridge waited for the orphans at every one of the 40 silent steps,
    # the run could not reach step 200 within the 60 s bound
    bridge, client, executor = graph(**{"scenario.bridge.command_timeout": 3.0})
    client.silent_steps = range(60, 100)

    def received(step: int) -> bool:  # 5 steps on, the status sent by ``step`` has long been delivered
        return step in client.cav_states and client.steps[-1].step >= step + 5

    def status_at(step: int) -> RunStatus:  # /run_status goes out when it changes: the last one sent by then
        return [s for s in client.status if s.step <= step][-1]

    assert spin_until(executor, lambda: received(90), timeout_sec=60)
    states = client.cav_states[90]
    assert states.id and not any(states.controlled)  # SUMO drives them now
    active_at_90 = next(len(s.active_cavs) for s in client.steps if s.step == 90)
    assert status_at(90).orphaned_cavs == active_at_90
    assert spin_until(executor, lambda: received(200), timeout_sec=60)
    assert not bridge.session.orphans
    assert status_at(200).orphaned_cavs == 0
    states = client.cav_states[200]
    entered_late = set(client.steps[-1].entered)
    assert all(c for vid, c in zip(states.id, states.controlled) if vid not in entered_late)
    # every active CAV fell back at the 40 silent steps, and at the few steps after them whose
    # commands arrived late (rejected as stale) while the bridge was not waiting for it
    active = {s.step: len(s.active_cavs) for s in client.steps}
    counters = bridge.core.counters
    assert counters.fallback_steps == sum(active[k] for k in client.silent_steps) + counters.rejected_commands


def test_bad_commands_are_rejected_and_counted(graph):
    bridge, client, executor = graph()
    # the oldest CAV has been driven by the client for a while: it holds the lease
    assert spin_until(executor, lambda: bridge.core.counters.controlled_steps > 20, timeout_sec=30)
    nan = CavCommands(vehicle_id=["main.1"], acceleration=[math.nan], target_lane=[CavCommands.NO_LANE_CHANGE],
                      role=[0])
    inf = CavCommands(vehicle_id=[ACTIVE], acceleration=[-math.inf], target_lane=[CavCommands.NO_LANE_CHANGE],
                      role=[0])
    unknown = CavCommands(vehicle_id=["nobody"], acceleration=[1.0], target_lane=[CavCommands.NO_LANE_CHANGE],
                          role=[0])
    stale = CavCommands(step=1, vehicle_id=["main.1"], acceleration=[1.0],
                        target_lane=[CavCommands.NO_LANE_CHANGE], role=[0])
    foreign = CavCommands(host="/intruder", vehicle_id=[ACTIVE], acceleration=[3.0],
                          target_lane=[CavCommands.NO_LANE_CHANGE], role=[0])
    client.bad_batches = [nan, inf, unknown, stale, foreign]
    # the bridge reads /cav_commands raw: bytes cut short or in another encoding are dropped and counted
    whole = serialize_message(CavCommands(step=1, host="/x", vehicle_id=["main.1"], acceleration=[1.0]))
    client.garbage = [whole[:len(whole) // 2], b"\x00\x00\x00\x00" + whole[4:]]
    assert spin_until(executor, lambda: bridge.core.counters.rejected_commands >= 5, timeout_sec=30)
    spin_until(executor, lambda: False, timeout_sec=0.5)  # more steps: nothing else is rejected
    assert bridge.core.counters.rejected_commands == 5 and bridge.malformed_batches == 2
    assert bridge.core.counters.fallback_steps == 0  # the intruder's command displaced nothing
    assert bridge.core.counters.collisions == 0


def test_run_finishes_and_writes_a_summary(graph, tmp_path):
    bridge, client, executor = graph(**{"scenario.bridge.end_time": 3.0})
    assert spin_until(executor, lambda: bridge.done, timeout_sec=60)
    assert spin_until(executor, lambda: any(s.finished for s in client.status), timeout_sec=10)
    summary = json.loads((tmp_path / "bridge" / "bridge_summary.json").read_text())
    assert summary["steps"] == 150 and summary["sim_time_s"] == pytest.approx(3.0)
    assert summary["fallback_steps"] == 0 and summary["controlled_steps"] > 0


def test_out_of_range_parameter_is_a_clear_error(ros_context, tmp_path):
    with pytest.raises((ValueError, InvalidParameterValueException), match="penetration"):
        _bridge(ros_context, tmp_path, **{"scenario.demand.penetration": 1.5})
