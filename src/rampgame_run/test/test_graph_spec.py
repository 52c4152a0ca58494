"""The graph of a run, specified once: its nodes from the run's options, its file, and its three starts."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import pytest

from rampgame_run.graph import GraphSpec, NodeSpec, fleet_names, graph_of, launch_description
from rampgame_run.ros_mode import ros_parameter_file
from rampgame_run.run_config import RunConfig


def _config(tmp_path: Path, **options) -> RunConfig:
    return RunConfig.cell(3400.0, 0.3, 1, tmp_path / "run", duration=60.0, **options)


def test_the_nodes_follow_the_runs_options_and_the_bridge_comes_last(tmp_path):
    plain = graph_of(_config(tmp_path), tmp_path / "params.yaml")
    assert [(n.name, n.package, n.executable) for n in plain.nodes] == [
        ("cav_fleet", "rampgame_cav", "cav_fleet"), ("sumo_bridge", "sumo_bridge", "sumo_bridge")]
    assert not plain.composed and plain.nodes[0].overrides == {"partition_index": 0}
    full = graph_of(_config(tmp_path, fleets=3, bag=tmp_path / "bag", markers=True, dashboard=True,
                            graph="composed"), tmp_path / "params.yaml")
    assert [n.name for n in full.nodes] == ["run_recorder", "cav_fleet_0", "cav_fleet_1", "cav_fleet_2",
                                            "game_markers", "run_dashboard", "sumo_bridge"]
    assert full.composed and full.nodes[0].overrides == {"bag": str(tmp_path / "bag")}
    assert [n.overrides["partition_index"] for n in full.nodes[1:4]] == [0, 1, 2]
    assert fleet_names(1) == ["cav_fleet"] and fleet_names(2) == ["cav_fleet_0", "cav_fleet_1"]


def test_the_parameter_file_names_whom_the_bridge_waits_for(tmp_path):
    import yaml

    config = _config(tmp_path, fleets=2, bag=tmp_path / "bag")
    params = yaml.safe_load(ros_parameter_file(config, tmp_path / "p.yaml").read_text())["/**"]["ros__parameters"]
    assert params["agent_host_names"] == ["cav_fleet_0", "cav_fleet_1"] and params["observer_names"] == ["run_recorder"]
    assert params["partition_count"] == 2 and params["scenario.demand.penetration"] == 0.3
    no_bag = yaml.safe_load(ros_parameter_file(_config(tmp_path), tmp_path / "q.yaml").read_text())["/**"]
    assert no_bag["ros__parameters"]["observer_names"] == [""]  # a typed empty list; the bridge drops the ""


def test_a_specification_round_trips_through_its_file_and_a_bad_one_is_refused(tmp_path):
    spec = graph_of(_config(tmp_path, fleets=2, markers=True), tmp_path / "params.yaml")
    assert GraphSpec.read(spec.write(tmp_path / "graph.json")) == spec
    (tmp_path / "bad.json").write_text('{"nodes": [{"name": "x"}]}')
    for path, message in ((tmp_path / "bad.json", "not a graph specification"),
                          (tmp_path / "none.json", "cannot read graph specification")):
        with pytest.raises(ValueError, match=message):
            GraphSpec.read(path)


def test_a_node_takes_the_shared_file_its_name_and_its_own_parameters():
    node = NodeSpec("cav_fleet_1", "rampgame_cav", "cav_fleet", {"partition_index": 1})
    assert node.ros_arguments(Path("/p.yaml")) == ["--ros-args", "--params-file", "/p.yaml", "-r",
                                                   "__node:=cav_fleet_1", "-p", "partition_index:=1"]


@pytest.mark.skipif(importlib.util.find_spec("launch_ros") is None,
                    reason="launch_ros is not on PyPI (the Docker image has it): the launch description is unchecked")
def test_the_same_specification_is_a_launch_description(tmp_path):
    spec = graph_of(_config(tmp_path, fleets=2), tmp_path / "params.yaml")
    assert len(launch_description(spec).entities) == 3
