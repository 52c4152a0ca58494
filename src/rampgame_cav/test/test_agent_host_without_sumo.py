"""An agent host installs and runs without SUMO: rampgame_cav needs only the wire contract, not the bridge."""

from __future__ import annotations

import subprocess
import sys

PROGRAM = """
import sys
for name in ("libsumo", "sumolib", "traci", "sumo_bridge"):
    sys.modules[name] = None  # any import of them now fails
import numpy as np
import rampgame_cav.fleet_node  # the DDS adapter, with rclpy and the wire package
from rampgame_cav.runtime import AgentHost
from rampgame_cav.strategy import Geometry, StrategyConfig
from rampgame_cav.strategy.rows import CavRows, RadarRows
host = AgentHost("game_theory", StrategyConfig(), Geometry())
cavs = CavRows(["main.1"], np.array([0]), np.array([0]), np.array([-50.0]), np.array([10.0]), np.array([0.0]),
               np.array([5.0]))
empty = np.zeros(0)
radar = RadarRows(np.array([0]), np.array([0]), [], empty.astype(np.int64), empty, empty, empty)
(agent,) = host.step(0, cavs, radar, {})
print(agent.command(0).acceleration)
"""


def test_the_fleet_imports_and_decides_with_sumo_and_the_bridge_absent():
    done = subprocess.run([sys.executable, "-c", PROGRAM], capture_output=True, text=True, timeout=60)
    assert done.returncode == 0, done.stderr
    # alone on a free road at 10 m/s below the 20 m/s desired speed: Eq. 1 asks for the most, 3 m/s^2
    assert float(done.stdout) == 3.0
