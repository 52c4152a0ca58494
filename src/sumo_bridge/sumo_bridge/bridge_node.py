"""The ``sumo_bridge`` node: SUMO over DDS, in lockstep with the CAV agents.

The node adapts two transport-free parts to DDS: :class:`~sumo_bridge.scenario_run.ScenarioRun` (SUMO,
the radar and the V2V channel, stepped with the commands of a step) and
:class:`~sumo_bridge.lockstep.LockstepSession` with :class:`~sumo_bridge.lockstep.RecorderWindow` and
:class:`~sumo_bridge.lockstep.StartupGate` (whom the bridge waits for, and when it stops waiting:
orphans, gone hosts, the recorder's window, startup by name). Step k's states, radar and StepInfo go
out with step id k; when every active CAV's command for k is in, SUMO steps (pattern of
carla-ros-bridge's synchronous mode). Events drive the loop: a command batch, a recorder's progress,
the step's deadline timer, and a timer armed for the executor's next turn while no CAV is waited for.
The run's metrics are computed here, from the same per-step data direct mode uses
(``collected_metrics.json``, ``trajectories.npz`` and, for the tripinfo classes, ``vehicles.json`` in
``output_dir``), so they never depend on a subscriber keeping up. Parameters: the scenario tree under
``scenario.*`` (see :mod:`sumo_bridge.scenario`), ``output_dir``, ``agent_host_names`` and
``observer_names`` (the nodes whose readers and command writers are waited for, by name, before step 0;
``startup_timeout`` bounds it), ``recorder_window``.
"""

from __future__ import annotations

import dataclasses
import json
import math
import time
from pathlib import Path

from rampgame_msgs.msg import (CavCommands, DriverInput, RadarDetections, RunStatus, ScenarioInfo, StepInfo,
                               VehicleStates)
from rcl_interfaces.msg import IntegerRange, ParameterDescriptor
from rclpy.duration import Duration
from rclpy.event_handler import PublisherEventCallbacks, SubscriptionEventCallbacks
from rclpy.exceptions import ParameterUninitializedException
from rclpy.node import Node
from rclpy.parameter import Parameter
from rosgraph_msgs.msg import Clock
from std_msgs.msg import UInt64

from rampgame_fuel import FuelModel
from rampgame_wire.conversions import (commands_from, decode, radar_detections, status_counts, step_info,
                                       vehicle_states)
from rampgame_wire.node_main import run_node
from rampgame_wire.parameters import config_mapping_from_parameters, declare_config_parameters, reject_changes_of
from rampgame_wire.protocol import (CLOCK_QOS, INPUT_QOS, LATCHED_QOS, RECORDER_PROGRESS_EVERY, STEP_QOS,
                                    TOPIC_CAV_STATES, TOPIC_CLOCK, TOPIC_COMMANDS, TOPIC_DRIVER_INPUT,
                                    TOPIC_LEGACY_STATES, TOPIC_RADAR, TOPIC_RECORDER_PROGRESS, TOPIC_RUN_STATUS,
                                    TOPIC_SCENARIO, TOPIC_STEP, stamp)
from rampgame_wire.records import Command
from sumo_bridge.scenario_run import ScenarioRun, DriverInput as DriverInputRecord
from sumo_bridge.lockstep import LockstepSession, RecorderWindow, StartupGate, readers_ready
from sumo_bridge.frame import road_of
from sumo_bridge.metrics import VEHICLES_FILE, MetricsCollector
from sumo_bridge.view_record import VIEW_FILE, ViewRecorder
from sumo_bridge.progress import PROGRESS_EVERY_S, PROGRESS_FILE
from sumo_bridge.scenario import UNIT_RANGES, ScenarioConfig

FREE_RUN_BURST = 200  # steps advanced in one callback while no CAV is active (then the executor's turn)
FINISH_ACK_TIMEOUT_S = 10.0
RECORDER_TIMEOUT_S = 30.0  # s of wall time a recorder may stay silent while the bridge waits for it
STARTUP_RETRY_S = 0.1  # before step 0: the discovery graph is read again this often, besides each match event


class SumoBridgeNode(Node):
    """Owns SUMO and runs the lockstep protocol over DDS."""

    def __init__(self, **kwargs) -> None:
        super().__init__("sumo_bridge", **kwargs)
        self._names = declare_config_parameters(self, "scenario", ScenarioConfig(), UNIT_RANGES)
        self.declare_parameter("output_dir", "results/bridge")
        self.declare_parameter("agent_host_names", Parameter.Type.STRING_ARRAY, ParameterDescriptor(
            description="node names of the agent hosts (fleets, single agents) whose /step readers and "
                        "/cav_commands writers step 0 waits for (default: cav_fleet)"))
        self.declare_parameter("observer_names", Parameter.Type.STRING_ARRAY, ParameterDescriptor(
            description="node names of the recorders whose readers step 0 waits for and whose "
                        "/recorder/progress paces the bridge (default: none)"))
        self.declare_parameter("recorder_window", 500, ParameterDescriptor(
            description="steps the bridge may run ahead of the last step its recorder holds whole "
                        "(/recorder/progress; with observer_names), so that a slow recorder loses nothing",
            integer_range=[IntegerRange(from_value=RECORDER_PROGRESS_EVERY * 2, to_value=1900, step=1)]))
        self.declare_parameter("startup_timeout", 30.0, ParameterDescriptor(
            description="s of wall time to wait for the agent hosts before starting anyway"))
        scenario = ScenarioConfig.from_mapping(config_mapping_from_parameters(self, "scenario", self._names))
        self.add_on_set_parameters_callback(reject_changes_of(
            lambda name: name.startswith("scenario.") or name == "output_dir",
            "are fixed once the scenario has been loaded"))
        self.output_dir = Path(self.get_parameter("output_dir").value)
        self.core = ScenarioRun(scenario, self.output_dir)
        self.scenario = scenario
        self.metrics = MetricsCollector(scenario.bridge.step_length, self.core.frame.merge_zone_length)
        self.view = ViewRecorder(scenario.bridge.step_length, road_of(self.core.net_file, self.core.frame),
                                 self.core.human_vehicle)
        self.done = False
        has_cavs = any(d.is_cav for d in self.core.departures)
        self.hosts = self._string_list("agent_host_names", ["cav_fleet"]) if has_cavs else []
        self.observers = self._string_list("observer_names", [])
        self.session = LockstepSession(scenario.bridge.command_timeout, time.monotonic, self.core.host_of)
        self.recorder = RecorderWindow(self.get_parameter("recorder_window").value, RECORDER_TIMEOUT_S,
                                       time.monotonic) if self.observers else None
        self._gate = StartupGate(self.get_parameter("startup_timeout").value, time.monotonic)
        self.started = False
        matched = PublisherEventCallbacks(matched=lambda _: self._try_start())
        self._pub_clock = self.create_publisher(Clock, TOPIC_CLOCK, CLOCK_QOS, event_callbacks=matched)
        self._pub_legacy = self.create_publisher(VehicleStates, TOPIC_LEGACY_STATES, STEP_QOS,
                                                 event_callbacks=matched)
        self._pub_cavs = self.create_publisher(VehicleStates, TOPIC_CAV_STATES, STEP_QOS, event_callbacks=matched)
        self._pub_radar = self.create_publisher(RadarDetections, TOPIC_RADAR, STEP_QOS, event_callbacks=matched)
        self._pub_step = self.create_publisher(StepInfo, TOPIC_STEP, STEP_QOS, event_callbacks=matched)
        self._pub_status = self.create_publisher(RunStatus, TOPIC_RUN_STATUS, STEP_QOS, event_callbacks=matched)
        self._pub_scenario = self.create_publisher(ScenarioInfo, TOPIC_SCENARIO, LATCHED_QOS)
        # the per-step topics go out and /cav_commands comes in as CDR bytes (rampgame_wire.cdr): no message object
        self.create_subscription(CavCommands, TOPIC_COMMANDS, self._on_commands, STEP_QOS, raw=True,
                                 event_callbacks=SubscriptionEventCallbacks(matched=lambda _: self._try_start()))
        if scenario.bridge.human_vehicle:
            self.create_subscription(DriverInput, TOPIC_DRIVER_INPUT, self._on_driver_input, INPUT_QOS)
        if self.recorder is not None:
            self.create_subscription(UInt64, TOPIC_RECORDER_PROGRESS, self._on_recorder_progress, STEP_QOS)
        self._commands: list[Command] = []     # everything received for the current step
        self.malformed_batches = 0
        self._declared: list[tuple[str, str, int]] = []
        self._wall_start = time.monotonic()
        self._status_published: tuple[int, ...] | None = None  # the counts of the last /run_status sent
        # the loop's events besides the messages: the step's deadline, a free run's next burst, a paced step
        self._deadline_timer = self.create_timer(scenario.bridge.command_timeout, self._on_deadline)
        self._deadline_timer.cancel()
        self._continue = self.create_timer(0.0, self._on_continue)  # armed (reset) for the executor's next turn
        self._continue.cancel()
        self._pacing_timer = None
        self._startup_timer = self.create_timer(STARTUP_RETRY_S, self._try_start)
        self.create_timer(PROGRESS_EVERY_S, self._report_progress)
        self._publish_scenario()
        self.get_logger().info(f"scenario ready: {len(self.core.departures)} vehicles, "
                               f"{sum(d.is_cav for d in self.core.departures)} CAVs; output in {self.output_dir}")
        self._try_start()

    def _string_list(self, name: str, default: list[str]) -> list[str]:
        try:
            return [v for v in self.get_parameter(name).value if v]
        except ParameterUninitializedException:
            return default

    # -- startup ------------------------------------------------------------------------
    def _try_start(self) -> None:
        """Step 0 goes out once every expected reader of our step topics (the agent hosts and the observers) and
        every expected /cav_commands writer is there by name and matched: a sample published before a reader is
        matched is lost to it (fleets read /step, /cav_states, /radar, /run_status; a recorder every per-step
        topic, counted from step 0)."""
        if self.started or self.done:
            return
        everyone = [*self.hosts, *self.observers]
        readers = ((self._pub_step, everyone), (self._pub_cavs, everyone), (self._pub_radar, everyone),
                   (self._pub_status, everyone), (self._pub_legacy, self.observers),
                   (self._pub_clock, self.observers))
        ready = all(readers_ready(names, self._endpoint_names(self.get_subscriptions_info_by_topic, p.topic_name),
                                  p.get_subscription_count()) for p, names in readers)
        writers = self._endpoint_names(self.get_publishers_info_by_topic, TOPIC_COMMANDS)
        ready = ready and set(self.hosts) <= set(writers)
        decision = self._gate.decide(ready)
        if decision is None:
            return
        if decision == "late":
            self.get_logger().warning(f"not every agent host of {self.hosts} (nor observer of {self.observers}) "
                                      f"appeared; starting anyway (their CAVs fall back to SUMO)")
        self.started = True
        self._startup_timer.cancel()
        self._wall_start = time.monotonic()
        self._publish_step()
        self._step_when_ready()

    def _endpoint_names(self, lookup, topic: str) -> list[str]:
        own = self.get_name()
        return [info.node_name for info in lookup(topic) if info.node_name != own]

    # -- lockstep -----------------------------------------------------------------------
    def _on_commands(self, data: bytes) -> None:
        if self.done or not self.started:
            return
        try:
            msg = decode(CavCommands, data)
        except ValueError as error:
            self.malformed_batches += 1
            self.get_logger().warning(f"ignored a malformed command batch ({self.malformed_batches} so far): {error}",
                                      throttle_duration_sec=1.0)
            return
        current = self.core.current.step
        commands, declared = commands_from(msg)
        if msg.step == current:
            self._declared.extend(declared)
        # stale or foreign commands go to the scenario run too, which rejects and counts them
        self._commands.extend(commands)
        # only a valid command answers for its CAV: a bad one must not make the bridge stop waiting
        back, returning = self.session.answer(msg.host, [c.vehicle_id for c in commands if self.core.check(c) is None],
                                              [c.vehicle_id for c in commands],
                                              (msg.partition_index, msg.partition_count)
                                              if msg.partition_count > 0 else None)
        if back:
            self.get_logger().info(f"step {current}: host {msg.host} answers again")
        if returning:
            self.get_logger().info(f"step {current}: commands for {sorted(returning)} again; waiting for them")
        self._step_when_ready()

    def _on_driver_input(self, msg: DriverInput) -> None:
        if msg.vehicle_id != self.core.human_vehicle or not math.isfinite(msg.acceleration) \
                or msg.lane_change not in (-1, 0, 1):
            self.get_logger().warning(f"ignored driver input for {msg.vehicle_id!r}: acceleration "
                                      f"{msg.acceleration}, lane change {msg.lane_change}", throttle_duration_sec=1.0)
            return
        self.core.drive_human(DriverInputRecord(float(msg.acceleration), int(msg.lane_change)))

    def _on_recorder_progress(self, msg: UInt64) -> None:
        self.recorder.progress(msg.data)
        self._step_when_ready()

    def _on_deadline(self) -> None:
        """The step's command timeout: the missing CAVs become orphans (SUMO drives them) and the step goes on."""
        if self.done or not self.started or self.session.complete() or not self.session.timed_out():
            return
        missing, gone = self.session.give_up()
        self.get_logger().warning(f"step {self.core.current.step}: no command for {missing} within "
                                  f"{self.scenario.bridge.command_timeout} s; host(s) {sorted(gone)} marked gone: "
                                  f"SUMO drives their CAVs and new ones of their partition until a host "
                                  f"answers for them")
        self._step_when_ready()

    def _step_when_ready(self) -> None:
        """Advance while the step is complete (no CAV waited for: none active, or orphans only) and paced, at most
        a burst of steps before the executor's next turn; a step waiting for commands, progress or the wall
        clock comes back here on that event (a command batch, /recorder/progress, the deadline, a pacing timer)."""
        for _ in range(FREE_RUN_BURST):
            if self.done or not self.started or not self.session.complete() or not self._paced():
                return
            self._advance()
        self._continue.reset()

    def _on_continue(self) -> None:
        self._continue.cancel()
        self._step_when_ready()

    def _paced(self) -> bool:
        """Whether the next step may go now: the recorder keeps up and, in real time, the wall clock is there."""
        step = self.core.current.step
        if self.recorder is not None and not self.recorder.keeps_up(step):
            if self.recorder.lost:
                self.get_logger().error(f"step {step}: the recorder is {self.recorder.window} steps behind and "
                                        f"silent for {RECORDER_TIMEOUT_S:.0f} s; going on without it")
                return True
            self._pace_in(RECORDER_TIMEOUT_S)  # its progress comes back earlier, unless it went silent
            return False
        if not self.scenario.bridge.realtime:
            return True
        wait = self.core.current.time - (time.monotonic() - self._wall_start)
        if wait > 0:
            self._pace_in(wait)
            return False
        return True

    def _pace_in(self, seconds: float) -> None:
        """Come back to the step in ``seconds`` (one pending timer at a time)."""
        if self._pacing_timer is not None:
            self.destroy_timer(self._pacing_timer)

        def fire() -> None:
            self.destroy_timer(self._pacing_timer)
            self._pacing_timer = None
            self._step_when_ready()

        self._pacing_timer = self.create_timer(seconds, fire)

    def _advance(self) -> None:
        data = self.core.current
        outcome = self.core.advance(self._commands, self._declared)
        self.view.observe(data, outcome.applied)
        if outcome.rejected:
            vehicle_id, reason = outcome.rejected[0]
            self.get_logger().warning(f"step {self.core.current.step - 1}: rejected {len(outcome.rejected)} "
                                      f"command(s), e.g. for {vehicle_id}: {reason}", throttle_duration_sec=1.0)
        self._commands, self._declared = [], []
        self._publish_step()  # the final step's states too: recorders see the run to its end
        if self.core.finished:
            self._finish()

    def _publish_step(self) -> None:
        data = self.core.current
        self.session.begin_step(data.active_cavs, data.entered)
        if data.active_cavs:
            self._deadline_timer.reset()
        else:
            self._deadline_timer.cancel()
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
        if counts != self._status_published:  # a status topic says what changed, not every step
            self._pub_status.publish(status)
            self._status_published = counts

    def _report_progress(self) -> None:
        """The run's progress in the log and in ``PROGRESS_FILE`` (written whole, then renamed)."""
        if not self.started or self.done:
            return
        progress, wall = self.core.progress(), time.monotonic() - self._wall_start
        self.get_logger().info(progress.line(wall))
        tmp = self.output_dir / (PROGRESS_FILE + ".tmp")
        tmp.write_text(json.dumps({**dataclasses.asdict(progress), "wall_s": wall}) + "\n")
        tmp.replace(self.output_dir / PROGRESS_FILE)

    def _status(self, finished: bool) -> RunStatus:
        c = self.core.counters
        data = self.core.current
        msg = RunStatus(step=data.step, vehicles_in_network=len(data.ids),
                        cavs_controlled=int(data.controlled.sum()), collisions=c.collisions,
                        fallback_steps=c.fallback_steps, orphaned_cavs=len(self.session.orphans),
                        rejected_commands=c.rejected_commands,
                        clamped_commands=c.clamped_commands, finished=finished)
        msg.header.stamp = stamp(data.time)
        return msg

    def _publish_scenario(self) -> None:
        f = self.core.frame
        msg = ScenarioInfo(merge_zone_length=f.merge_zone_length, ramp_entry_s=f.ramp_entry_s,
                           mainline_entry_s=f.mainline_entry_s, exit_s=f.exit_s, mainline_lanes=f.mainline_lanes,
                           speed_limit=f.speed_limit, step_length=self.scenario.bridge.step_length,
                           seed=self.scenario.demand.seed, human_vehicle=self.scenario.bridge.human_vehicle,
                           network_file=str(self.core.net_file))
        msg.header.frame_id = "merge"
        self._pub_scenario.publish(msg)

    def _finish(self) -> None:
        self.done = True
        self._deadline_timer.cancel()
        self.core.close()
        self._pub_status.publish(self._status(finished=True))
        # the last status ends the fleets and the recorder: make sure it reached them before we exit
        if not self._pub_status.wait_for_all_acked(Duration(seconds=FINISH_ACK_TIMEOUT_S)):
            self.get_logger().warning(f"not every subscriber acknowledged the final /run_status within "
                                      f"{FINISH_ACK_TIMEOUT_S} s")
        summary = {"steps": self.core.current.step, "sim_time_s": self.core.current.time,
                   "truncated": self.core.truncated, **vars(self.core.counters)}
        (self.output_dir / "bridge_summary.json").write_text(json.dumps(summary, indent=2) + "\n")
        (self.output_dir / VEHICLES_FILE).write_text(json.dumps(
            {"ramp": sorted(d.vehicle_id for d in self.core.departures if self.core.is_ramp_vehicle(d.vehicle_id))})
            + "\n")
        self.metrics.write(self.output_dir, FuelModel.load())
        self.view.write(self.output_dir / VIEW_FILE)
        self.get_logger().info(f"run finished at t = {self.core.current.time:.2f} s: {summary}")

    def destroy_node(self) -> None:
        """Close SUMO even when the run was interrupted."""
        self.core.close()
        super().destroy_node()


def main(args: list[str] | None = None) -> None:
    """Entry point of the ``sumo_bridge`` executable."""
    run_node(args, "sumo_bridge", "Run one scenario in SUMO, in lockstep with the CAV agents over DDS. Parameters: "
             "scenario.* (see docs/scenario.md) and output_dir, set with --ros-args -p or --params-file.",
             SumoBridgeNode)
