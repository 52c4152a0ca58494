"""Run one scenario (direct mode in-process, or the ROS graph as separate processes) into metrics.json."""

from __future__ import annotations

import dataclasses
import fcntl
import importlib.metadata
import json
import math
import os
import random
import signal
import subprocess
import sys
import tempfile
import time
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

import yaml

from rampgame_bringup.direct import DirectAgents, run_direct
from rampgame_cav.strategy import StrategyConfig, strategy_factory
from rampgame_wire.config import flatten
from sumo_bridge.core import BridgeCore
from sumo_bridge.metrics import COLLECTED_FILE, TRAJECTORIES_FILE, MetricsCollector, tripinfo_summary
from rampgame_moves import MovesModel
from sumo_bridge.demand import departures, with_human_driver
from sumo_bridge.frame import build_frame
from sumo_bridge.scenario import ScenarioConfig
from sumo_bridge.simulation import sumo_version

MODES = ("ros", "direct")
GRAPHS = ("processes", "composed")  # ros mode: one process per node (ros2 run), or all nodes in one process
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


def software_versions() -> dict[str, str]:
    """Versions that results depend on."""
    names = ("ros-jazzy-rclpy", "libsumo", "numpy", "rosbags")
    versions = {n: importlib.metadata.version(n) for n in names}
    versions["eclipse-sumo"] = sumo_version()
    versions["python"] = sys.version.split()[0]
    return versions


def assemble_metrics(config: RunConfig, collected: dict, bridge_summary: dict, tripinfo: Path, origin_of,
                     wall_time: float) -> dict:
    """The metrics.json document of a run."""
    trips = tripinfo_summary(tripinfo, origin_of)
    scenario, demand = config.scenario, config.scenario.demand
    out: dict = {}
    for name in ("ramp", "mainline"):
        c, t = collected[name], trips[name]
        out[name] = {**c, "fuel_g_per_mile_hbefa": t.hbefa_fuel_g_per_mile, "travel_time_s": t.travel_time_s,
                     "depart_delay_s": t.depart_delay_s, "tripinfo_avg_speed_mps": t.avg_speed_mps}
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
    })
    return out


def write_json(path: Path, document: dict) -> None:
    """Write JSON atomically (NaN/inf as null), so a crash never leaves a half-written file."""
    def clean(value):
        if isinstance(value, float) and not math.isfinite(value):
            return None
        if isinstance(value, dict):
            return {k: clean(v) for k, v in value.items()}
        if isinstance(value, (list, tuple)):
            return [clean(v) for v in value]
        return value
    tmp = path.with_suffix(".tmp")
    tmp.write_text(json.dumps(clean(document), indent=2, sort_keys=True) + "\n")
    tmp.replace(path)


def run_direct_mode(config: RunConfig) -> dict:
    """Bridge core and agents in this process."""
    scenario = config.scenario
    config.out.mkdir(parents=True, exist_ok=True)
    start = time.monotonic()
    core = BridgeCore(scenario, config.out / "sumo")
    collector = MetricsCollector(scenario.bridge.step_length, core.frame.merge_zone_length)
    try:
        run_direct(core, DirectAgents(core, config.strategy_name, config.strategy), collector.observe_data)
    finally:
        core.close()
    summary = {"steps": core.current.step, "sim_time_s": core.current.time, "truncated": core.truncated,
               **vars(core.counters)}
    collected = collector.result(MovesModel.load())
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
        "agent_hosts": config.fleets if config.scenario.demand.penetration > 0 else 0,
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


def start_graph(config: RunConfig, launch_script: Path, log) -> subprocess.Popen:
    """Start the graph through scripts/launch.sh in a session of its own; its output goes to ``log``.

    Its DDS domain is ``config.domain_id`` (see :func:`reserved_domain`), else the caller's; named in the log."""
    config.out.mkdir(parents=True, exist_ok=True)
    params = ros_parameter_file(config, config.out / "graph_params.yaml")
    command = [str(launch_script), "--params", str(params), "--out", str(config.out), "--graph", config.graph,
               "--fleets", str(config.fleets)]
    if config.bag:
        command += ["--bag", str(config.bag)]
    command += ["--markers"] * config.markers + ["--dashboard"] * config.dashboard
    env = dict(os.environ)
    if config.domain_id is not None:
        env["ROS_DOMAIN_ID"] = str(config.domain_id)
    log.write(f"[rampgame] graph on ROS_DOMAIN_ID={env.get('ROS_DOMAIN_ID', 0)}\n")
    log.flush()
    # with the dashboard, the graph's standard error (the dashboard's line) stays on the terminal
    return subprocess.Popen(command, stdout=log, stderr=None if config.dashboard else subprocess.STDOUT, env=env,
                            start_new_session=True)


def stop_graph(process: subprocess.Popen) -> None:
    """Interrupt the graph (launch.sh stops every process of it) and wait for it."""
    os.killpg(process.pid, signal.SIGINT)
    process.wait(timeout=30)


def run_ros_mode(config: RunConfig, launch_script: Path) -> dict:
    """The graph as separate processes through scripts/launch.sh, then metrics from its outputs."""
    start = time.monotonic()
    config.out.mkdir(parents=True, exist_ok=True)
    with reserved_domain(config) as domain, open(config.out / "graph.log", "w") as log:
        process = start_graph(dataclasses.replace(config, domain_id=domain), launch_script, log)
        try:
            code = process.wait()
        except KeyboardInterrupt:
            stop_graph(process)
            raise
    return ros_metrics(config, code, time.monotonic() - start)


def ros_metrics(config: RunConfig, code: int, wall: float) -> dict:
    """metrics.json of a finished graph run from the bridge's summary and metrics."""
    if code != 0:
        raise RuntimeError(f"the ROS graph exited with {code}; see {config.out / 'graph.log'}")
    scenario = config.scenario
    bridge_out = config.out / "sumo"
    summary = json.loads((bridge_out / "bridge_summary.json").read_text())
    collected = json.loads((bridge_out / COLLECTED_FILE).read_text())
    (bridge_out / TRAJECTORIES_FILE).replace(config.out / TRAJECTORIES_FILE)
    origin = {d.vehicle_id: d.origin for d in _departures(scenario)}
    metrics = assemble_metrics(config, collected, summary, config.out / "sumo" / "tripinfo.xml",
                               lambda v: origin.get(v, 0), wall)
    write_json(config.out / "metrics.json", metrics)
    return metrics


def _departures(scenario: ScenarioConfig):
    return departures(scenario.demand, scenario.network.geometry.mainline_lanes)
