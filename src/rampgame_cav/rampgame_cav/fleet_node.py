"""CAV agents over DDS: a ``CavFleetNode`` hosts the agents of every CAV of its partition.

The fleet node does the transport in bulk (one subscription per topic, one command batch per step)
and is a thin adapter around the transport-free parts: :class:`~rampgame_cav.lockstep.StepAssembler`
says when step k's inputs are whole (the bridge's StepInfo, the states and radar, every V2V message
due to a hosted CAV), :class:`~rampgame_cav.runtime.AgentHost` decides every hosted CAV from its own
slice of them. So results do not depend on DDS timing or on how many fleets share the CAVs
(docs/architecture.md). A CAV's agent is a record of its host, not a node of its own (a node per CAV
would cost its DDS endpoints and their discovery each time one enters): ``cav_agent`` runs one named
CAV in a process, and node, of its own. Executables: ``cav_fleet`` (every CAV of a partition) and
``cav_agent``.
"""

from __future__ import annotations

import sys
import time

from rampgame_msgs.msg import (CavCommands, GameDecision, GameDecisions, GameInvitations, GameResponses,
                               RadarDetections, RunStatus, ScenarioInfo, StepInfo, VehicleStates)
from rcl_interfaces.msg import ParameterDescriptor
from rclpy.node import Node

from rampgame_cav.lockstep import WholeStep, StepAssembler, StepNotice
from rampgame_cav.runtime import AgentHost
from rampgame_cav.strategy import Geometry, StrategyConfig, V2VKind, V2VMessage, strategy_factory
from rampgame_cav.strategy.rows import CavRows, RadarRows
from rampgame_wire.conversions import (command_batch, decode, deliveries, radar_columns, state_columns, v2v_batch,
                                       v2v_messages)
from rampgame_wire.node_main import run_node
from rampgame_wire.parameters import config_mapping_from_parameters, declare_config_parameters, reject_changes_of
from rampgame_wire.partitions import partition_of
from rampgame_wire.protocol import (LATCHED_QOS, STEP_QOS, TOPIC_CAV_STATES, TOPIC_COMMANDS, TOPIC_DECISIONS,
                                    TOPIC_INVITATIONS, TOPIC_RADAR, TOPIC_RESPONSES, TOPIC_RUN_STATUS, TOPIC_SCENARIO,
                                    TOPIC_STEP, stamp)


class CavFleetNode(Node):
    """Hosts the agents of every CAV of its partition and does their DDS I/O in bulk."""

    def __init__(self, name: str = "cav_fleet", **kwargs) -> None:
        super().__init__(name, **kwargs)
        self.declare_parameter("strategy_name", "game_theory", ParameterDescriptor(
            description="the merging strategy: a built-in name, policy:FILE (a trained policy) or "
                        "package.module:Class"))
        strategy_parameters = declare_config_parameters(self, "strategy", StrategyConfig())
        self.declare_parameter("partition_index", 0)
        self.declare_parameter("partition_count", 1)
        self.declare_parameter("vehicle_id", "")
        self.declare_parameter("excluded_vehicles", "", ParameterDescriptor(
            description="comma-separated CAVs this fleet leaves to other hosts (a cav_agent process each)"))
        self.declare_parameter("bridge_timeout", 30.0)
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
        self.steps = StepAssembler(self.hosts)
        self.malformed_samples = 0
        self.done = False
        self.bridge_lost = False
        self.exit_reason = ""
        self._last_step_wall = time.monotonic()
        self._pub_commands = self.create_publisher(CavCommands, TOPIC_COMMANDS, STEP_QOS)
        self._pub_invitations = self.create_publisher(GameInvitations, TOPIC_INVITATIONS, STEP_QOS)
        self._pub_responses = self.create_publisher(GameResponses, TOPIC_RESPONSES, STEP_QOS)
        self._pub_decisions = self.create_publisher(GameDecisions, TOPIC_DECISIONS, STEP_QOS)
        self.create_subscription(ScenarioInfo, TOPIC_SCENARIO, self._on_scenario, LATCHED_QOS)
        # the per-step topics come in and go out as CDR bytes (rampgame_wire.cdr): no message object is built
        for message_type, topic, callback in (
                (StepInfo, TOPIC_STEP, self._on_step_info), (VehicleStates, TOPIC_CAV_STATES, self._on_cav_states),
                (RadarDetections, TOPIC_RADAR, self._on_radar),
                (GameInvitations, TOPIC_INVITATIONS, lambda m: self._on_v2v(m, V2VKind.INVITATION)),
                (GameResponses, TOPIC_RESPONSES, lambda m: self._on_v2v(m, V2VKind.RESPONSE))):
            self.create_subscription(message_type, topic, self._decoding(message_type, callback), STEP_QOS, raw=True)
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
    def _decoding(self, message_type: type, callback):
        """A raw subscription's callback: the bytes decoded, a malformed sample logged, counted and dropped."""
        def on_bytes(data: bytes) -> None:
            try:
                msg = decode(message_type, data)
            except ValueError as error:
                self.malformed_samples += 1
                self.get_logger().warning(f"dropped a malformed {message_type.__name__} "
                                          f"({self.malformed_samples} so far): {error}", throttle_duration_sec=1.0)
                return
            callback(msg)
        return on_bytes

    def _on_scenario(self, msg: ScenarioInfo) -> None:
        if self.geometry is None:
            self.geometry = Geometry(msg.merge_zone_length, int(msg.mainline_lanes), msg.step_length,
                                     msg.mainline_entry_s)
            self.host = AgentHost(self._strategy, self.strategy_config, self.geometry)
        self._try_compute()

    def _on_step_info(self, msg) -> None:
        self._last_step_wall = time.monotonic()
        self.steps.add_record(StepNotice(msg.step, tuple(msg.active_cavs), tuple(msg.left), tuple(deliveries(msg))))
        self._try_compute()

    def _on_cav_states(self, msg) -> None:
        self.steps.add_states(msg.step, msg)
        self._try_compute()

    def _on_radar(self, msg) -> None:
        self.steps.add_radar(msg.step, msg)
        self._try_compute()

    def _on_v2v(self, msg, kind: V2VKind) -> None:
        """Store the batch's messages to hosted CAVs; a malformed one is dropped and counted as lost."""
        mailbox = self.steps.mailbox
        before = mailbox.malformed
        messages, ragged = v2v_messages(msg, kind)
        mailbox.malformed += ragged
        for key, message in messages:
            if self.hosts(key[0]):
                mailbox.put(key, message) if message is not None else mailbox.drop(key)
        if mailbox.malformed > before:
            self.get_logger().warning(f"step {msg.step}: dropped {mailbox.malformed - before} malformed V2V "
                                      f"entries ({mailbox.malformed} so far)", throttle_duration_sec=1.0)
        self._try_compute()

    def _on_status(self, msg: RunStatus) -> None:
        if msg.finished:
            self.done = True
            self.exit_reason = f"run finished at step {msg.step}"

    def _watch_bridge(self) -> None:
        if self.steps.first_step is None and self.count_publishers(TOPIC_STEP) > 0:
            self._last_step_wall = time.monotonic()  # the bridge is up, waiting for other hosts before step 0
            if not self._bridge_seen:
                self._bridge_seen = True
                self.get_logger().info(f"{TOPIC_STEP} has a publisher: waiting for its first step")
        if self.done or time.monotonic() - self._last_step_wall <= self._bridge_timeout:
            return
        self.done = self.bridge_lost = True
        if self.steps.first_step is None:
            self.exit_reason = f"no step from the bridge within {self._bridge_timeout:.0f} s of start: is it running?"
        else:
            self.exit_reason = (f"no step from the bridge for {self._bridge_timeout:.0f} s after step "
                                f"{self.steps.next_step}: the bridge is gone")

    # -- computing a step ---------------------------------------------------------------
    def _try_compute(self) -> None:
        while not self.done and self.geometry is not None:
            ready = self.steps.next_ready()
            if ready is None:
                return
            for vehicle_id in ready.record.left:
                self._hosted.pop(vehicle_id, None)
                self.host.forget(vehicle_id)
            if ready.hosted:
                self._run_agents(ready)

    def _run_agents(self, ready: WholeStep) -> None:
        k, ours, states, radar = ready.record.step, ready.hosted, ready.states, ready.radar
        cavs = CavRows(ours, *state_columns(states, ours))
        radar_rows = RadarRows(*radar_columns(radar, ours))
        time_k = k * self.geometry.step_length
        report_games = self._pub_decisions.get_subscription_count() > 0  # observers only: built when one listens
        agents = self.host.step(k, cavs, radar_rows, {v: tuple(m) for v, m in ready.inbox.items()})
        sent: dict[V2VKind, list[V2VMessage]] = {V2VKind.INVITATION: [], V2VKind.RESPONSE: []}
        declared: list[tuple[str, str, int]] = []  # in the agents' order, as direct mode declares them
        games: list[GameDecision] = []
        for agent in agents:
            vehicle_id, d = agent.vehicle_id, agent.decision
            for m in agent.sent:
                sent[m.kind].append(m)
                declared.append((m.sender, m.recipient, int(m.kind)))
            games.extend(GameDecision(
                ego=vehicle_id, competitor=g.competitor, game_type=int(g.game_type), role=int(g.role),
                ego_cost_lead=g.ego_cost_lead, ego_cost_follow=g.ego_cost_follow,
                competitor_cost_lead=g.competitor_cost_lead, competitor_cost_follow=g.competitor_cost_follow,
                acceleration_lead=g.acceleration_lead, acceleration_follow=g.acceleration_follow)
                for g in (d.games if report_games else ()))
        # the commands first: the bridge steps on them while the V2V goes out (it is due at k + 1 at the
        # earliest, and a fleet waits for what is due before it computes a step)
        self._pub_commands.publish(command_batch(
            k, time_k, self.get_fully_qualified_name(), (self._index, 0 if self._only else self._count),
            [agent.command(k) for agent in agents], declared))
        for kind, publisher in ((V2VKind.INVITATION, self._pub_invitations), (V2VKind.RESPONSE, self._pub_responses)):
            if sent[kind]:  # a batch only when it has entries
                publisher.publish(v2v_batch(kind, k, time_k, sent[kind]))
        if games:
            decisions = GameDecisions(step=k, decisions=games)
            decisions.header.stamp = stamp(time_k)
            self._pub_decisions.publish(decisions)


def _main(argv: list[str] | None, prog: str, description: str) -> None:
    fleet = run_node(argv, prog, description, lambda: CavFleetNode(name=prog))
    reason = f"exiting: {fleet.exit_reason}; {fleet.steps.mailbox.malformed} malformed V2V entries dropped"
    if fleet.bridge_lost:
        print(f"[{prog}] error: {reason}", file=sys.stderr)
        sys.exit(1)
    if fleet.exit_reason:
        print(f"[{prog}] {reason}", file=sys.stderr)


def fleet_main(args: list[str] | None = None) -> None:
    """Entry point of ``cav_fleet``: the agents of every CAV of one partition."""
    _main(args, "cav_fleet", "Host the CAV agents of one partition (parameters partition_index, partition_count, "
          "strategy_name, strategy.* (every StrategyConfig field), bridge_timeout) and play the merging game over "
          "DDS.")


def agent_main(args: list[str] | None = None) -> None:
    """Entry point of ``cav_agent``: the agent of one named CAV in its own process."""
    _main(args, "cav_agent", "Run the agent of the CAV named by the vehicle_id parameter, in its own process.")
