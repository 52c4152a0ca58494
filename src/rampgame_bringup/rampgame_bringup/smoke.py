"""A short all-legacy scenario through libsumo: proves the SUMO stack end to end."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from sumo_bridge.demand import DemandSpec, VehicleParameters, departures, routes_xml
from sumo_bridge.network import NetworkGeometry, build_network
from sumo_bridge.simulation import SumoOptions, SumoSimulation


@dataclass(frozen=True)
class SmokeResult:
    """Counts of one smoke run."""

    demanded: int
    inserted: int
    arrived: int
    collisions: int
    sim_time: float


def run_smoke(out_dir: Path, flow_veh_per_h: float = 1400.0, duration: float = 120.0,
              seed: int = 1, max_time: float = 1200.0) -> SmokeResult:
    """Run ``duration`` s of demand and keep stepping until the network is empty."""
    geometry = NetworkGeometry()
    net_file = build_network(geometry, out_dir)
    spec = DemandSpec(flow_veh_per_h=flow_veh_per_h, duration=duration, seed=seed)
    deps = departures(spec, geometry.mainline_lanes)
    route_file = out_dir / "smoke.rou.xml"
    route_file.write_text(routes_xml(spec, VehicleParameters(), deps, geometry.speed_limit))
    inserted = arrived = collisions = 0
    with SumoSimulation(SumoOptions(net_file=net_file, route_file=route_file, seed=seed)) as sim:
        while True:
            counts = sim.step()
            inserted += len(counts.departed)
            arrived += len(counts.arrived)
            collisions += len(counts.colliding) // 2
            if counts.min_expected == 0 or counts.time >= max_time:
                break
    return SmokeResult(len(deps), inserted, arrived, collisions, counts.time)
