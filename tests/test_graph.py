"""The closed loop: bridge and fleet nodes over DDS, against direct mode and across processes."""

from __future__ import annotations

import json
import subprocess
import xml.etree.ElementTree as ET
from collections import Counter

import numpy as np
import pytest
from rosbags.rosbag2 import Reader
from rampgame_msgs.msg import GameDecisions
from rclpy.node import Node
from rclpy.parameter import Parameter

from conftest import REPO
from rampgame_experiments.live_view import canonical, view_of_bag, view_of_run
from rampgame_observers.bag import read_messages
from rampgame_run.direct import DirectAgents, run_direct
from sumo_bridge.frame import road_of
from sumo_bridge.view_record import ViewRecorder
from sumo_bridge.metrics import MetricsCollector
from rampgame_fuel import FuelModel
from rampgame_cav.fleet_node import CavFleetNode
from learning_helpers import random_policy
from ros_helpers import bridge_parameters, run_until_done
from sumo_bridge.bridge_node import SumoBridgeNode
from sumo_bridge.scenario_run import ScenarioRun
from rampgame_wire.protocol import STEP_QOS, TOPIC_DECISIONS
from sumo_bridge.scenario import ScenarioConfig


class Watcher(Node):
    """Counts the games the fleet reports."""

    def __init__(self, context) -> None:
        super().__init__("watcher", context=context)
        self.games: Counter = Counter()
        self.roles_per_pair_step: dict = {}
        self.create_subscription(GameDecisions, TOPIC_DECISIONS, self._on_games, STEP_QOS)

    def _on_games(self, msg: GameDecisions) -> None:
        for d in msg.decisions:
            self.games[d.game_type] += 1
            if d.game_type == 1:
                self.roles_per_pair_step.setdefault((msg.step, frozenset((d.ego, d.competitor))), []).append(d.role)


def _in_process(ros_context, scenario: ScenarioConfig, out, strategy: str = "game_theory"):
    bridge = SumoBridgeNode(context=ros_context, parameter_overrides=bridge_parameters(scenario, out))
    fleet = CavFleetNode(context=ros_context, parameter_overrides=[Parameter("strategy_name", value=strategy)])
    watcher = Watcher(ros_context)
    run_until_done(ros_context, bridge, fleet, watcher, timeout_sec=600)
    return bridge, watcher


def _direct(scenario: ScenarioConfig, out, strategy: str = "game_theory"
            ) -> tuple[ScenarioRun, MetricsCollector, ViewRecorder]:
    core = ScenarioRun(scenario, out)
    collector = MetricsCollector(scenario.bridge.step_length, core.frame.merge_zone_length)
    view = ViewRecorder(scenario.bridge.step_length, road_of(core.net_file, core.frame), core.human_vehicle)
    run_direct(core, DirectAgents(core, strategy), collector.observe_data, view)
    core.close()
    return core, collector, view


def _equal_views(a: dict, b: dict) -> bool:
    return a.keys() == b.keys() and all(np.array_equal(a[k], b[k]) for k in a)


SIXTY_SECONDS = ScenarioConfig().replace("demand", flow_veh_per_h=2400.0, duration=60.0, penetration=1.0,
                                         seed=3).replace("bridge", end_time=60.0)


def test_full_cav_closed_loop_in_one_process(ros_context, tmp_path):
    bridge, watcher = _in_process(ros_context, SIXTY_SECONDS, tmp_path / "dds")
    c = bridge.core.counters
    assert c.fallback_steps == 0, "some step's command set was incomplete"
    assert c.collisions == 0 and c.teleports == 0
    assert c.controlled_steps > 10000
    assert watcher.games[1] > 100, "no cooperative games among CAVs"
    # both CAVs of a cooperative pair, at one step, hold complementary roles
    pairs = [roles for roles in watcher.roles_per_pair_step.values() if len(roles) == 2]
    assert pairs and all(sorted(r) == [1, 2] for r in pairs)
    merge = bridge.metrics.result(FuelModel.load())["merge"]
    assert merge["merged"] > 0 and merge["merged"] == merge["within_zone"]


def test_mixed_traffic_plays_non_cooperative_games(ros_context, tmp_path):
    scenario = SIXTY_SECONDS.replace("demand", penetration=0.3, flow_veh_per_h=3400.0)
    bridge, watcher = _in_process(ros_context, scenario, tmp_path / "dds")
    assert watcher.games[0] > 0, "no game against a legacy vehicle"
    assert bridge.core.counters.collisions == 0 and bridge.core.counters.fallback_steps == 0


def test_direct_mode_equals_the_dds_graph(ros_context, tmp_path):
    scenario = SIXTY_SECONDS.replace("demand", penetration=0.7, flow_veh_per_h=3400.0)
    bridge, watcher = _in_process(ros_context, scenario, tmp_path / "dds")
    core, collector, view = _direct(scenario, tmp_path / "direct")
    moves = FuelModel.load()
    assert bridge.metrics.result(moves) == collector.result(moves)
    assert vars(bridge.core.counters) == vars(core.counters)
    assert _trips(tmp_path / "dds" / "tripinfo.xml") == _trips(tmp_path / "direct" / "tripinfo.xml")
    # the live view's record too: the same vehicles, roles and games at the same kept steps
    kept = view.arrays()
    assert _equal_views(bridge.view.arrays(), kept)
    assert {0, 1, 2, 3} >= set(kept["row_role"]) >= {0, 1, 2} and set(kept["game_type"]) == {0, 1}


def test_a_trained_policy_gives_the_same_metrics_in_direct_mode_and_in_the_dds_graph(ros_context, tmp_path):
    policy = f"policy:{random_policy(tmp_path / 'policy.npz', seed=7)}"
    scenario = SIXTY_SECONDS.replace("demand", penetration=0.7, flow_veh_per_h=3400.0)
    bridge, _ = _in_process(ros_context, scenario, tmp_path / "dds", policy)
    core, collector, _ = _direct(scenario, tmp_path / "direct", policy)
    moves = FuelModel.load()
    assert bridge.metrics.result(moves) == collector.result(moves)
    assert vars(bridge.core.counters) == vars(core.counters)
    assert core.counters.controlled_steps > 10000 and core.counters.fallback_steps == 0
    assert _trips(tmp_path / "dds" / "tripinfo.xml") == _trips(tmp_path / "direct" / "tripinfo.xml")


def _trips(path) -> list[dict]:
    """SUMO's tripinfo records (its header names the date, so compare the records)."""
    return [dict(t.attrib) for t in ET.parse(path).getroot().iter("tripinfo")]


def _cli(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run(["python", "-m", "rampgame_bringup.cli", *args], capture_output=True, text=True,
                          timeout=900, cwd=REPO)


def _metrics(path) -> dict:
    document = json.loads(path.read_text())
    document.pop("wall_time_s")  # wall-clock time: the only number that is not reproducible
    document.pop("mode")
    return document


@pytest.mark.slow
@pytest.mark.parametrize("graph", ["processes", "composed"])
def test_the_graph_with_two_fleets_and_a_bag_matches_direct_mode(graph, tmp_path):
    common = ["--demand", "3400", "--penetration", "0.7", "--seed", "2", "--duration", "40"]
    ros = _cli("run", *common, "--mode", "ros", "--graph", graph, "--fleets", "2", "--bag", str(tmp_path / "bag"),
               "--out", str(tmp_path / "ros"))
    assert ros.returncode == 0, ros.stderr + (tmp_path / "ros" / "graph.log").read_text()
    direct = _cli("run", *common, "--mode", "direct", "--out", str(tmp_path / "direct"))
    assert direct.returncode == 0, direct.stderr
    ros_metrics = _metrics(tmp_path / "ros" / "metrics.json")
    direct_metrics = _metrics(tmp_path / "direct" / "metrics.json")
    differing = {k: (ros_metrics[k], direct_metrics[k]) for k in ros_metrics if ros_metrics[k] != direct_metrics[k]}
    assert not differing
    # the bag alone gives the bridge's metrics: it holds every step
    analyzed = json.loads(_cli("analyze", str(tmp_path / "bag")).stdout)
    assert analyzed == json.loads((tmp_path / "ros" / "sumo" / "collected_metrics.json").read_text())
    with Reader(tmp_path / "bag") as reader:  # one message per published step on every per-step topic
        counts = {c.topic: c.msgcount for c in reader.connections}
    steps = round(json.loads((tmp_path / "ros" / "metrics.json").read_text())["sim_time_s"] / 0.02) + 1
    per_step = ("/clock", "/step", "/cav_states", "/legacy_states", "/radar")
    assert {topic: counts[topic] for topic in per_step} == dict.fromkeys(per_step, steps)
    # the live view's record: the graph's equals direct mode's; the bag's draws the same vehicles at the same times,
    # and the same roles and games from the step from which the recorder holds every fleet's commands (it discovers
    # the fleets' /cav_commands writers some steps into the run: seen from step 132 to 708 of 3,944 on this loaded
    # machine, one fleet's before the other's)
    graph_view = view_of_run(tmp_path / "ros")
    assert _equal_views(graph_view, view_of_run(tmp_path / "direct"))
    in_bag, in_run = canonical(view_of_bag(tmp_path / "bag")), canonical(graph_view)
    vehicles = [{k: v[:6] + v[7:] for k, v in view.items() if len(k) == 2} for view in (in_bag, in_run)]
    assert vehicles[0] == vehicles[1] and len(vehicles[0]) > 10000
    first_of_host: dict[str, int] = {}  # each fleet's first batch in the bag: its writer matched by then
    for _, _, msg in read_messages(tmp_path / "bag", ["/cav_commands"]):
        first_of_host.setdefault(msg.host, msg.step)
    assert len(first_of_host) == 2
    first = max(first_of_host.values())
    assert {k: v for k, v in in_bag.items() if k[0] >= first} == {k: v for k, v in in_run.items() if k[0] >= first}
    assert sum(len(k) == 4 and k[0] >= first for k in in_run) > 0  # games compared


def test_same_seed_same_bytes_other_seed_other_numbers(tmp_path):
    runs = {}
    for name, seed in (("a", 4), ("b", 4), ("c", 5)):
        result = _cli("run", "--demand", "2400", "--penetration", "0.7", "--seed", str(seed), "--duration", "30",
                      "--mode", "direct", "--out", str(tmp_path / name))
        assert result.returncode == 0, result.stderr
        text = (tmp_path / name / "metrics.json").read_text()
        runs[name] = "\n".join(line for line in text.splitlines() if '"wall_time_s"' not in line)
    assert runs["a"] == runs["b"]
    assert runs["a"] != runs["c"]
