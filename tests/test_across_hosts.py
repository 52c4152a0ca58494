"""The bridge and the fleet on two "hosts": network namespaces joined by a veth pair.

Fast DDS is limited to UDPv4 (no shared memory), so every sample crosses the veth link; the
run must give SUMO the same commands as direct mode, i.e. the same counters and the same
tripinfo records. Skipped, with the reason, where network namespaces are not permitted.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import uuid
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from rampgame_run.direct import run_direct_mode
from rampgame_run.ros_mode import ros_parameter_file
from rampgame_run.run_config import RunConfig
from ros_helpers import installed_executable as executable

SUBNET = "10.231.{}.{}"  # a private /24 of the test's own making, inside the namespaces only


def _ip(*args: str, netns: str | None = None) -> subprocess.CompletedProcess:
    command = ["ip", *(["-n", netns] if netns else []), *args]
    return subprocess.run(command, capture_output=True, text=True, check=False)


def _must(result: subprocess.CompletedProcess) -> None:
    assert result.returncode == 0, f"{' '.join(result.args)}: {result.stderr}"


@pytest.fixture
def two_hosts():
    if shutil.which("ip") is None:
        pytest.skip("the ip command (iproute2) is not installed")
    tag = uuid.uuid4().hex[:6]
    hosts = (f"rg_a_{tag}", f"rg_b_{tag}")
    created = []
    try:
        for name in hosts:
            result = _ip("netns", "add", name)
            if result.returncode != 0:
                pytest.skip(f"network namespaces not permitted here: {result.stderr.strip()}")
            created.append(name)
        devices = (f"va{tag}", f"vb{tag}")
        _must(_ip("link", "add", devices[0], "netns", hosts[0], "type", "veth", "peer", "name", devices[1],
                  "netns", hosts[1]))
        third = int(tag[:2], 16)
        for i, (netns, dev) in enumerate(zip(hosts, devices)):
            for args in (("addr", "add", SUBNET.format(third, i + 1) + "/24", "dev", dev), ("link", "set", dev, "up"),
                         ("link", "set", "lo", "up"), ("route", "add", "224.0.0.0/4", "dev", dev)):
                _must(_ip(*args, netns=netns))
        yield hosts, devices
    finally:
        for name in created:
            _ip("netns", "del", name)


def _received_bytes(netns: str, dev: str) -> int:
    return json.loads(_ip("-s", "-j", "link", "show", dev, netns=netns).stdout)[0]["stats64"]["rx"]["bytes"]


def _trips(path: Path) -> list[dict]:
    return [dict(t.attrib) for t in ET.parse(path).getroot().iter("tripinfo")]


@pytest.mark.slow
def test_bridge_and_fleet_in_two_namespaces_match_one_host(two_hosts, tmp_path):
    (host_a, host_b), (dev_a, dev_b) = two_hosts
    config = RunConfig.cell(3400.0, 0.7, 2, tmp_path / "dds", duration=40.0)
    params = ros_parameter_file(config, tmp_path / "graph_params.yaml")
    env = {**os.environ, "ROS_DOMAIN_ID": "7", "FASTDDS_BUILTIN_TRANSPORTS": "UDPv4"}
    with open(tmp_path / "fleet.log", "w") as fleet_log, open(tmp_path / "bridge.log", "w") as bridge_log:
        fleet = subprocess.Popen(["ip", "netns", "exec", host_b, executable("rampgame_cav", "cav_fleet"),
                                  "--ros-args", "--params-file", str(params)], env=env, stdout=fleet_log,
                                 stderr=subprocess.STDOUT)
        bridge = subprocess.Popen(["ip", "netns", "exec", host_a, executable("sumo_bridge", "sumo_bridge"),
                                   "--ros-args", "--params-file", str(params)], env=env, stdout=bridge_log,
                                  stderr=subprocess.STDOUT)
        try:
            assert bridge.wait(timeout=600) == 0, (tmp_path / "bridge.log").read_text()
            assert fleet.wait(timeout=60) == 0, (tmp_path / "fleet.log").read_text()
        finally:
            for process in (bridge, fleet):
                if process.poll() is None:
                    process.kill()
                    process.wait(timeout=10)
    assert "no command" not in (tmp_path / "bridge.log").read_text()  # never fell back on a timeout
    # the commands did cross the link: megabytes of states and radar one way, commands the other
    assert _received_bytes(host_b, dev_b) > 1_000_000 and _received_bytes(host_a, dev_a) > 100_000
    across = json.loads((tmp_path / "dds" / "sumo" / "bridge_summary.json").read_text())
    run_direct_mode(RunConfig.cell(3400.0, 0.7, 2, tmp_path / "direct", duration=40.0, mode="direct"))
    one_host = json.loads((tmp_path / "direct" / "metrics.json").read_text())
    for name in ("collisions", "teleports", "fallback_steps", "rejected_commands", "clamped_commands",
                 "emergency_brakes"):
        assert across[name] == one_host[name], name
    assert across["fallback_steps"] == 0 and across["controlled_steps"] > 0
    assert _trips(tmp_path / "dds" / "sumo" / "tripinfo.xml") == _trips(tmp_path / "direct" / "sumo" / "tripinfo.xml")
