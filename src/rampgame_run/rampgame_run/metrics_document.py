"""The metrics.json document of a run: the collected metrics, SUMO's trip records and the bridge's counters,
with the run's inputs and the code and software that made it."""

from __future__ import annotations

from pathlib import Path

from rampgame_run.provenance import code_revision, software_versions
from rampgame_run.run_config import RunConfig
from sumo_bridge.metrics import speed_with_entry_wait, tripinfo_summary


def assemble_metrics(config: RunConfig, collected: dict, bridge_summary: dict, tripinfo: Path, origin_of,
                     wall_time: float) -> dict:
    """The metrics.json document of a run."""
    trips = tripinfo_summary(tripinfo, origin_of)
    scenario, demand = config.scenario, config.scenario.demand
    out: dict = {}
    for name in ("ramp", "mainline"):
        c, t = collected[name], trips[name]
        out[name] = {**c, "fuel_g_per_mile_hbefa": t.hbefa_fuel_g_per_mile, "travel_time_s": t.travel_time_s,
                     "depart_delay_s": t.depart_delay_s, "tripinfo_avg_speed_mps": t.avg_speed_mps,
                     "avg_speed_with_entry_wait_mps": speed_with_entry_wait(c["vmt_miles"], c["vht_hours"],
                                                                            t.depart_delay_total_s)}
    out["merge"] = collected["merge"]
    out["safety"] = collected["safety"]
    out.update({
        "collisions": bridge_summary["collisions"],
        "cav_collisions": bridge_summary["cav_collisions"],
        "teleports": bridge_summary["teleports"],
        "cav_teleports": bridge_summary["cav_teleports"],
        "emergency_brakes": bridge_summary["emergency_brakes"],
        "cav_emergency_brakes": bridge_summary["cav_emergency_brakes"],
        "vehicles_inserted": bridge_summary["inserted"],
        "vehicles_arrived": bridge_summary["arrived"],
        "fallback_steps": bridge_summary["fallback_steps"],
        "rejected_commands": bridge_summary["rejected_commands"],
        "clamped_commands": bridge_summary["clamped_commands"],
        "human_vehicle": scenario.bridge.human_vehicle,
        "human_steps": bridge_summary["human_steps"],
        "humans_yield_to_cavs": scenario.bridge.humans_yield_to_cavs,
        "signalled_steps": bridge_summary["signalled_steps"],
        "uncommanded_lane_changes": bridge_summary["uncommanded_lane_changes"],
        "speed_mismatches": bridge_summary["speed_mismatches"],
        "truncated": bridge_summary["truncated"],
        "sim_time_s": bridge_summary["sim_time_s"],
        "wall_time_s": wall_time,
        "mode": config.mode,
        "seed": demand.seed,
        "demand_veh_per_h": demand.flow_veh_per_h,
        "penetration": demand.penetration,
        "strategy": config.strategy_name,
        "scenario": scenario.as_dict(),
        "strategy_parameters": config.strategy.as_dict(),
        "software": software_versions(),
        "code": code_revision(),
    })
    return out
