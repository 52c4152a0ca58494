"""Faults, each with an assertion about the outcome: a killed fleet, a stalled agent, a dead bridge.

The process tests start the installed executables (as rampgame run --mode ros does) on the DDS
domain of the test's own context, and watch the run through /run_status from the test.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import time
from collections import Counter
from pathlib import Path

import pytest
import yaml
from rampgame_msgs.msg import RunStatus, StepInfo
from rclpy.experimental import EventsExecutor
from rclpy.node import Node
from rclpy.parameter import Parameter

from rampgame_experiments.analysis import metrics_from_bag
from rampgame_run.ros_mode import ros_parameter_file
from rampgame_run.run_config import RunConfig
from rampgame_cav.fleet_node import CavFleetNode
from ros_helpers import bridge_parameters, installed_executable as executable, run_until_done, spin_until
from sumo_bridge.bridge_node import SumoBridgeNode
from rampgame_wire.protocol import STEP_QOS, TOPIC_RUN_STATUS, TOPIC_STEP
from sumo_bridge.scenario import ScenarioConfig


class Watcher(Node):
    """Keeps /run_status and the active CAVs of every /step."""

    def __init__(self, context) -> None:
        super().__init__("fault_watcher", context=context)
        self.status: list[RunStatus] = []
        self.active: dict[int, tuple[str, ...]] = {}
        self.create_subscription(RunStatus, TOPIC_RUN_STATUS, self.status.append, STEP_QOS)
        self.create_subscription(StepInfo, TOPIC_STEP, lambda m: self.active.__setitem__(m.step, tuple(m.active_cavs)),
                                 STEP_QOS)

    def seen(self, predicate) -> bool:
        """Whether some RunStatus so far satisfies ``predicate``."""
        return any(predicate(s) for s in self.status)


@pytest.fixture
def watch(ros_context):
    executor = EventsExecutor(context=ros_context)
    watcher = Watcher(ros_context)
    executor.add_node(watcher)
    yield executor, watcher, {**os.environ, "ROS_DOMAIN_ID": str(ros_context.get_domain_id())}
    watcher.destroy_node()


def _start(command: list[str], env: dict, log: Path) -> subprocess.Popen:
    with open(log, "w") as out:
        return subprocess.Popen(command, stdout=out, stderr=subprocess.STDOUT, env=env, start_new_session=True)


def _stop(*processes: subprocess.Popen) -> None:
    """Interrupt what still runs (rampgame run forwards it to its graph), kill it if it lingers."""
    for process in processes:
        if process.poll() is None:
            os.killpg(process.pid, signal.SIGINT)
            try:
                process.wait(timeout=30)
            except subprocess.TimeoutExpired:
                os.killpg(process.pid, signal.SIGKILL)
                process.wait(timeout=10)


def _fleet_pid(params: Path) -> int:
    """The pid of the cav_fleet process the graph started with ``params``."""
    found = subprocess.run(["pgrep", "-f", f"cav_fleet --ros-args --params-file {params}"], capture_output=True,
                           text=True, check=False).stdout.split()
    assert len(found) == 1, f"expected one fleet process, found {found}"
    return int(found[0])


@pytest.mark.slow
def test_killed_fleet_falls_back_run_completes_and_a_restarted_fleet_takes_over(watch, tmp_path):
    executor, watcher, env = watch
    config = tmp_path / "scenario.yaml"
    config.write_text(yaml.safe_dump({"bridge": {"command_timeout": 2.0}}))
    out, bag = tmp_path / "run", tmp_path / "bag"
    run = _start(["python", "-m", "rampgame_bringup.cli", "run", "--demand", "3400", "--penetration", "0.7",
                  "--seed", "3", "--duration", "300", "--mode", "ros", "--config", str(config), "--bag", str(bag),
                  "--out", str(out)], env, tmp_path / "run.log")  # long enough for a fleet to restart on a busy machine
    restarted = None
    try:
        assert spin_until(executor, lambda: watcher.seen(lambda s: s.step >= 1500 and s.cavs_controlled > 0),
                          timeout_sec=300), (tmp_path / "run.log").read_text()
        os.kill(_fleet_pid(out / "graph_params.yaml"), signal.SIGKILL)
        killed_at = watcher.status[-1].step
        # within the 2 s timeout the bridge hands every CAV to SUMO and stops waiting for them
        assert spin_until(executor, lambda: watcher.seen(lambda s: s.step > killed_at and s.cavs_controlled == 0
                                                         and s.orphaned_cavs > 0), timeout_sec=30)
        restarted = _start([executable("rampgame_cav", "cav_fleet"), "--ros-args", "--params-file",
                            str(out / "graph_params.yaml"), "-r", "__node:=cav_fleet_restarted"], env,
                           tmp_path / "restarted_fleet.log")
        orphaned_at = next(s.step for s in watcher.status if s.step > killed_at and s.orphaned_cavs > 0)
        assert spin_until(executor, lambda: watcher.seen(lambda s: s.step > orphaned_at and s.orphaned_cavs == 0
                                                         and s.cavs_controlled > 0), timeout_sec=60), \
            (tmp_path / "restarted_fleet.log").read_text()
        assert run.wait(timeout=600) == 0, (tmp_path / "run.log").read_text()
        assert restarted.wait(timeout=60) == 0  # the restarted fleet ends with the run
    finally:
        _stop(run, *([restarted] if restarted else []))
    metrics = json.loads((out / "metrics.json").read_text())
    assert metrics["fallback_steps"] > 0 and metrics["collisions"] == 0
    assert metrics["vehicles_arrived"] == metrics["vehicles_inserted"]
    # the bag is whole and readable: the metrics it gives are the bridge's
    assert metrics_from_bag(bag) == json.loads((out / "sumo" / "collected_metrics.json").read_text())


@pytest.mark.slow
def test_a_dead_fleet_costs_one_timeout_in_all(watch, tmp_path):
    # the production timeout (10 s): CAVs entering after the kill are not waited for, one by one; counted in the
    # bridge's log (one timeout, one host marked gone), not in wall time, which a loaded machine stretches
    executor, watcher, env = watch
    out = tmp_path / "killed"
    run = _start(["python", "-m", "rampgame_bringup.cli", "run", "--demand", "3400", "--penetration", "0.7",
                  "--seed", "3", "--duration", "120", "--mode", "ros", "--out", str(out)], env, tmp_path / "run.log")
    try:
        assert spin_until(executor, lambda: watcher.seen(lambda s: s.step >= 1500 and s.cavs_controlled > 0),
                          timeout_sec=300), (tmp_path / "run.log").read_text()
        os.kill(_fleet_pid(out / "graph_params.yaml"), signal.SIGKILL)
        assert run.wait(timeout=900) == 0, (tmp_path / "run.log").read_text()
    finally:
        _stop(run)
    log = (out / "sumo_bridge.log").read_text()
    assert log.count("marked gone") == 1 and log.count("no command for") == 1
    metrics = json.loads((out / "metrics.json").read_text())
    assert metrics["collisions"] == 0 and metrics["vehicles_arrived"] == metrics["vehicles_inserted"]


def test_stalled_agent_only_its_vehicle_falls_back(ros_context, tmp_path):
    scenario = ScenarioConfig().replace("demand", flow_veh_per_h=3600.0, duration=30.0, penetration=1.0,
                                        seed=2).replace("bridge", end_time=30.0, command_timeout=5.0)
    # a generous timeout: the stalled agent costs one wait in all, a loaded machine no step of the healthy fleet
    bridge = SumoBridgeNode(context=ros_context, parameter_overrides=bridge_parameters(
        scenario, tmp_path / "bridge", agent_host_names=["cav_fleet", "cav_agent"]))
    stalled_id = next(d.vehicle_id for d in bridge.core.departures if d.is_cav)
    fleet = CavFleetNode(context=ros_context,
                         parameter_overrides=[Parameter("excluded_vehicles", value=stalled_id)])
    # the stalled agent: a host for that one CAV that is discovered but never spun
    stalled = CavFleetNode(name="cav_agent", context=ros_context,
                           parameter_overrides=[Parameter("vehicle_id", value=stalled_id)])
    watcher = Watcher(ros_context)
    try:
        run_until_done(ros_context, bridge, fleet, watcher, timeout_sec=300)
    finally:
        stalled.destroy_node()
    last = bridge.core.current.step  # published, never commanded: the run ended there
    steps_active = Counter(v for k, cavs in watcher.active.items() if k < last for v in cavs)
    assert steps_active[stalled_id] > 100
    c = bridge.core.counters
    assert c.fallback_steps == steps_active[stalled_id]
    assert c.controlled_steps == sum(steps_active.values()) - steps_active[stalled_id]
    assert c.collisions == 0


def _graph_params(tmp_path: Path) -> Path:
    return ros_parameter_file(RunConfig.cell(3400.0, 1.0, 1, tmp_path, duration=300.0), tmp_path / "graph_params.yaml")


def test_fleet_exits_with_a_clear_message_when_the_bridge_dies(watch, tmp_path):
    executor, watcher, env = watch
    params = _graph_params(tmp_path)
    fleet = _start([executable("rampgame_cav", "cav_fleet"), "--ros-args", "--params-file", str(params),
                    "-p", "bridge_timeout:=3.0"], env, tmp_path / "fleet.log")
    bridge = _start([executable("sumo_bridge", "sumo_bridge"), "--ros-args", "--params-file", str(params)], env,
                    tmp_path / "bridge.log")
    try:
        assert spin_until(executor, lambda: watcher.seen(lambda s: s.step >= 200 and s.cavs_controlled > 0),
                          timeout_sec=120), (tmp_path / "bridge.log").read_text()
        os.killpg(bridge.pid, signal.SIGKILL)
        killed = time.monotonic()
        assert fleet.wait(timeout=30) == 1
        assert time.monotonic() - killed >= 3.0  # it waited for its bridge_timeout, not less
    finally:
        _stop(fleet, bridge)
    log = (tmp_path / "fleet.log").read_text()
    assert "no step from the bridge for 3 s" in log and "the bridge is gone" in log
    assert "Traceback" not in log


def test_fleet_without_a_bridge_gives_up_with_a_clear_message(watch, tmp_path):
    _, _, env = watch
    log = tmp_path / "fleet.log"
    fleet = _start([executable("rampgame_cav", "cav_fleet"), "--ros-args", "--params-file",
                    str(_graph_params(tmp_path)), "-p", "bridge_timeout:=2.0"], env, log)
    try:
        returncode = fleet.wait(timeout=60)
    except subprocess.TimeoutExpired:
        returncode = None
    finally:
        _stop(fleet)
    output = log.read_text()
    assert returncode == 1, output  # None: still waiting after 60 s; the log says for what
    assert "no step from the bridge within 2 s of start: is it running?" in output
    assert "Traceback" not in output


def test_a_killed_run_stops_its_whole_graph(watch, tmp_path):
    executor, watcher, env = watch
    out = tmp_path / "run"
    run = _start(["python", "-m", "rampgame_bringup.cli", "run", "--demand", "3400", "--penetration", "0.7",
                  "--duration", "600", "--mode", "ros", "--out", str(out)], env, tmp_path / "run.log")
    try:
        assert spin_until(executor, lambda: watcher.seen(lambda s: s.step >= 100), timeout_sec=120)
        run.terminate()  # SIGTERM, as a closed terminal or a job scheduler would send
        assert run.wait(timeout=60) != 0
    finally:
        _stop(run)
    left = subprocess.run(["pgrep", "-f", str(out / "graph_params.yaml")], capture_output=True,
                          text=True, check=False).stdout.split()
    assert not left, f"graph processes left running: {left}"
    assert not (out / "metrics.json").exists()


def test_concurrent_runs_on_one_machine_do_not_mix(tmp_path):
    # neither run is given a domain: each must pick its own, or each recorder sees both bridges
    env = {k: v for k, v in os.environ.items() if k != "ROS_DOMAIN_ID"}
    runs = {name: _start(["python", "-m", "rampgame_bringup.cli", "run", "--demand", "3400", "--penetration", "0.7",
                          "--seed", "2", "--duration", "20", "--mode", "ros", "--out", str(tmp_path / name)], env,
                         tmp_path / f"{name}.log") for name in ("a", "b")}
    try:
        for name, run in runs.items():
            assert run.wait(timeout=600) == 0, (tmp_path / f"{name}.log").read_text()
    finally:
        _stop(*runs.values())
    metrics = {name: json.loads((tmp_path / name / "metrics.json").read_text()) for name in runs}
    for document in metrics.values():
        document.pop("wall_time_s")
    assert metrics["a"] == metrics["b"] and metrics["a"]["fallback_steps"] == 0
    domains = {(tmp_path / name / "graph.log").read_text().splitlines()[0] for name in runs}
    assert len(domains) == 2, domains
