"""Under load: a ROS-mode run beside busy processes on every core still gives direct mode's metrics and a
whole bag (the bridge stays within recorder_window steps of its recorder)."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest
from rosbags.rosbag2 import Reader

from conftest import REPO


def _run(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "rampgame_bringup.cli", "run", "--demand", "3400", "--penetration",
                           "0.7", "--seed", "2", "--duration", "40", *args], capture_output=True, text=True,
                          timeout=1200, cwd=REPO)


def _comparable(path) -> dict:
    document = json.loads(path.read_text())
    for key in ("wall_time_s", "mode"):
        document.pop(key)
    return document


@pytest.mark.slow
def test_a_run_beside_a_cpu_hog_loses_nothing(tmp_path):
    hogs = [subprocess.Popen([sys.executable, "-c", "while True: pass"]) for _ in range(os.cpu_count() or 2)]
    try:
        ros = _run("--mode", "ros", "--bag", str(tmp_path / "bag"), "--out", str(tmp_path / "ros"))
    finally:
        for hog in hogs:
            hog.kill()
            hog.wait()
    assert ros.returncode == 0, ros.stderr
    direct = _run("--mode", "direct", "--out", str(tmp_path / "direct"))
    assert direct.returncode == 0, direct.stderr
    assert _comparable(tmp_path / "ros" / "metrics.json") == _comparable(tmp_path / "direct" / "metrics.json")
    with Reader(tmp_path / "bag") as reader:
        counts = {c.topic: c.msgcount for c in reader.connections}
    steps = round(json.loads((tmp_path / "ros" / "metrics.json").read_text())["sim_time_s"] / 0.02) + 1
    for topic in ("/clock", "/step", "/legacy_states", "/cav_states", "/radar"):
        assert counts[topic] == steps, topic
    # /run_status only when it changes, and the final one that ends the run
    assert 2 <= counts["/run_status"] < steps
