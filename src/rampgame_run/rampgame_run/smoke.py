"""A short all-legacy scenario through a scenario run: proves the SUMO stack end to end."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from sumo_bridge.scenario_run import ScenarioRun
from sumo_bridge.scenario import ScenarioConfig


@dataclass(frozen=True)
class SmokeResult:
    """Counts of one smoke run."""

    demanded: int
    inserted: int
    arrived: int
    collisions: int
    sim_time: float


def run_smoke(out_dir: Path, flow_veh_per_h: float = 1400.0, duration: float = 120.0, seed: int = 1) -> SmokeResult:
    """Run ``duration`` s of demand and keep stepping until the network is empty."""
    scenario = ScenarioConfig().replace("demand", flow_veh_per_h=flow_veh_per_h, duration=duration,
                                        penetration=0.0, seed=seed)
    core = ScenarioRun(scenario, out_dir)
    try:
        while not core.finished:
            core.advance([])
    finally:
        core.close()
    c = core.counters
    return SmokeResult(len(core.departures), c.inserted, c.arrived, c.collisions, core.current.time)
