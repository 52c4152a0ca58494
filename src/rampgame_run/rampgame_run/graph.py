"""The ROS graph of a run, specified once and started three ways.

:func:`graph_of` turns a :class:`~rampgame_run.run_config.RunConfig` into a :class:`GraphSpec`: the nodes (the
recorder with a bag, N fleets, the markers and the dashboard when asked for, the bridge last), each with its
package, executable, name and the parameters it takes over the one parameter file every node reads. That
specification is then started as one process per node (:func:`start_processes`, as ``ros2 run`` starts
them), as every node in one process on one executor (the ``composed_graph`` executable builds them from the
same specification: :mod:`rampgame_run.composed`), or, where ROS 2's launch exists (the Docker image), as
a launch description (:func:`launch_description`, ``launch/graph.launch.py``). ``rampgame run --mode ros``
writes the specification next to the parameter file (``graph.json``); ``rampgame launch DIR/graph.json``
starts it again by hand.
"""

from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import IO, Any

SPEC_FILE = "graph.json"
PARAMS_FILE = "graph_params.yaml"
OTHERS_EXIT_WAIT_S = 10.0  # the other nodes end by themselves on the bridge's final /run_status


@dataclass(frozen=True)
class NodeSpec:
    """One node of the graph: what to start and what it takes over the shared parameter file."""

    name: str
    package: str
    executable: str
    overrides: dict[str, Any] = field(default_factory=dict)

    def ros_arguments(self, params: Path) -> list[str]:
        """Its ROS arguments: the shared parameter file, its name, its own parameters."""
        args = ["--ros-args", "--params-file", str(params), "-r", f"__node:={self.name}"]
        for key, value in self.overrides.items():
            args += ["-p", f"{key}:={value}"]
        return args


@dataclass(frozen=True)
class GraphSpec:
    """The nodes of a run's graph (the bridge last: it waits for the others), its parameter file and how to run
    them (``composed``: every node in one process; ``dashboard``: a node whose line goes to the terminal)."""

    nodes: tuple[NodeSpec, ...]
    params: Path
    out: Path
    composed: bool = False

    def write(self, path: Path) -> Path:
        """The specification as JSON (``rampgame launch`` and the composed graph read it)."""
        document = {"nodes": [asdict(n) for n in self.nodes], "params": str(self.params), "out": str(self.out),
                    "composed": self.composed}
        path.write_text(json.dumps(document, indent=2) + "\n")
        return path

    @classmethod
    def read(cls, path: Path) -> "GraphSpec":
        """A specification written by :meth:`write`; ``ValueError`` if it is not one."""
        try:
            document = json.loads(Path(path).read_text())
            return cls(tuple(NodeSpec(**n) for n in document["nodes"]), Path(document["params"]),
                       Path(document["out"]), bool(document["composed"]))
        except OSError as error:
            raise ValueError(f"cannot read graph specification {path}: {error.strerror}") from error
        except (ValueError, KeyError, TypeError) as error:
            raise ValueError(f"{path} is not a graph specification (rampgame run --mode ros writes one): "
                             f"{error}") from error


def fleet_names(count: int) -> list[str]:
    """The node names of ``count`` fleets (the bridge waits for them by name): ``cav_fleet``, the executable's own
    name, for one (so that a fleet started by hand on the run's parameter file is the one expected), else
    ``cav_fleet_<partition>``."""
    return ["cav_fleet"] if count == 1 else [f"cav_fleet_{i}" for i in range(count)]


def graph_of(config, params: Path) -> GraphSpec:
    """The graph of a run (``config``: a validated RunConfig) reading the parameter file ``params``."""
    nodes = []
    if config.bag:
        nodes.append(NodeSpec("run_recorder", "rampgame_observers", "run_recorder", {"bag": str(config.bag)}))
    nodes += [NodeSpec(name, "rampgame_cav", "cav_fleet", {"partition_index": i})
              for i, name in enumerate(fleet_names(config.fleets))]
    if config.markers:
        nodes.append(NodeSpec("game_markers", "rampgame_observers", "game_markers"))
    if config.dashboard:
        nodes.append(NodeSpec("run_dashboard", "rampgame_observers", "run_dashboard"))
    nodes.append(NodeSpec("sumo_bridge", "sumo_bridge", "sumo_bridge"))
    return GraphSpec(tuple(nodes), params, config.out, config.graph == "composed")


def observer_names(config) -> list[str]:
    """The nodes whose readers the bridge waits for and whose progress paces it: the recorder, with a bag."""
    return ["run_recorder"] if config.bag else []


def executable(package: str, name: str) -> list[str]:
    """The command of an installed executable: ``ros2 run`` where the CLI exists, else the installed file."""
    if shutil.which("ros2"):
        return ["ros2", "run", package, name]
    from ament_index_python.packages import get_package_prefix

    return [str(Path(get_package_prefix(package)) / "lib" / package / name)]


class RunningGraph:
    """The processes of a started graph."""

    def __init__(self, processes: list[tuple[NodeSpec, subprocess.Popen]]) -> None:
        self.processes = processes

    def wait(self, every: float | None = None, tick: Callable[[], None] | None = None) -> int:
        """Wait for the bridge (the last node, or the one composed process), give the others a bounded moment to
        end by themselves, stop what remains; returns the bridge's exit code. ``tick`` is called every ``every`` s
        of the wait (progress)."""
        bridge = self.processes[-1][1]
        while True:
            try:
                code = bridge.wait(timeout=every)
                break
            except subprocess.TimeoutExpired:
                tick()
        deadline = time.monotonic() + OTHERS_EXIT_WAIT_S
        for _, process in self.processes[:-1]:
            try:
                process.wait(timeout=max(0.0, deadline - time.monotonic()))
            except subprocess.TimeoutExpired:
                pass
        self.stop()
        return code

    def stop(self) -> None:
        """Interrupt every node still running (as Ctrl-C would) and wait for it."""
        for _, process in self.processes:
            if process.poll() is None:
                process.send_signal(signal.SIGINT)
        for _, process in self.processes:
            try:
                process.wait(timeout=30)
            except subprocess.TimeoutExpired:
                process.kill()
                process.wait(timeout=10)


def start(spec: GraphSpec, log: IO, env: dict[str, str] | None = None) -> RunningGraph:
    """Start the graph: one process per node (each node's output in ``out/NAME.log``; a dashboard's line on the
    terminal), or the composed process (its output in ``log``)."""
    env = dict(os.environ if env is None else env)
    if spec.composed:
        spec_file = spec.write(spec.out / SPEC_FILE)
        command = [*executable("rampgame_run", "composed_graph"), "--spec", str(spec_file), "--ros-args",
                   "--params-file", str(spec.params)]
        dashboard = any(n.executable == "run_dashboard" for n in spec.nodes)
        process = subprocess.Popen(command, stdout=log, stderr=None if dashboard else subprocess.STDOUT, env=env)
        return RunningGraph([(spec.nodes[-1], process)])
    processes = []
    try:
        for node in spec.nodes:
            command = [*executable(node.package, node.executable), *node.ros_arguments(spec.params)]
            if node.executable == "run_dashboard":
                process = subprocess.Popen(command, stdout=subprocess.DEVNULL, env=env)
            else:
                with open(spec.out / f"{node.name}.log", "w") as node_log:
                    process = subprocess.Popen(command, stdout=node_log, stderr=subprocess.STDOUT, env=env)
            processes.append((node, process))
    except BaseException:
        RunningGraph(processes).stop()
        raise
    log.write("".join(f"[rampgame] {node.name}: pid {p.pid}, log {spec.out / (node.name + '.log')}\n"
                      for node, p in processes))
    log.flush()
    return RunningGraph(processes)


def launch_description(spec: GraphSpec):
    """The same graph as a ROS 2 launch description (needs ``launch`` and ``launch_ros``: the Docker image)."""
    from launch import LaunchDescription
    from launch_ros.actions import Node as LaunchNode

    if spec.composed:
        return LaunchDescription([LaunchNode(package="rampgame_run", executable="composed_graph",
                                             arguments=["--spec", str(spec.write(spec.out / SPEC_FILE))],
                                             parameters=[str(spec.params)], output="screen")])
    return LaunchDescription([LaunchNode(package=n.package, executable=n.executable, name=n.name,
                                         parameters=[str(spec.params), n.overrides], output="screen")
                              for n in spec.nodes])
