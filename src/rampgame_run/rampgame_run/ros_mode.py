"""The ROS mode of a run: the graph of :mod:`rampgame_run.graph` started on a DDS domain of its own, its progress
shown, and the metrics from the files its bridge leaves."""

from __future__ import annotations

import dataclasses
import fcntl
import json
import os
import random
import sys
import tempfile
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path

import yaml

from rampgame_run.graph import PARAMS_FILE, SPEC_FILE, RunningGraph, fleet_names, graph_of, observer_names, start
from rampgame_run.metrics_document import assemble_metrics
from rampgame_run.provenance import code_revision
from rampgame_run.results import write_json
from rampgame_run.run_config import RunConfig
from rampgame_wire.config import flatten
from sumo_bridge.metrics import COLLECTED_FILE, TRAJECTORIES_FILE, VEHICLES_FILE
from sumo_bridge.view_record import VIEW_FILE
from sumo_bridge.progress import PROGRESS_EVERY_S, PROGRESS_FILE, Progress

AUTO_DOMAINS = (1, 100)  # [from, to): a run without ROS_DOMAIN_ID gets a random domain of these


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
    code_revision()  # the code as the run starts (cached): what metrics.json records, whatever changes later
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
    for name in (TRAJECTORIES_FILE, VIEW_FILE):
        (bridge_out / name).replace(config.out / name)
    ramp = set(json.loads((bridge_out / VEHICLES_FILE).read_text())["ramp"])
    metrics = assemble_metrics(config, collected, summary, config.out / "sumo" / "tripinfo.xml",
                               lambda v: 1 if v in ramp else 0, wall)
    write_json(config.out / "metrics.json", metrics)
    return metrics
