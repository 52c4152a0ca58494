"""``rampgame drive``: a person drives one vehicle among the CAVs, in real time, watching sumo-gui.

The graph runs as for ``rampgame run --mode ros`` (bridge paced to the wall clock, the fleet, the
markers and the recorder with a bag) while the ``teleop`` node reads the person's keys in this
terminal. The vehicle is legacy to the CAVs (it never answers invitations); metrics.json names
it and counts its driven steps, and the bag holds its states and every /driver_input.
"""

from __future__ import annotations

import dataclasses
import os
import shutil
import subprocess
import time

from rampgame_run.graph import RunningGraph, executable
from rampgame_run.ros_mode import reserved_domain, ros_metrics, run_graph
from rampgame_run.run_config import RunConfig
from rampgame_wire.enums import Origin
from sumo_bridge.demand import departures
from sumo_bridge.scenario import ScenarioConfig


def pick_vehicle(scenario: ScenarioConfig, not_before: float = 8.0) -> str:
    """The first legacy ramp vehicle departing at ``not_before`` s or later (time to get ready)."""
    deps = departures(scenario.demand, scenario.network.geometry.mainline_lanes)
    for d in deps:
        if d.origin == Origin.RAMP and not d.is_cav and d.time >= not_before:
            return d.vehicle_id
    raise ValueError(f"no legacy ramp vehicle departs after {not_before} s: lower --penetration or raise --duration")


def drive_config(config: RunConfig, vehicle: str | None, gui: bool) -> tuple[RunConfig, str]:
    """The run with the bridge in real time (and sumo-gui), the person's vehicle named, markers and a bag."""
    if gui and not os.environ.get("DISPLAY"):
        raise ValueError("sumo-gui needs a display (DISPLAY is not set): use --no-gui to drive without it")
    vehicle = vehicle or pick_vehicle(config.scenario)
    scenario = config.scenario.replace("bridge", realtime=True, gui=gui, human_vehicle=vehicle)
    config.out.mkdir(parents=True, exist_ok=True)
    bag = config.bag or config.out / "bag"
    if bag.exists():
        shutil.rmtree(bag)
    driven = dataclasses.replace(config, scenario=scenario, bag=bag, markers=True, mode="ros")
    driven.validate()
    return driven, vehicle


def run_drive(config: RunConfig, vehicle: str | None, gui: bool) -> dict | None:
    """Run the graph, let the person drive from this terminal; metrics when the run ends, None if they quit."""
    config, vehicle = drive_config(config, vehicle, gui)
    print(f"you drive {vehicle} (a ramp vehicle); the run starts when everything is up. Output: {config.out}")
    start = time.monotonic()
    teleop = executable("rampgame_observers", "teleop")

    def drive(graph: RunningGraph) -> int | None:
        print(f"the graph is on ROS_DOMAIN_ID={config.domain_id} (export it for RViz or ros2 topic echo)")
        env = {**os.environ, "ROS_DOMAIN_ID": str(config.domain_id)}
        try:
            finished = subprocess.run([*teleop, "--ros-args", "-p", f"vehicle_id:={vehicle}"], env=env,
                                      check=False).returncode == 0
        except KeyboardInterrupt:
            finished = False
        if not finished:
            print("you quit before the end of the run: stopping it (no metrics)")
            graph.stop()
            return None
        return graph.wait()

    with reserved_domain(config) as domain, open(config.out / "graph.log", "w") as log:
        config = dataclasses.replace(config, domain_id=domain)
        code = run_graph(config, log, drive)
    return None if code is None else ros_metrics(config, code, time.monotonic() - start)
