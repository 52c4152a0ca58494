"""A sweep's runs by cell: the values of one column per (demand, penetration), mean and 95 % CI, the runs of one
strategy, and the columns strategies are compared on; what the report's tables and figures both read."""

from __future__ import annotations

import math
import statistics
from collections import defaultdict

from rampgame_experiments.fidelity import t_975

# the columns strategies are compared on, with their labels and digits
COMPARED = (("ramp_avg_speed_mps", "ramp speed m/s", 2), ("mainline_avg_speed_mps", "mainline speed m/s", 2),
            ("ramp_fuel_g_per_mile", "ramp fuel g/mile", 1), ("mainline_fuel_g_per_mile", "mainline fuel g/mile", 1))


def cell_values(rows: list[dict], column: str) -> dict[tuple[float, float], list[float]]:
    """(demand, penetration) -> values of ``column`` over seeds (successful runs only)."""
    values: dict[tuple[float, float], list[float]] = defaultdict(list)
    for r in rows:
        if r["status"] == "ok" and isinstance(r[column], float) and math.isfinite(r[column]):
            values[(r["demand"], r["penetration"])].append(r[column])
    return values


def mean_ci(values: list[float]) -> tuple[float, float]:
    """Mean and half width of its 95 % confidence interval (Student t; 0 for one value)."""
    if not values:
        return math.nan, math.nan
    mean = statistics.fmean(values)
    if len(values) < 2:
        return mean, 0.0
    t = t_975(len(values) - 1)
    return mean, t * statistics.stdev(values) / math.sqrt(len(values))


def strategies_of(rows: list[dict]) -> list[str]:
    """The strategies of a sweep's runs with CAVs, in the sweep's order (empty for an older results.csv)."""
    return list(dict.fromkeys(r["strategy"] for r in rows if r["strategy"]))


def of_strategy(rows: list[dict], strategy: str) -> list[dict]:
    """The runs of one strategy and the runs without CAVs (their common baseline)."""
    return [r for r in rows if r["strategy"] in ("", strategy)]


def cell_runs(rows: list[dict], demand: float, penetration: float, strategy: str) -> list[dict]:
    """The successful runs of one cell of one strategy ("": the runs without CAVs)."""
    return [r for r in rows if r["status"] == "ok" and r["demand"] == demand and r["penetration"] == penetration
            and r["strategy"] == strategy]


def paired_differences(rows: list[dict], demand: float, penetration: float, strategy: str, reference: str,
                       column: str) -> list[float]:
    """``column`` of ``strategy`` minus that of ``reference``, seed by seed (same traffic), over the seeds both
    ran successfully."""
    return seed_differences(cell_runs(rows, demand, penetration, strategy),
                            cell_runs(rows, demand, penetration, reference), column)


def seed_differences(runs: list[dict], reference_runs: list[dict], column: str) -> list[float]:
    """``column`` of each run minus that of the reference run on the same seed (a run without one left out)."""
    theirs = {r["seed"]: r[column] for r in reference_runs}
    return [r[column] - theirs[r["seed"]] for r in runs if r["seed"] in theirs]
