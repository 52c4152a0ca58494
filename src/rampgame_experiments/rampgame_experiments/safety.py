"""The safety table of a stress campaign (``rampgame safety DIR``; scripts/stress.sh).

DIR holds one sweep folder per campaign (each with its results.csv). Per campaign and
(demand, CAV share): runs, collisions and teleports (CAV-involved in brackets), the minimum
time-to-collision, emergency brakings per run, and the mobility gain of the CAVs over the 0 %
baseline of the same demand: the campaign's own, or the ``grid`` campaign's where it has none
(the degraded-sensing campaigns change nothing for legacy traffic).
"""

from __future__ import annotations

import math
import statistics
from pathlib import Path

from rampgame_experiments.cells import cell_values
from rampgame_run.results import read_csv

BASELINE_CAMPAIGN = "grid"


def _gain(rows: list[dict], baseline: list[dict], demand: float, penetration: float, column: str) -> float:
    speeds = cell_values(rows, column).get((demand, penetration), [])
    base = cell_values(baseline, column).get((demand, 0.0), [])
    if not speeds or not base:
        return math.nan
    return statistics.fmean(speeds) / statistics.fmean(base) - 1.0


def _percent(value: float) -> str:
    return "n/a" if math.isnan(value) else f"{100 * value:+.1f} %"


def campaign_rows(root: Path) -> dict[str, list[dict]]:
    """Campaign name -> its results.csv rows, for every campaign folder under ``root``."""
    campaigns = {p.parent.name: read_csv(p) for p in sorted(Path(root).glob("*/results.csv"))}
    if not campaigns:
        raise ValueError(f"{root} has no <campaign>/results.csv: run scripts/stress.sh first")
    return campaigns


def safety_report(root: Path) -> str:
    """The markdown safety table of every campaign under ``root``."""
    campaigns = campaign_rows(root)
    lines = ["| campaign | demand | CAVs | runs (failed) | collisions (CAV) | teleports (CAV) | min TTC s | "
             "emergency brakes per run: mean, max (CAV) | ramp gain | mainline gain |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    totals = {"runs": 0, "failed": 0, "collisions": 0, "teleports": 0}
    for name, rows in campaigns.items():
        own_baseline = any(r["penetration"] == 0.0 and r["status"] == "ok" for r in rows)
        baseline = rows if own_baseline else campaigns.get(BASELINE_CAMPAIGN, [])
        for demand, penetration in sorted({(r["demand"], r["penetration"]) for r in rows}):
            cell = [r for r in rows if (r["demand"], r["penetration"]) == (demand, penetration)]
            ok = [r for r in cell if r["status"] == "ok"]
            failed = len(cell) - len(ok)
            totals["runs"] += len(cell)
            totals["failed"] += failed
            collisions = sum(int(r["collisions"]) for r in ok)
            teleports = sum(int(r["teleports"]) for r in ok)
            totals["collisions"] += collisions
            totals["teleports"] += teleports
            ttc = [r["min_ttc_s"] for r in ok if isinstance(r["min_ttc_s"], float)]
            brakes = [int(r["emergency_brakes"]) for r in ok]
            gains = ("", "") if penetration == 0.0 else tuple(
                _percent(_gain(rows, baseline, demand, penetration, f"{c}_avg_speed_mps"))
                for c in ("ramp", "mainline"))
            lines.append(
                f"| {name} | {demand:g} | {100 * penetration:.0f} % | {len(cell)} ({failed}) | {collisions} "
                f"({sum(int(r['cav_collisions']) for r in ok)}) | {teleports} "
                f"({sum(int(r['cav_teleports']) for r in ok)}) | {min(ttc) if ttc else math.nan:.2f} | "
                f"{statistics.fmean(brakes) if brakes else math.nan:.1f}, {max(brakes, default=0)} "
                f"({sum(int(r['cav_emergency_brakes']) for r in ok)}) | {gains[0]} | {gains[1]} |")
    lines += ["", f"{totals['runs']} runs, {totals['failed']} failed, {totals['collisions']} collisions, "
              f"{totals['teleports']} teleports."]
    return "\n".join(lines) + "\n"
