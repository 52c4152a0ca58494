"""Run one scenario (direct mode in-process, or the ROS graph as separate processes) into metrics.json."""

from __future__ import annotations

import dataclasses
import fcntl
import json
import os
import random
import signal
import sys
import tempfile
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import TypeVar

import yaml

from rampgame_run.direct import DirectAgents, run_direct
from rampgame_run.graph import PARAMS_FILE, SPEC_FILE, RunningGraph, fleet_names, graph_of, observer_names, start
from rampgame_run.provenance import code_revision, software_versions
from rampgame_run.results import write_json
from rampgame_cav.strategy import StrategyConfig, strategy_factory
from rampgame_wire.config import flatten
from rampgame_wire.records import StepData
from sumo_bridge.metrics import (COLLECTED_FILE, TRAJECTORIES_FILE, VEHICLES_FILE, MetricsCollector,
                                 speed_with_entry_wait, tripinfo_summary)
from rampgame_fuel import FuelModel
from sumo_bridge.demand import check_servable, departures, with_human_driver
from sumo_bridge.frame import build_frame
from sumo_bridge.progress import PROGRESS_EVERY_S, PROGRESS_FILE, Progress
from sumo_bridge.scenario import ScenarioConfig

MODES = ("ros", "direct")
PROGRESS_CHECK_STEPS = 50  # direct mode looks at the clock every this many steps
GRAPHS = ("processes", "composed")  # ros mode: one process per node (ros2 run), or all nodes in one process
T = TypeVar("T")
AUTO_DOMAINS = (1, 100)  # [from, to): a run without ROS_DOMAIN_ID gets a random domain of these


@dataclass(frozen=True)
class RunConfig:
    """One run of the experiment as values: its scenario, its strategy and how to run them.

    Built once from the command line (files loaded, options applied) and passed as is from the
    CLI to the runner, the sweep (one per cell, :meth:`for_cell`) and ``drive``; the ROS graph
    gets it as its parameter file (:func:`ros_parameter_file`)."""

    scenario: ScenarioConfig
    out: Path
    strategy: StrategyConfig = dataclasses.field(default_factory=StrategyConfig)
    strategy_name: str = "game_theory"
    mode: str = "ros"
    graph: str = "processes"
    fleets: int = 1
    bag: Path | None = None
    domain_id: int | None = None
    markers: bool = False       # ros mode: publish /game_markers (and record them in the bag)
    dashboard: bool = False     # ros mode: the live dashboard line on the terminal

    @classmethod
    def cell(cls, demand: float, penetration: float, seed: int, out: Path, duration: float = 1800.0,
             scenario: ScenarioConfig | None = None, **options) -> "RunConfig":
        """A run of one cell of the grid: ``scenario`` (default: the calibrated one) with this demand, CAV
        share, seed and demand window."""
        return cls(_with_cell(scenario or ScenarioConfig(), demand, penetration, seed, duration), out, **options)

    def for_cell(self, demand: float, penetration: float, seed: int, out: Path) -> "RunConfig":
        """The same run at another cell of the grid, into ``out``."""
        scenario = _with_cell(self.scenario, demand, penetration, seed, self.scenario.demand.duration)
        return dataclasses.replace(self, scenario=scenario, out=out)

    def validate(self) -> None:
        """Check every input before anything is written; ``ValueError`` names the offending one."""
        source = self.scenario.network
        lanes = build_frame(Path(source.net_file), source.routes()).mainline_lanes if source.net_file \
            else source.geometry.mainline_lanes
        check_servable(self.scenario.demand, self.scenario.vehicles, lanes)
        with_human_driver(departures(self.scenario.demand, lanes), self.scenario.bridge.human_vehicle)
        strategy_factory(self.strategy_name)
        self._check_strategy_within_the_vehicle()
        if self.mode not in MODES:
            raise ValueError(f"mode must be one of {MODES}, got {self.mode!r}")
        if (self.markers or self.dashboard) and self.mode != "ros":
            raise ValueError("--markers and --dashboard show the DDS graph: they need --mode ros")
        if self.graph not in GRAPHS:
            raise ValueError(f"graph must be one of {GRAPHS}, got {self.graph!r}")
        if self.graph != "processes" and self.mode != "ros":
            raise ValueError("--graph composed arranges the DDS graph: it needs --mode ros")
        if self.fleets < 1:
            raise ValueError(f"fleets must be >= 1, got {self.fleets}")
        if self.bag is not None:
            if self.mode != "ros":
                raise ValueError("--bag records the DDS graph: it needs --mode ros")
            if self.bag.exists():
                raise ValueError(f"--bag {self.bag} exists already: a bag is never overwritten")
            if not self.bag.parent.is_dir() or not os.access(self.bag.parent, os.W_OK):
                raise ValueError(f"--bag {self.bag}: its folder {self.bag.parent} is missing or not writable")

    def _check_strategy_within_the_vehicle(self) -> None:
        """The strategy's limits are the CAV's own: beyond the scenario's vehicle, the bridge would clamp its
        commands (and count them) instead of the strategy planning with what the vehicle can do."""
        s, v = self.strategy, self.scenario.vehicles
        for name, value, limit, vehicle_name in (("accel_max", s.accel_max, v.accel, "vehicles.accel"),
                                                 ("accel_min", -s.accel_min, v.decel, "vehicles.decel"),
                                                 ("desired_speed", s.desired_speed, v.max_speed, "vehicles.max_speed")):
            if value > limit:
                raise ValueError(f"strategy.{name} ({getattr(s, name)}) is beyond the vehicle's {vehicle_name} "
                                 f"({limit}): the bridge would clamp every such command")


def _with_cell(scenario: ScenarioConfig, demand: float, penetration: float, seed: int,
               duration: float) -> ScenarioConfig:
    return scenario.replace("demand", flow_veh_per_h=float(demand), penetration=float(penetration), seed=int(seed),
                            duration=float(duration))


def assemble_metrics(config: RunConfig, collected: dict, bridge_summary: dict, tripinfo: Path, origin_of,
                     wall_time: float) -> dict:
    """The metrics.json document of a run."""
    trips = tripinfo_summary(tripinfo, origin_of)
    scenario, demand = config.scenario, config.scenario.demand
    out: dict = {}
    for name in ("ramp", "mainline"):
        c, t = collected[name], trips[name]
        out[name] = {**c, "fuel_g_per_mile_hbefa": t.hbefa_fuel_g_per_mile, "travel_time_s": t.travel_time_s,
                     "depart_delay_s": t.depart_delay_s, "tripinfo_avg_speed_mps": t.avg_speed_mps,
                     "avg_speed_with_entry_wait_mps": speed_with_entry_wait(c["vmt_miles"], c["vht_hours"],
                                                                            t.depart_delay_total_s)}
    out["merge"] = collected["merge"]
    out["safety"] = collected["safety"]
    out.update({
        "collisions": bridge_summary["collisions"],
        "cav_collisions": bridge_summary["cav_collisions"],
        "teleports": bridge_summary["teleports"],
        "cav_teleports": bridge_summary["cav_teleports"],
        "emergency_brakes": bridge_summary["emergency_brakes"],
        "cav_emergency_brakes": bridge_summary["cav_emergency_brakes"],
        "vehicles_inserted": bridge_summary["inserted"],
        "vehicles_arrived": bridge_summary["arrived"],
        "fallback_steps": bridge_summary["fallback_steps"],
        "rejected_commands": bridge_summary["rejected_commands"],
        "clamped_commands": bridge_summary["clamped_commands"],
        "human_vehicle": scenario.bridge.human_vehicle,
        "human_steps": bridge_summary["human_steps"],
        "humans_yield_to_cavs": scenario.bridge.humans_yield_to_cavs,
        "signalled_steps": bridge_summary["signalled_steps"],
        "uncommanded_lane_changes": bridge_summary["uncommanded_lane_changes"],
        "speed_mismatches": bridge_summary["speed_mismatches"],
        "truncated": bridge_summary["truncated"],
        "sim_time_s": bridge_summary["sim_time_s"],
        "wall_time_s": wall_time,
        "mode": config.mode,
        "seed": demand.seed,
        "demand_veh_per_h": demand.flow_veh_per_h,
        "penetration": demand.penetration,
        "strategy": config.strategy_name,
        "scenario": scenario.as_dict(),
        "strategy_parameters": config.strategy.as_dict(),
        "software": software_versions(),
        "code": code_revision(),
    })
    return out


def run_direct_mode(config: RunConfig) -> dict:
    """The scenario run (SUMO, radar, V2V) and the agents in this process."""
    scenario = config.scenario
    config.out.mkdir(parents=True, exist_ok=True)
    start = time.monotonic()
    from sumo_bridge.scenario_run import ScenarioRun

    core = ScenarioRun(scenario, config.out / "sumo")
    collector = MetricsCollector(scenario.bridge.step_length, core.frame.merge_zone_length)
    last = [time.monotonic()]

    def observe(data: StepData) -> None:
        collector.observe_data(data)
        if data.step % PROGRESS_CHECK_STEPS == 0 and time.monotonic() - last[0] >= PROGRESS_EVERY_S:
            last[0] = time.monotonic()
            print(f"[rampgame] {core.progress().line(last[0] - start)}", file=sys.stderr, flush=True)

    try:
        run_direct(core, DirectAgents(core, config.strategy_name, config.strategy), observe)
    finally:
        core.close()
    summary = {"steps": core.current.step, "sim_time_s": core.current.time, "truncated": core.truncated,
               **vars(core.counters)}
    collected = collector.result(FuelModel.load())
    collector.write_trajectories(config.out / TRAJECTORIES_FILE)
    metrics = assemble_metrics(config, collected, summary, core.tripinfo_file,
                               lambda v: 1 if core.is_ramp_vehicle(v) else 0, time.monotonic() - start)
    write_json(config.out / "metrics.json", metrics)
    return metrics


def ros_parameter_file(config: RunConfig, path: Path) -> Path:
    """The ROS 2 parameter file of the graph: scenario.* for the bridge, strategy.* and the strategy's name
    for the fleets."""
    doc = {"/**": {"ros__parameters": {
        **{f"scenario.{k}": v for k, v in flatten(config.scenario).items()},
        **{f"strategy.{k}": v for k, v in flatten(config.strategy).items()},
        "output_dir": str(config.out / "sumo"),
        "agent_host_names": fleet_names(config.fleets),
        "observer_names": observer_names(config) or [""],
        "strategy_name": config.strategy_name,
        "partition_count": config.fleets,
    }}}
    path.write_text(yaml.safe_dump(doc, sort_keys=True))
    return path


@contextmanager
def reserved_domain(config: RunConfig) -> Iterator[int]:
    """The run's DDS domain, held while the context lasts: ``config.domain_id``, else ROS_DOMAIN_ID, else one
    of AUTO_DOMAINS that no other run on this machine holds (a lock file each). Two runs on one domain
    would mix their topics."""
    if config.domain_id is not None:
        yield config.domain_id
        return
    if os.environ.get("ROS_DOMAIN_ID"):
        yield int(os.environ["ROS_DOMAIN_ID"])
        return
    candidates = random.SystemRandom().sample(range(*AUTO_DOMAINS), AUTO_DOMAINS[1] - AUTO_DOMAINS[0])
    for domain in candidates:
        lock = open(Path(tempfile.gettempdir()) / f"rampgame-domain-{domain}.lock", "w")
        try:
            fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            lock.close()
            continue
        with lock:
            yield domain
        return
    raise RuntimeError(f"every automatic DDS domain {AUTO_DOMAINS} is held by another run: set ROS_DOMAIN_ID")


def run_ros_mode(config: RunConfig) -> dict:
    """The graph (:mod:`rampgame_run.graph`: one process per node, or composed), then metrics from its outputs."""
    start = time.monotonic()
    config.out.mkdir(parents=True, exist_ok=True)
    with reserved_domain(config) as domain, open(config.out / "graph.log", "w") as log:
        config = dataclasses.replace(config, domain_id=domain)
        shown: list[float] = []  # the simulated times already reported

        def report() -> None:
            _print_progress(config, shown)

        code = run_graph(config, log, lambda graph: graph.wait(PROGRESS_EVERY_S / 2, report))
    return ros_metrics(config, code, time.monotonic() - start)


def _print_progress(config: RunConfig, shown: list[float]) -> None:
    """The graph's progress as its bridge last wrote it, once per report (nothing before its first)."""
    try:
        report = json.loads((config.out / "sumo" / PROGRESS_FILE).read_text())
        wall = report.pop("wall_s")
        progress = Progress(**report)
    except (OSError, ValueError, TypeError, KeyError):
        return
    if progress.time not in shown:
        shown.append(progress.time)
        print(f"[rampgame] {progress.line(wall)}", file=sys.stderr, flush=True)


def run_graph(config: RunConfig, log, until: Callable[[RunningGraph], int]) -> int:
    """Write the graph's parameter file and specification, start it on the run's DDS domain (``config.domain_id``,
    else the caller's), and return ``until(graph)``; an interruption stops every node of it."""
    params = ros_parameter_file(config, config.out / PARAMS_FILE)
    spec = graph_of(config, params)
    spec.write(config.out / SPEC_FILE)
    env = dict(os.environ)
    if config.domain_id is not None:
        env["ROS_DOMAIN_ID"] = str(config.domain_id)
    log.write(f"[rampgame] graph on ROS_DOMAIN_ID={env.get('ROS_DOMAIN_ID', 0)}: "
              f"{', '.join(n.name for n in spec.nodes)}{' (composed)' if spec.composed else ''}\n")
    log.flush()
    graph = start(spec, log, env)
    try:
        return until(graph)
    except BaseException:
        graph.stop()
        raise


def ros_metrics(config: RunConfig, code: int, wall: float) -> dict:
    """metrics.json of a finished graph run from the bridge's summary and metrics."""
    if code != 0:
        raise RuntimeError(f"the ROS graph exited with {code}; see {config.out / 'graph.log'}")
    bridge_out = config.out / "sumo"
    summary = json.loads((bridge_out / "bridge_summary.json").read_text())
    collected = json.loads((bridge_out / COLLECTED_FILE).read_text())
    (bridge_out / TRAJECTORIES_FILE).replace(config.out / TRAJECTORIES_FILE)
    ramp = set(json.loads((bridge_out / VEHICLES_FILE).read_text())["ramp"])
    metrics = assemble_metrics(config, collected, summary, config.out / "sumo" / "tripinfo.xml",
                               lambda v: 1 if v in ramp else 0, wall)
    write_json(config.out / "metrics.json", metrics)
    return metrics


def execute_run(config: RunConfig) -> int:
    """Run a validated configuration and say how it went: exit code 0, or 1 with ``out/FAILED`` naming why."""
    try:
        metrics = run_ros_mode(config) if config.mode == "ros" else run_direct_mode(config)
    except (RuntimeError, ValueError, OSError) as error:
        return _run_failed(config.out, error)
    (config.out / "FAILED").unlink(missing_ok=True)  # left by an earlier attempt
    print(f"ramp {metrics['ramp']['avg_speed_mps']:.2f} m/s, mainline {metrics['mainline']['avg_speed_mps']:.2f} m/s, "
          f"collisions {metrics['collisions']}, sim {metrics['sim_time_s']:.0f} s in {metrics['wall_time_s']:.0f} s "
          f"-> {config.out / 'metrics.json'}", flush=True)
    return 0


def _run_failed(out: Path, error: Exception) -> int:
    """A run that failed after its inputs were accepted: one line naming the cause and where its logs are,
    ``out/FAILED`` holding the cause (so nobody mistakes the partial output for a result); exit code 1."""
    cause = " ".join(str(error).split()) or type(error).__name__
    try:
        out.mkdir(parents=True, exist_ok=True)
        (out / "FAILED").write_text(cause + "\n")
    except OSError:
        pass  # the cause may be the folder itself; the message below still names it
    print(f"rampgame: the run failed: {cause} (partial output and logs in {out}, marked by {out / 'FAILED'})",
          file=sys.stderr)
    return 1


def _interrupt(signum, frame) -> None:
    raise KeyboardInterrupt(f"signal {signum}")


def guarded(command: Callable[[T], int], argument: T) -> int:
    """``command(argument)``'s exit code; bad input is 2 with its message, an interruption 130."""
    # a closed terminal or a kill ends a ROS run like Ctrl-C does: the graph is stopped, not left behind
    for signum in (signal.SIGTERM, signal.SIGHUP):
        signal.signal(signum, _interrupt)
    try:
        return command(argument)
    except ValueError as error:
        print(f"rampgame: {error}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("rampgame: interrupted", file=sys.stderr)
        return 130
