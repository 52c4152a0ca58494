"""CAV agents over DDS: one ``CavAgentNode`` per CAV, hosted by a ``CavFleetNode``.

The fleet node does the transport in bulk (one subscription per topic, one command batch
per step) and hands each agent node only its own vehicle's slice: its state, its radar
returns and the V2V messages the bridge lists as delivered to it. An agent computes step k
only when the fleet holds all of these for step k (see docs/architecture.md), so results do
not depend on DDS timing or on how many fleets share the CAVs. Executables: ``cav_fleet``
(every CAV of a partition) and ``cav_agent`` (one named CAV in its own process).
"""

from __future__ import annotations

import argparse
import sys
import time
from collections import defaultdict

import rclpy
from rampgame_msgs.msg import (CavCommands, GameDecision, GameDecisions, GameInvitations, GameResponses,
                               RadarDetections, RunStatus, ScenarioInfo, StepInfo, VehicleStates)
from rcl_interfaces.msg import ParameterDescriptor
from rclpy.executors import ExternalShutdownException
from rclpy.experimental import EventsExecutor
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.type_description_service import START_TYPE_DESCRIPTION_SERVICE_PARAM
from rclpy.utilities import remove_ros_args

from rampgame_cav.runtime import AgentHost
from rampgame_cav.strategy import Geometry, Origin, StrategyConfig, V2VKind, V2VMessage, strategy_factory
from rampgame_cav.strategy.batch import CavRows, RadarRows
from rampgame_wire.conversions import (append_declared, append_v2v, deliveries, radar_columns, set_commands,
                                       state_columns, v2v_entries)
from rampgame_wire.parameters import config_mapping_from_parameters, declare_config_parameters, reject_changes_of
from rampgame_wire.protocol import (LATCHED_QOS, STEP_QOS, TOPIC_CAV_STATES, TOPIC_COMMANDS, TOPIC_DECISIONS,
                                    TOPIC_INVITATIONS, TOPIC_RADAR, TOPIC_RESPONSES, TOPIC_RUN_STATUS, TOPIC_SCENARIO,
                                    TOPIC_STEP, partition_of, stamp)

V2VKey = tuple[str, str, int, int]  # recipient, sender, kind, sent step


def node_name(vehicle_id: str) -> str:
    """A valid ROS node name for a vehicle id (``main.12`` -> ``cav_main_12``)."""
    return "cav_" + "".join(c if c.isalnum() else "_" for c in vehicle_id)


class CavAgentNode(Node):
    """The agent of one CAV in the ROS graph: a node named after its vehicle (its decisions are computed by
    the fleet's AgentHost, together with the other hosted CAVs')."""

    def __init__(self, vehicle_id: str, **kwargs) -> None:
        # no services, no rosout and not the graph's parameter file: an agent node only names its CAV in the graph
        # (each service is two DDS endpoints more to create and discover for every CAV that enters)
        super().__init__(node_name(vehicle_id), start_parameter_services=False, enable_rosout=False,
                         use_global_arguments=False,
                         parameter_overrides=[Parameter(START_TYPE_DESCRIPTION_SERVICE_PARAM, value=False)], **kwargs)
        self.vehicle_id = vehicle_id


class StepBuffer:
    """Step k's bulk messages as they arrive, and the V2V message store."""

    def __init__(self) -> None:
        self.step_info: dict[int, StepInfo] = {}
        self.cav_states: dict[int, VehicleStates] = {}
        self.radar: dict[int, RadarDetections] = {}
        self.v2v: dict[V2VKey, V2VMessage] = {}
        self.dropped: set[V2VKey] = set()  # malformed messages: lost, never waited for
        self.malformed = 0

    def add_v2v(self, msg: GameInvitations | GameResponses, kind: V2VKind, wanted) -> None:
        """Store the messages of a batch whose recipient satisfies ``wanted``; drop and count malformed ones.

        An entry is malformed when it has a non-finite or negative value, an unknown origin, or
        when the batch's arrays are ragged (the entries past the shortest array)."""
        entries, ragged = v2v_entries(msg)
        self.malformed += ragged
        for sender, recipient, s, speed, acceleration, length, origin, lane, cost_lead, cost_follow in entries:
            if not wanted(recipient):
                continue
            key = (recipient, sender, int(kind), msg.step)
            try:
                self.v2v[key] = V2VMessage(kind, sender, recipient, msg.step, s, speed, acceleration, length,
                                           Origin(origin), lane, cost_lead, cost_follow)
            except ValueError:
                self.malformed += 1  # a CAV cannot trust it: it counts as lost
                self.dropped.add(key)

    def drop_before(self, step: int) -> None:
        for table in (self.step_info, self.cav_states, self.radar):
            for k in [k for k in table if k < step]:
                del table[k]
        for key in [key for key in self.v2v if key[3] < step - 1000]:
            del self.v2v[key]
        self.dropped = {key for key in self.dropped if key[3] >= step - 1000}


class CavFleetNode(Node):
    """Hosts the agent nodes of every CAV of its partition and does their DDS I/O in bulk."""

    def __init__(self, executor, name: str = "cav_fleet", **kwargs) -> None:
        super().__init__(name, **kwargs)
        self.declare_parameter("strategy_name", "game_theory", ParameterDescriptor(
            description="the merging strategy: a built-in name or package.module:Class"))
        strategy_parameters = declare_config_parameters(self, "strategy", StrategyConfig())
        self.declare_parameter("partition_index", 0)
        self.declare_parameter("partition_count", 1)
        self.declare_parameter("vehicle_id", "")
        self.declare_parameter("excluded_vehicles", "", ParameterDescriptor(
            description="comma-separated CAVs this fleet leaves to other hosts (a cav_agent process each)"))
        self.declare_parameter("bridge_timeout", 30.0)
        self._executor = executor
        self.strategy_config = StrategyConfig.from_mapping(
            config_mapping_from_parameters(self, "strategy", strategy_parameters))
        self._strategy = self.get_parameter("strategy_name").value
        strategy_factory(self._strategy)  # an unknown strategy is an error now, not at the first CAV
        self.host: AgentHost | None = None  # made when the geometry is known (/scenario)
        self._index = self.get_parameter("partition_index").value
        self._count = self.get_parameter("partition_count").value
        if not 0 <= self._index < self._count:
            raise ValueError(f"partition_index must lie in [0, partition_count), got {self._index} of {self._count}")
        self._only = self.get_parameter("vehicle_id").value
        self._excluded = {v for v in self.get_parameter("excluded_vehicles").value.split(",") if v}
        self._bridge_timeout = self.get_parameter("bridge_timeout").value
        read_once = set(strategy_parameters) | {"strategy_name", "partition_index", "partition_count", "vehicle_id",
                                                "excluded_vehicles", "bridge_timeout"}
        self.add_on_set_parameters_callback(reject_changes_of(read_once.__contains__,
                                                              "are read once, when the fleet starts"))
        self._hosted: dict[str, bool] = {}  # vehicle id -> whether this fleet hosts it (fixed per id)
        self.geometry: Geometry | None = None
        self.agents: dict[str, CavAgentNode] = {}
        self.buffer = StepBuffer()
        self.next_step = 0
        self.done = False
        self.bridge_lost = False
        self.exit_reason = ""
        self.first_step: int | None = None
        self._last_step_wall = time.monotonic()
        self._pub_commands = self.create_publisher(CavCommands, TOPIC_COMMANDS, STEP_QOS)
        self._pub_invitations = self.create_publisher(GameInvitations, TOPIC_INVITATIONS, STEP_QOS)
        self._pub_responses = self.create_publisher(GameResponses, TOPIC_RESPONSES, STEP_QOS)
        self._pub_decisions = self.create_publisher(GameDecisions, TOPIC_DECISIONS, STEP_QOS)
        self.create_subscription(ScenarioInfo, TOPIC_SCENARIO, self._on_scenario, LATCHED_QOS)
        self.create_subscription(StepInfo, TOPIC_STEP, self._on_step_info, STEP_QOS)
        self.create_subscription(VehicleStates, TOPIC_CAV_STATES, self._on_cav_states, STEP_QOS)
        self.create_subscription(RadarDetections, TOPIC_RADAR, self._on_radar, STEP_QOS)
        self.create_subscription(GameInvitations, TOPIC_INVITATIONS,
                                 lambda m: self._on_v2v(m, V2VKind.INVITATION), STEP_QOS)
        self.create_subscription(GameResponses, TOPIC_RESPONSES, lambda m: self._on_v2v(m, V2VKind.RESPONSE),
                                 STEP_QOS)
        self.create_subscription(RunStatus, TOPIC_RUN_STATUS, self._on_status, STEP_QOS)
        self._bridge_seen = False
        self.create_timer(0.5, self._watch_bridge)
        self.get_logger().info(f"waiting up to {self._bridge_timeout:.0f} s for the bridge on ROS_DOMAIN_ID="
                               f"{self.context.get_domain_id()}")

    def hosts(self, vehicle_id: str) -> bool:
        """Whether this fleet hosts the CAV."""
        ours = self._hosted.get(vehicle_id)
        if ours is None:
            if self._only:
                ours = vehicle_id == self._only
            else:
                ours = vehicle_id not in self._excluded and partition_of(vehicle_id, self._count) == self._index
            self._hosted[vehicle_id] = ours
        return ours

    # -- inputs -------------------------------------------------------------------------
    def _on_scenario(self, msg: ScenarioInfo) -> None:
        if self.geometry is None:
            self.geometry = Geometry(msg.merge_zone_length, int(msg.mainline_lanes), msg.step_length,
                                     msg.mainline_entry_s)
            self.host = AgentHost(self._strategy, self.strategy_config, self.geometry)
        self._try_compute()

    def _on_step_info(self, msg: StepInfo) -> None:
        self._last_step_wall = time.monotonic()
        self.buffer.step_info[msg.step] = msg
        self._try_compute()

    def _on_cav_states(self, msg: VehicleStates) -> None:
        self.buffer.cav_states[msg.step] = msg
        self._try_compute()

    def _on_radar(self, msg: RadarDetections) -> None:
        self.buffer.radar[msg.step] = msg
        self._try_compute()

    def _on_v2v(self, msg, kind: V2VKind) -> None:
        before = self.buffer.malformed
        self.buffer.add_v2v(msg, kind, self.hosts)
        if self.buffer.malformed > before:
            self.get_logger().warning(f"step {msg.step}: dropped {self.buffer.malformed - before} malformed V2V "
                                      f"entries ({self.buffer.malformed} so far)", throttle_duration_sec=1.0)
        self._try_compute()

    def _on_status(self, msg: RunStatus) -> None:
        if msg.finished:
            self.done = True
            self.exit_reason = f"run finished at step {msg.step}"

    def _watch_bridge(self) -> None:
        if self.first_step is None and self.count_publishers(TOPIC_STEP) > 0:
            self._last_step_wall = time.monotonic()  # the bridge is up, waiting for other hosts before step 0
            if not self._bridge_seen:
                self._bridge_seen = True
                self.get_logger().info(f"{TOPIC_STEP} has a publisher: waiting for its first step")
        if self.done or time.monotonic() - self._last_step_wall <= self._bridge_timeout:
            return
        self.done = self.bridge_lost = True
        if self.first_step is None:
            self.exit_reason = f"no step from the bridge within {self._bridge_timeout:.0f} s of start: is it running?"
        else:
            self.exit_reason = (f"no step from the bridge for {self._bridge_timeout:.0f} s after step "
                                f"{self.next_step}: the bridge is gone")

    # -- computing a step ---------------------------------------------------------------
    def _try_compute(self) -> None:
        if self.first_step is None:
            # a fleet starts (or, joining late, resumes) at the first step whose StepInfo, states and radar it
            # all holds: one that joins while the bridge runs may match one topic before another
            buffer = self.buffer
            whole = set(buffer.step_info).intersection(buffer.cav_states, buffer.radar)
            if not whole:
                return
            self.first_step = self.next_step = min(whole)
        while not self.done and self._compute(self.next_step):
            self.next_step += 1

    def _compute(self, k: int) -> bool:
        """Compute step k for every hosted CAV if everything due at k is here; else False."""
        buffer = self.buffer
        info = buffer.step_info.get(k)
        if info is None or self.geometry is None:
            return False
        ours = [v for v in info.active_cavs if self.hosts(v)]
        for vehicle_id in info.left:
            self._hosted.pop(vehicle_id, None)
            self.host.forget(vehicle_id)
            agent = self.agents.pop(vehicle_id, None)
            if agent is not None:
                self._executor.remove_node(agent)
                agent.destroy_node()
        if ours:
            states, radar = buffer.cav_states.get(k), buffer.radar.get(k)
            if states is None or radar is None:
                return False
            due = [key for key in deliveries(info) if self.hosts(key[0])]
            # a message sent before this fleet joined will never come, a malformed one was dropped: both are lost
            due = [key for key in due
                   if key not in buffer.dropped and (key in buffer.v2v or key[3] >= self.first_step)]
            if any(key not in buffer.v2v for key in due):
                return False
            self._run_agents(k, ours, states, radar, due)
        buffer.drop_before(k)
        return True

    def _run_agents(self, k: int, ours: list[str], states: VehicleStates, radar: RadarDetections,
                    due: list[V2VKey]) -> None:
        inbox: dict[str, list[V2VMessage]] = defaultdict(list)
        for key in due:
            inbox[key[0]].append(self.buffer.v2v.pop(key))
        cavs = CavRows(ours, *state_columns(states, ours))
        radar_rows = RadarRows(*radar_columns(radar, ours))
        commands = CavCommands(step=k, host=self.get_fully_qualified_name(), partition_index=self._index,
                               partition_count=0 if self._only else self._count)
        stamp_k = commands.header.stamp = self._stamp(k)
        report_games = self._pub_decisions.get_subscription_count() > 0  # observers only: built when one listens
        for vehicle_id in ours:
            if vehicle_id not in self.agents:
                self._create_agent(vehicle_id)
        agents = self.host.step(k, cavs, radar_rows, {v: tuple(m) for v, m in inbox.items()})
        set_commands(commands, [agent.command(k) for agent in agents])
        sent: dict[V2VKind, list[V2VMessage]] = {V2VKind.INVITATION: [], V2VKind.RESPONSE: []}
        games: list[GameDecision] = []
        for agent in agents:
            vehicle_id, d = agent.vehicle_id, agent.decision
            for m in agent.sent:
                sent[m.kind].append(m)
                append_declared(commands, m.sender, m.recipient, m.kind)
            games.extend(GameDecision(
                ego=vehicle_id, competitor=g.competitor, game_type=int(g.game_type), role=int(g.role),
                ego_cost_lead=g.ego_cost_lead, ego_cost_follow=g.ego_cost_follow,
                competitor_cost_lead=g.competitor_cost_lead, competitor_cost_follow=g.competitor_cost_follow,
                acceleration_lead=g.acceleration_lead, acceleration_follow=g.acceleration_follow)
                for g in (d.games if report_games else ()))
        # the commands first: the bridge steps on them while the V2V goes out (it is due at k + 1 at the
        # earliest, and a fleet waits for what is due before it computes a step)
        self._pub_commands.publish(commands)
        # a batch is built only when it has entries (each message costs its construction and its header's)
        for kind, publisher, batch_type in ((V2VKind.INVITATION, self._pub_invitations, GameInvitations),
                                            (V2VKind.RESPONSE, self._pub_responses, GameResponses)):
            if sent[kind]:
                batch = batch_type(step=k)
                batch.header.stamp = stamp_k
                for m in sent[kind]:
                    append_v2v(batch, m)
                publisher.publish(batch)
        if games:
            decisions = GameDecisions(step=k, decisions=games)
            decisions.header.stamp = stamp_k
            self._pub_decisions.publish(decisions)

    def _stamp(self, k: int):
        return stamp(k * self.geometry.step_length)

    def _create_agent(self, vehicle_id: str) -> CavAgentNode:
        agent = CavAgentNode(vehicle_id, context=self.context)
        self.agents[vehicle_id] = agent
        self._executor.add_node(agent)
        return agent

    def destroy_node(self) -> None:
        """Destroy the hosted agent nodes with the fleet."""
        for agent in self.agents.values():
            self._executor.remove_node(agent)
            agent.destroy_node()
        self.agents.clear()
        super().destroy_node()


def _main(argv: list[str] | None, prog: str, description: str) -> None:
    argv = sys.argv if argv is None else argv
    argparse.ArgumentParser(prog=prog, description=description).parse_args(remove_ros_args(argv)[1:])
    rclpy.init(args=argv)
    executor = EventsExecutor()
    try:
        fleet = CavFleetNode(executor, name=prog)
    except ValueError as error:
        print(f"{prog}: {error}", file=sys.stderr)
        rclpy.try_shutdown()
        sys.exit(2)
    executor.add_node(fleet)
    try:
        while rclpy.ok() and not fleet.done:
            executor.spin_once(timeout_sec=0.1)
        reason = f"exiting: {fleet.exit_reason}; {fleet.buffer.malformed} malformed V2V entries dropped"
        if fleet.bridge_lost:
            fleet.get_logger().error(reason)
        elif fleet.exit_reason:
            fleet.get_logger().info(reason)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        fleet.destroy_node()
        rclpy.try_shutdown()
    if fleet.bridge_lost:
        sys.exit(1)


def fleet_main(args: list[str] | None = None) -> None:
    """Entry point of ``cav_fleet``: the agents of every CAV of one partition."""
    _main(args, "cav_fleet", "Host the CAV agent nodes of one partition (parameters partition_index, "
          "partition_count, strategy_name, strategy.* (every StrategyConfig field), bridge_timeout) and play the "
          "merging game over DDS.")


def agent_main(args: list[str] | None = None) -> None:
    """Entry point of ``cav_agent``: the agent of one named CAV in its own process."""
    _main(args, "cav_agent", "Run the agent of the CAV named by the vehicle_id parameter, in its own process.")
