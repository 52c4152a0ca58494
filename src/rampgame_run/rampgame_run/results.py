"""The files a run and a sweep leave, written and read in one place: metrics.json, results.csv (one row per
run) and a sweep's variants."""

from __future__ import annotations

import csv
import json
import math
from collections.abc import Sequence
from pathlib import Path

CSV_COLUMNS = [
    "demand", "penetration", "seed", "strategy", "status", "ramp_avg_speed_mps", "mainline_avg_speed_mps",
    "ramp_avg_speed_with_entry_wait_mps", "mainline_avg_speed_with_entry_wait_mps", "ramp_entry_wait_s",
    "mainline_entry_wait_s", "ramp_fuel_g_per_mile", "mainline_fuel_g_per_mile", "ramp_fuel_g_per_mile_hbefa",
    "mainline_fuel_g_per_mile_hbefa", "ramp_travel_time_s", "mainline_travel_time_s",
    "ramp_tripinfo_avg_speed_mps", "mainline_tripinfo_avg_speed_mps", "ramp_stops_per_vehicle",
    "mainline_stops_per_vehicle", "merged", "merged_within_zone", "min_ttc_s", "collisions", "cav_collisions",
    "teleports", "cav_teleports", "emergency_brakes", "cav_emergency_brakes", "clamped_commands", "vehicles_inserted",
    "vehicles_arrived", "fallback_steps", "rejected_commands", "uncommanded_lane_changes", "max_zone_end_wait_s",
    "cav_max_zone_end_wait_s", "humans_yield_to_cavs", "sim_time_s", "wall_time_s", "mode", "run_dir", "variant",
]  # then one column per overridden parameter, named by its key
VARIANTS_FILE = "variants.yaml"  # a sweep's variants, in its output folder (the format --variants reads)
# the wall time of the sweep invocation that last ran runs, and how many it ran: "<seconds> <runs>" (before issue
# 50: "<seconds>" alone); an invocation that only collects finished runs leaves it
WALL_TIME_FILE = "sweep_wall_time_s.txt"


def read_wall_time(path: Path) -> tuple[float, int | None] | None:
    """The seconds and the number of runs of a sweep's :data:`WALL_TIME_FILE` (``None`` runs in the older form,
    ``None`` without the file)."""
    if not path.exists():
        return None
    fields = path.read_text().split()
    return float(fields[0]), (int(fields[1]) if len(fields) > 1 else None)


def write_json(path: Path, document: dict) -> None:
    """Write JSON atomically (NaN/inf as null), so a crash never leaves a half-written file."""
    def clean(value):
        if isinstance(value, float) and not math.isfinite(value):
            return None
        if isinstance(value, dict):
            return {k: clean(v) for k, v in value.items()}
        if isinstance(value, (list, tuple)):
            return [clean(v) for v in value]
        return value
    tmp = path.with_suffix(".tmp")
    tmp.write_text(json.dumps(clean(document), indent=2, sort_keys=True) + "\n")
    tmp.replace(path)


def row_of(metrics: dict, identity: dict, folder: Path) -> dict:
    """One results.csv row from a metrics.json document (``identity``: the run's cell and variant columns)."""
    r, m = metrics["ramp"], metrics["mainline"]
    return {
        **identity,
        "status": "ok",
        "ramp_avg_speed_mps": r["avg_speed_mps"], "mainline_avg_speed_mps": m["avg_speed_mps"],
        # runs recorded before the entry wait was kept have none (an empty cell, not a made-up number)
        "ramp_avg_speed_with_entry_wait_mps": r.get("avg_speed_with_entry_wait_mps", math.nan),
        "mainline_avg_speed_with_entry_wait_mps": m.get("avg_speed_with_entry_wait_mps", math.nan),
        "ramp_entry_wait_s": r.get("depart_delay_s", math.nan),  # the mean insertion delay (SUMO's tripinfo)
        "mainline_entry_wait_s": m.get("depart_delay_s", math.nan),
        "ramp_fuel_g_per_mile": r["fuel_g_per_mile"], "mainline_fuel_g_per_mile": m["fuel_g_per_mile"],
        "ramp_fuel_g_per_mile_hbefa": r["fuel_g_per_mile_hbefa"],
        "mainline_fuel_g_per_mile_hbefa": m["fuel_g_per_mile_hbefa"],
        "ramp_travel_time_s": r["travel_time_s"], "mainline_travel_time_s": m["travel_time_s"],
        "ramp_tripinfo_avg_speed_mps": r["tripinfo_avg_speed_mps"],
        "mainline_tripinfo_avg_speed_mps": m["tripinfo_avg_speed_mps"],
        "ramp_stops_per_vehicle": r["stops_per_vehicle"], "mainline_stops_per_vehicle": m["stops_per_vehicle"],
        "merged": metrics["merge"]["merged"], "merged_within_zone": metrics["merge"]["within_zone"],
        "min_ttc_s": metrics["safety"]["min_ttc_s"], "collisions": metrics["collisions"],
        "cav_collisions": metrics["cav_collisions"], "teleports": metrics["teleports"],
        "cav_teleports": metrics["cav_teleports"],
        "emergency_brakes": metrics["emergency_brakes"], "cav_emergency_brakes": metrics["cav_emergency_brakes"],
        "clamped_commands": metrics["clamped_commands"], "vehicles_inserted": metrics["vehicles_inserted"],
        "vehicles_arrived": metrics["vehicles_arrived"], "fallback_steps": metrics["fallback_steps"],
        "rejected_commands": metrics["rejected_commands"],
        "uncommanded_lane_changes": metrics["uncommanded_lane_changes"],
        "max_zone_end_wait_s": metrics["safety"]["max_zone_end_wait_s"],
        "cav_max_zone_end_wait_s": metrics["safety"]["cav_max_zone_end_wait_s"],
        "humans_yield_to_cavs": metrics["humans_yield_to_cavs"], "sim_time_s": metrics["sim_time_s"],
        "wall_time_s": metrics["wall_time_s"], "mode": metrics["mode"], "run_dir": str(folder),
    }


def write_csv(path: Path, rows: list[dict], override_keys: Sequence[str] = ()) -> None:
    """results.csv, one row per run: :data:`CSV_COLUMNS`, then a column per overridden parameter."""
    tmp = path.with_suffix(".tmp")
    with open(tmp, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=[*CSV_COLUMNS, *override_keys], extrasaction="ignore")
        writer.writeheader()
        writer.writerows(rows)
    tmp.replace(path)


def read_csv(path: Path) -> list[dict]:
    """Rows of a results.csv (numbers parsed; ``strategy`` "" and ``variant`` 0 where an older file has no such
    column)."""
    def parse(key: str, value: str):
        if key == "strategy":
            return value
        try:
            return float(value)
        except ValueError:
            return value
    with open(path, newline="") as f:
        return [{"strategy": "", "variant": 0.0, **{k: parse(k, v) for k, v in row.items()}}
                for row in csv.DictReader(f)]
