"""Calibrate the all-legacy baseline (0 % CAVs) against the paper's Table 4 baseline column.

Only what the paper leaves open is varied: the ramp share of the demand and the legacy
driver-type distribution (sigma, lcCooperative, lcAssertive). Each candidate runs the three
demands (1400 / 2400 / 3400 veh/h) for ``--duration`` s of demand through ScenarioRun and
SUMO's tripinfo gives the class average speed (sum of route lengths over sum of durations,
i.e. VMT / VHT). Prints every candidate's speeds and its RMS error against the paper.

Run: ``source scripts/env.sh && python benchmarks/calibrate_baseline.py --jobs 2``.
"""

from __future__ import annotations

import argparse
import itertools
import math
import tempfile
import xml.etree.ElementTree as ET
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

from sumo_bridge.scenario_run import ScenarioRun
from sumo_bridge.scenario import ScenarioConfig

PAPER_BASELINE = {  # Table 4, baseline column: (ramp, mainline) m/s
    3400: (9.07, 14.32),
    2400: (14.88, 18.26),
    1400: (17.84, 18.94),
}


def class_speeds(tripinfo: Path) -> tuple[float, float]:
    """(ramp, mainline) VMT/VHT from a tripinfo file."""
    distance = {"ramp": 0.0, "main": 0.0}
    duration = {"ramp": 0.0, "main": 0.0}
    for trip in ET.parse(tripinfo).getroot().iter("tripinfo"):
        kind = trip.get("id").split(".")[0]
        distance[kind] += float(trip.get("routeLength"))
        duration[kind] += float(trip.get("duration"))
    return distance["ramp"] / duration["ramp"], distance["main"] / duration["main"]


def run_candidate(args: tuple[float, tuple[float, float], tuple[float, float], tuple[float, float], float, int]):
    """Speeds of one candidate at the three demands."""
    ramp_share, sigma, cooperative, assertive, duration, seed = args
    speeds = {}
    for flow in PAPER_BASELINE:
        scenario = ScenarioConfig.from_mapping({
            "demand": {"flow_veh_per_h": flow, "duration": duration, "ramp_share": ramp_share, "seed": seed,
                       "penetration": 0.0,
                       "drivers": {"sigma": list(sigma), "lc_cooperative": list(cooperative),
                                   "lc_assertive": list(assertive)}}})
        with tempfile.TemporaryDirectory() as work:
            core = ScenarioRun(scenario, Path(work))
            while not core.finished:
                core.advance([])
            core.close()
            speeds[flow] = class_speeds(core.tripinfo_file)
    error = math.sqrt(sum((speeds[f][i] - PAPER_BASELINE[f][i]) ** 2 for f in speeds for i in (0, 1)) / 6)
    return args, speeds, error


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=900.0, help="demand window per run, s")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--jobs", type=int, default=2)
    args = parser.parse_args()
    grid = list(itertools.product(
        (0.35, 0.4, 0.45),                      # ramp share
        ((0.5, 0.9),),                          # sigma
        ((0.5, 1.0), (0.8, 1.0)),               # lcCooperative
        ((0.3, 0.3), (0.5, 0.5), (0.7, 0.7)),   # lcAssertive
    ))
    candidates = [(*g, args.duration, args.seed) for g in grid]
    with ProcessPoolExecutor(args.jobs) as pool:
        results = sorted(pool.map(run_candidate, candidates), key=lambda r: r[2])
    print("share sigma coop assertive | 3400 ramp/main | 2400 ramp/main | 1400 ramp/main | RMS error m/s")
    for (share, sigma, coop, assertive, _, _), speeds, error in results:
        cells = " | ".join(f"{speeds[f][0]:5.2f}/{speeds[f][1]:5.2f}" for f in PAPER_BASELINE)
        print(f"{share:.2f} {sigma} {coop} {assertive} | {cells} | {error:.2f}")
    paper = " | ".join(f"{r:5.2f}/{m:5.2f}" for r, m in PAPER_BASELINE.values())
    print("paper                              | " + paper)


if __name__ == "__main__":
    main()
