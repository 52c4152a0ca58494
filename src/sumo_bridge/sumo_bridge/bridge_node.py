"""The ``sumo_bridge`` node: a thin DDS adapter around :class:`~sumo_bridge.core.BridgeCore`.

Lockstep (pattern of carla-ros-bridge's synchronous mode): step k's states, radar and
StepInfo go out with step id k; the node waits until every active CAV's command for step k
has arrived on /cav_commands, applies them and steps SUMO. A CAV whose command is missing
when ``bridge.command_timeout`` (wall clock) expires becomes an *orphan*: SUMO's driver model
drives it and the bridge stops waiting for it, so a dead or stalled host costs one timeout,
not one per step, and the run never hangs. Any command for an orphan (a restarted host
catching up) makes the bridge wait for it again. The run's metrics are computed here, from the
same per-step data direct mode uses (``collected_metrics.json`` and ``trajectories.npz`` in
``output_dir``), so they never depend on a subscriber keeping up. Parameters: the scenario tree under
``scenario.*`` (see :mod:`sumo_bridge.scenario`), ``output_dir``, and ``agent_hosts``: the
number of agent processes whose /step subscription and /cav_commands publisher must be
discovered before step 0 is published (``startup_timeout`` bounds that wait).
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path

import rclpy
from rampgame_msgs.msg import (CavCommands, DriverInput, RadarDetections, RunStatus, ScenarioInfo, StepInfo,
                               VehicleStates)
from rcl_interfaces.msg import IntegerRange, ParameterDescriptor
from rclpy.duration import Duration
from rclpy.exceptions import InvalidParameterValueException
from rclpy.executors import ExternalShutdownException
from rclpy.experimental import EventsExecutor
from rclpy.node import Node
from rclpy.utilities import remove_ros_args
from rosgraph_msgs.msg import Clock
from std_msgs.msg import UInt64

from rampgame_wire.conversions import commands_from, radar_detections, status_counts, step_info, vehicle_states
from rampgame_wire.protocol import (CLOCK_QOS, INPUT_QOS, LATCHED_QOS, RECORDER_PROGRESS_EVERY, STEP_QOS,
                                    TOPIC_CAV_STATES, TOPIC_CLOCK, TOPIC_COMMANDS, TOPIC_DRIVER_INPUT,
                                    TOPIC_LEGACY_STATES, TOPIC_RADAR, TOPIC_RECORDER_PROGRESS, TOPIC_RUN_STATUS,
                                    TOPIC_SCENARIO, TOPIC_STEP, partition_of, stamp)
from rampgame_wire.parameters import config_mapping_from_parameters, declare_config_parameters, reject_changes_of
from rampgame_wire.records import Command
from sumo_bridge.core import BridgeCore, DriverInput as DriverInputRecord
from sumo_bridge.metrics import MetricsCollector
from rampgame_moves import MovesModel
from sumo_bridge.scenario import UNIT_RANGES, ScenarioConfig

FREE_RUN_BURST = 200  # steps advanced per timer tick while no CAV is active
FINISH_ACK_TIMEOUT_S = 10.0
RECORDER_TIMEOUT_S = 30.0  # s of wall time a recorder may stay silent while the bridge waits for it


class SumoBridgeNode(Node):
    """Owns SUMO and runs the lockstep protocol over DDS."""

    def __init__(self, **kwargs) -> None:
        super().__init__("sumo_bridge", **kwargs)
        self._names = declare_config_parameters(self, "scenario", ScenarioConfig(), UNIT_RANGES)
        self.declare_parameter("output_dir", "results/bridge")
        self.declare_parameter("agent_hosts", 1, ParameterDescriptor(
            description="agent processes (fleets, single agents) to wait for before step 0; 0: do not wait",
            integer_range=[IntegerRange(from_value=0, to_value=64, step=1)]))
        self.declare_parameter("observers", 0, ParameterDescriptor(
            description="extra subscribers of /legacy_states (recorders) to wait for before step 0",
            integer_range=[IntegerRange(from_value=0, to_value=16, step=1)]))
        self.declare_parameter("recorder_window", 500, ParameterDescriptor(
            description="steps the bridge may run ahead of the last step its recorder holds whole "
                        "(/recorder/progress; with observers > 0), so that a slow recorder loses nothing",
            integer_range=[IntegerRange(from_value=RECORDER_PROGRESS_EVERY * 2, to_value=1900, step=1)]))
        self.declare_parameter("startup_timeout", 30.0, ParameterDescriptor(
            description="s of wall time to wait for the agent hosts before starting anyway"))
        scenario = ScenarioConfig.from_mapping(config_mapping_from_parameters(self, "scenario", self._names))
        self.add_on_set_parameters_callback(reject_changes_of(
            lambda name: name.startswith("scenario.") or name == "output_dir",
            "are fixed once the scenario has been loaded"))
        self.output_dir = Path(self.get_parameter("output_dir").value)
        self.core = BridgeCore(scenario, self.output_dir)
        self.scenario = scenario
        self.metrics = MetricsCollector(scenario.bridge.step_length, self.core.frame.merge_zone_length)
        self.done = False
        self._pub_clock = self.create_publisher(Clock, TOPIC_CLOCK, CLOCK_QOS)
        self._pub_legacy = self.create_publisher(VehicleStates, TOPIC_LEGACY_STATES, STEP_QOS)
        self._pub_cavs = self.create_publisher(VehicleStates, TOPIC_CAV_STATES, STEP_QOS)
        self._pub_radar = self.create_publisher(RadarDetections, TOPIC_RADAR, STEP_QOS)
        self._pub_step = self.create_publisher(StepInfo, TOPIC_STEP, STEP_QOS)
        self._pub_status = self.create_publisher(RunStatus, TOPIC_RUN_STATUS, STEP_QOS)
        self._pub_scenario = self.create_publisher(ScenarioInfo, TOPIC_SCENARIO, LATCHED_QOS)
        self.create_subscription(CavCommands, TOPIC_COMMANDS, self._on_commands, STEP_QOS)
        if scenario.bridge.human_vehicle:
            self.create_subscription(DriverInput, TOPIC_DRIVER_INPUT, self._on_driver_input, INPUT_QOS)
        self._commands: list[Command] = []     # everything received for the current step
        self._answered: set[str] = set()        # CAVs with a command for the current step
        self._declared: list[tuple[str, str, int]] = []
        self.orphans: set[str] = set()           # CAVs whose host missed a deadline; not waited for
        self.gone_hosts: set[str] = set()        # hosts that missed a deadline and have not answered since
        self._partitions: dict[str, tuple[int, int]] = {}  # fleet host -> (partition index, partition count)
        self._deadline = 0.0
        self._wall_start = time.monotonic()
        has_cavs = any(d.is_cav for d in self.core.departures)
        self._agent_hosts = self.get_parameter("agent_hosts").value if has_cavs else 0
        self._observers = self.get_parameter("observers").value
        self._recorder_window = self.get_parameter("recorder_window").value
        self._recorded = -1                      # the last step the recorder holds whole
        self._recorder_heard = 0.0               # when it last told us
        self._recorder_wait: float | None = None  # since when the bridge waits for it, or None
        self._recorder_lost = False
        if self._observers:
            self.create_subscription(UInt64, TOPIC_RECORDER_PROGRESS, self._on_recorder_progress, STEP_QOS)
        self._startup_deadline = time.monotonic() + self.get_parameter("startup_timeout").value
        self.started = False
        self._status_published: tuple[int, ...] | None = None  # the counts of the last /run_status sent
        self._publish_scenario()
        self._timer = self.create_timer(0.001, self._tick)
        self.get_logger().info(f"scenario ready: {len(self.core.departures)} vehicles, "
                               f"{sum(d.is_cav for d in self.core.departures)} CAVs; output in {self.output_dir}")

    # -- lockstep -----------------------------------------------------------------------
    def _on_commands(self, msg: CavCommands) -> None:
        if self.done or not self.started:
            return
        current = self.core.current.step
        commands, declared = commands_from(msg)
        if msg.step == current:
            self._declared.extend(declared)
        # stale or foreign commands go to the core too, which rejects and counts them
        self._commands.extend(commands)
        # only a valid command answers for its CAV: a bad one must not make the bridge stop waiting
        self._answered.update(c.vehicle_id for c in commands if self.core.check(c) is None)
        if msg.partition_count > 0:
            self._partitions[msg.host] = (msg.partition_index, msg.partition_count)
        if msg.host in self.gone_hosts:
            self.gone_hosts.discard(msg.host)
            self.get_logger().info(f"step {current}: host {msg.host} answers again")
        returning = self.orphans.intersection(c.vehicle_id for c in commands)
        if returning:
            self.orphans -= returning
            self.get_logger().info(f"step {current}: commands for {sorted(returning)} again; waiting for them")
        if self._complete() and self._paced():
            self._advance()

    def _on_driver_input(self, msg: DriverInput) -> None:
        if msg.vehicle_id != self.core.human_vehicle or not math.isfinite(msg.acceleration) \
                or msg.lane_change not in (-1, 0, 1):
            self.get_logger().warning(f"ignored driver input for {msg.vehicle_id!r}: acceleration "
                                      f"{msg.acceleration}, lane change {msg.lane_change}", throttle_duration_sec=1.0)
            return
        self.core.drive_human(DriverInputRecord(float(msg.acceleration), int(msg.lane_change)))

    def _on_recorder_progress(self, msg: UInt64) -> None:
        self._recorded = max(self._recorded, msg.data)
        self._recorder_heard = time.monotonic()
        if self._complete() and self._paced():
            self._advance()

    def _recorder_keeps_up(self) -> bool:
        """Whether the next step is within ``recorder_window`` of what the recorder holds. A recorder that stays
        silent for RECORDER_TIMEOUT_S while the bridge waits for it is given up (logged once; the run then
        fails, as its metrics would be incomplete)."""
        if not self._observers or self._recorder_lost:
            return True
        if self.core.current.step - self._recorded <= self._recorder_window:
            self._recorder_wait = None
            return True
        now = time.monotonic()
        if self._recorder_wait is None:
            self._recorder_wait = now
        if now - max(self._recorder_wait, self._recorder_heard) > RECORDER_TIMEOUT_S:
            self._recorder_lost = True
            self.get_logger().error(f"step {self.core.current.step}: the recorder is {self._recorder_window} steps "
                                    f"behind and silent for {RECORDER_TIMEOUT_S:.0f} s; going on without it")
        return False

    def _complete(self) -> bool:
        return all(v in self._answered or v in self.orphans for v in self.core.current.active_cavs)

    def _paced(self) -> bool:
        """Whether the next step may go now: the recorder keeps up and, in real time, the wall clock is there."""
        if not self._recorder_keeps_up():
            return False
        if not self.scenario.bridge.realtime:
            return True
        return time.monotonic() - self._wall_start >= self.core.current.time

    def _start_when_agents_ready(self) -> None:
        hosts = self._agent_hosts
        # matched readers of our own writers, not just discovered nodes: a sample published before a
        # reader is matched is lost to it (the fleets read /step, /cav_states and /radar; a recorder every
        # per-step topic, and counts them from step 0)
        observers = self._observers
        readers = ((self._pub_step, hosts + observers), (self._pub_cavs, hosts + observers),
                   (self._pub_radar, hosts + observers), (self._pub_status, hosts + observers),
                   (self._pub_legacy, observers), (self._pub_clock, observers))
        ready = self.count_publishers(TOPIC_COMMANDS) >= hosts and all(
            publisher.get_subscription_count() >= count for publisher, count in readers)
        if not ready and time.monotonic() < self._startup_deadline:
            return
        if not ready:
            self.get_logger().warning(f"only {self.count_publishers(TOPIC_COMMANDS)} of {hosts} agent hosts "
                                      f"appeared; starting anyway (their CAVs fall back to SUMO)")
        self.started = True
        self._wall_start = time.monotonic()
        self._publish_step()

    def _tick(self) -> None:
        if self.done:
            return
        if not self.started:
            self._start_when_agents_ready()
            return
        if not self.core.current.active_cavs:
            for _ in range(FREE_RUN_BURST):
                if self.done or self.core.current.active_cavs or not self._paced():
                    break
                self._advance()
            return
        if self._complete():
            if self._paced():
                self._advance()
        elif time.monotonic() >= self._deadline:
            missing = [v for v in self.core.current.active_cavs if v not in self._answered and v not in self.orphans]
            self.orphans.update(missing)
            gone = {h for h in map(self._owner, missing) if h is not None} - self.gone_hosts
            self.gone_hosts |= gone
            self.get_logger().warning(f"step {self.core.current.step}: no command for {missing} within "
                                      f"{self.scenario.bridge.command_timeout} s; host(s) {sorted(gone)} marked gone: "
                                      f"SUMO drives their CAVs and new ones of their partition until a host "
                                      f"answers for them")
            self._advance()

    def _owner(self, vehicle_id: str) -> str | None:
        """The host expected to command a CAV: the one that drove it last, else a fleet of its partition (a live
        one first: a restarted fleet takes its partition back)."""
        host = self.core.host_of(vehicle_id)
        if host is not None:
            return host
        fleets = [h for h, (index, count) in self._partitions.items() if partition_of(vehicle_id, count) == index]
        return next((h for h in fleets if h not in self.gone_hosts), fleets[0] if fleets else None)

    def _advance(self) -> None:
        outcome = self.core.advance(self._commands, self._declared)
        if outcome.rejected:
            vehicle_id, reason = outcome.rejected[0]
            self.get_logger().warning(f"step {self.core.current.step - 1}: rejected {len(outcome.rejected)} "
                                      f"command(s), e.g. for {vehicle_id}: {reason}", throttle_duration_sec=1.0)
        self._commands, self._answered, self._declared = [], set(), []
        self.orphans.intersection_update(self.core.current.active_cavs)
        if self.gone_hosts:  # a gone host's new CAVs are not waited for: a dead host costs one timeout in all
            self.orphans.update(v for v in self.core.current.entered if self._owner(v) in self.gone_hosts)
        self._publish_step()  # the final step's states too: recorders see the run to its end
        if self.core.finished:
            self._finish()

    def _publish_step(self) -> None:
        data = self.core.current
        # topics only observers read (a recorder, a viewer, use_sim_time nodes) are built when one is matched:
        # on a volatile topic a sample nobody is matched to read is lost anyway
        if self._pub_clock.get_subscription_count():
            self._pub_clock.publish(Clock(clock=stamp(data.time)))
        if self._pub_legacy.get_subscription_count():
            self._pub_legacy.publish(vehicle_states(data, ~data.is_cav))
        self._pub_cavs.publish(vehicle_states(data, data.is_cav))
        self._pub_radar.publish(radar_detections(data))
        self._pub_step.publish(step_info(data, self.scenario.bridge.step_length))
        self.metrics.observe_data(data)  # after the agents' inputs are out: in their time, not the lockstep's
        status = self._status(finished=False)
        counts = status_counts(status)
        if counts != self._status_published:  # a status topic says what changed, not every tick
            self._pub_status.publish(status)
            self._status_published = counts
        self._deadline = time.monotonic() + self.scenario.bridge.command_timeout

    def _status(self, finished: bool) -> RunStatus:
        c = self.core.counters
        data = self.core.current
        msg = RunStatus(step=data.step, vehicles_in_network=len(data.ids),
                        cavs_controlled=int(data.controlled.sum()), collisions=c.collisions,
                        fallback_steps=c.fallback_steps, orphaned_cavs=len(self.orphans),
                        rejected_commands=c.rejected_commands,
                        clamped_commands=c.clamped_commands, finished=finished)
        msg.header.stamp = stamp(data.time)
        return msg

    def _publish_scenario(self) -> None:
        f = self.core.frame
        msg = ScenarioInfo(merge_zone_length=f.merge_zone_length, ramp_entry_s=f.ramp_entry_s,
                           mainline_entry_s=f.mainline_entry_s, exit_s=f.exit_s, mainline_lanes=f.mainline_lanes,
                           speed_limit=f.speed_limit, step_length=self.scenario.bridge.step_length,
                           seed=self.scenario.demand.seed, human_vehicle=self.scenario.bridge.human_vehicle)
        msg.header.frame_id = "merge"
        self._pub_scenario.publish(msg)

    def _finish(self) -> None:
        self.done = True
        self._timer.cancel()
        self.core.close()
        self._pub_status.publish(self._status(finished=True))
        # the last status ends the fleets and the recorder: make sure it reached them before we exit
        if not self._pub_status.wait_for_all_acked(Duration(seconds=FINISH_ACK_TIMEOUT_S)):
            self.get_logger().warning(f"not every subscriber acknowledged the final /run_status within "
                                      f"{FINISH_ACK_TIMEOUT_S} s")
        summary = {"steps": self.core.current.step, "sim_time_s": self.core.current.time,
                   "truncated": self.core.truncated, **vars(self.core.counters)}
        (self.output_dir / "bridge_summary.json").write_text(json.dumps(summary, indent=2) + "\n")
        self.metrics.write(self.output_dir, MovesModel.load())
        self.get_logger().info(f"run finished at t = {self.core.current.time:.2f} s: {summary}")

    def destroy_node(self) -> None:
        """Close SUMO even when the run was interrupted."""
        self.core.close()
        super().destroy_node()


def main(args: list[str] | None = None) -> None:
    """Entry point of the ``sumo_bridge`` executable."""
    argv = sys.argv if args is None else args
    parser = argparse.ArgumentParser(
        prog="sumo_bridge", description="Run one scenario in SUMO, in lockstep with the CAV agents over DDS. "
        "Parameters: scenario.* (see docs/scenario.md) and output_dir, set with --ros-args -p or --params-file.")
    parser.parse_args(remove_ros_args(argv)[1:])
    rclpy.init(args=argv)
    try:
        node = SumoBridgeNode()
    except (ValueError, InvalidParameterValueException) as error:
        print(f"sumo_bridge: {error}", file=sys.stderr)
        rclpy.try_shutdown()
        sys.exit(2)
    executor = EventsExecutor()
    executor.add_node(node)
    try:
        while rclpy.ok() and not node.done:
            executor.spin_once(timeout_sec=0.1)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
