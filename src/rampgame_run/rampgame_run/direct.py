"""Direct mode: the scenario run (SUMO, radar, V2V channel) and every CAV's agent in one process, no DDS.

The same ScenarioRun and AgentHost as the ROS graph, fed the same values in the same
order (radar slices, V2V deliveries sorted as the bridge lists them), so a scenario and seed
give bit-identical results in both modes (tests/test_graph.py::test_direct_mode_equals_the_dds_graph); only
the transport differs.
"""

from __future__ import annotations

import sys
import time
from collections.abc import Callable
from typing import TYPE_CHECKING

import numpy as np

from rampgame_cav.lockstep import V2VMailbox
from rampgame_cav.runtime import AgentHost, AgentStep
from rampgame_cav.strategy import Geometry, StrategyConfig
from rampgame_cav.strategy.rows import CavRows, Inbox, RadarRows
from rampgame_cav.strategy.interface import StrategyFactory
from rampgame_wire.conversions import radar_targets
from rampgame_fuel import FuelModel
from rampgame_run.metrics_document import assemble_metrics
from rampgame_run.provenance import code_revision
from rampgame_run.results import write_json
from rampgame_run.run_config import RunConfig
from rampgame_wire.records import Command, StepData
from sumo_bridge.metrics import TRAJECTORIES_FILE, MetricsCollector
from sumo_bridge.progress import PROGRESS_EVERY_S
from sumo_bridge.view_record import VIEW_FILE, ViewRecorder

if TYPE_CHECKING:
    from sumo_bridge.scenario_run import ScenarioRun

PROGRESS_CHECK_STEPS = 50  # direct mode looks at the clock every this many steps


class DirectChannel:
    """The agents' side of the lockstep in-process: a step's CAV rows, radar rows and delivered V2V from its
    StepData, and their commands and V2V declarations back, with the fleets' V2V mailbox
    (:class:`~rampgame_cav.lockstep.V2VMailbox`)."""

    def __init__(self, core: ScenarioRun) -> None:
        frame = core.frame
        self.geometry = Geometry(frame.merge_zone_length, frame.mainline_lanes, core.scenario.bridge.step_length,
                                 frame.mainline_entry_s)
        self.mailbox = V2VMailbox()

    def inputs(self, data: StepData) -> tuple[CavRows, RadarRows, Inbox]:
        """The active CAVs' own states, their radar returns and the V2V delivered to each at ``data.step``."""
        inbox = self.mailbox.collect([(d.recipient, d.sender, d.kind, d.sent_step) for d in data.deliveries])
        self.mailbox.forget_before(data.step)  # the messages the channel dropped are never delivered
        index = data.index
        rows = np.array([index[v] for v in data.active_cavs], dtype=np.int64)
        cavs = CavRows(data.active_cavs, data.origin[rows], data.lane[rows], data.s[rows], data.speed[rows],
                       data.acceleration[rows], data.length[rows])
        r = data.radar
        track_id, lane, length = radar_targets(data)
        radar = RadarRows(r.first, r.count, track_id, lane, r.distance, r.range_rate, length)
        return cavs, radar, {k: tuple(v) for k, v in inbox.items()}

    def outputs(self, step: int, agents: list[AgentStep]) -> tuple[list[Command], list[tuple[str, str, int]]]:
        """The commands of ``agents`` for ``step`` and the V2V they declare (posted to the mailbox)."""
        commands, declared = [], []
        for agent in agents:
            commands.append(agent.command(step))
            for m in agent.sent:
                self.mailbox.put((m.recipient, m.sender, int(m.kind), step), m)
                declared.append((m.sender, m.recipient, int(m.kind)))
        return commands, declared


class DirectAgents:
    """Every CAV's agent, driven from StepData in-process (``batched``: see :class:`AgentHost`)."""

    def __init__(self, core: ScenarioRun, strategy: str | StrategyFactory = "game_theory",
                 strategy_config: StrategyConfig | None = None, batched: bool = True) -> None:
        self.core = core
        self.channel = DirectChannel(core)
        self.geometry = self.channel.geometry
        self.host = AgentHost(strategy, strategy_config or StrategyConfig(), self.geometry, batched)

    def step(self, data: StepData) -> tuple[list[Command], list[tuple[str, str, int]]]:
        """Every active CAV's command for ``data.step`` and the V2V they declare."""
        for vehicle_id in data.left:
            self.host.forget(vehicle_id)
        if not data.active_cavs:  # no CAV to decide, none to deliver to: the mailbox only forgets the past
            self.channel.mailbox.forget_before(data.step)
            return [], []
        cavs, radar, inbox = self.channel.inputs(data)
        return self.channel.outputs(data.step, self.host.step(data.step, cavs, radar, inbox))


def run_direct(core: ScenarioRun, agents: DirectAgents, observe: Callable[[StepData], None] | None = None,
               view: ViewRecorder | None = None) -> None:
    """Run the scenario to its end; ``observe`` sees every step's data (metrics, recording), ``view`` every
    step's data with the commands applied at it."""
    while not core.finished:
        data = core.current
        if observe is not None:
            observe(data)
        commands, declared = agents.step(data)
        outcome = core.advance(commands, declared)
        if view is not None:
            view.observe(data, outcome.applied)
    if observe is not None:
        observe(core.current)


def run_direct_mode(config: RunConfig) -> dict:
    """The scenario run (SUMO, radar, V2V) and the agents in this process."""
    scenario = config.scenario
    config.out.mkdir(parents=True, exist_ok=True)
    start = time.monotonic()
    code_revision()  # the code as the run starts (cached): what metrics.json records, whatever changes later
    from sumo_bridge.frame import road_of
    from sumo_bridge.scenario_run import ScenarioRun

    core = ScenarioRun(scenario, config.out / "sumo")
    collector = MetricsCollector(scenario.bridge.step_length, core.frame.merge_zone_length)
    view = ViewRecorder(scenario.bridge.step_length, road_of(core.net_file, core.frame), core.human_vehicle)
    last = [time.monotonic()]

    def observe(data: StepData) -> None:
        collector.observe_data(data)
        if data.step % PROGRESS_CHECK_STEPS == 0 and time.monotonic() - last[0] >= PROGRESS_EVERY_S:
            last[0] = time.monotonic()
            print(f"[rampgame] {core.progress().line(last[0] - start)}", file=sys.stderr, flush=True)

    try:
        run_direct(core, DirectAgents(core, config.strategy_name, config.strategy), observe, view)
    finally:
        core.close()
    summary = {"steps": core.current.step, "sim_time_s": core.current.time, "truncated": core.truncated,
               **vars(core.counters)}
    collected = collector.result(FuelModel.load())
    collector.write_trajectories(config.out / TRAJECTORIES_FILE)
    view.write(config.out / VIEW_FILE)
    metrics = assemble_metrics(config, collected, summary, core.tripinfo_file,
                               lambda v: 1 if core.is_ramp_vehicle(v) else 0, time.monotonic() - start)
    write_json(config.out / "metrics.json", metrics)
    return metrics
