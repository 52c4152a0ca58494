"""Experiment behind the default conflict-prediction horizon (docs/algorithm.md, Eq. 2).

A ramp CAV (15 m/s at s = -150 m) meets a one-lane mainline stream at 20 m/s whose vehicles
are spaced 26 m apart (a saturated lane), at 13 offsets over one spacing; every mainline vehicle is a CAV or every
one is legacy. For each horizon and safe-distance rule the sandbox (no SUMO) reports: how often the ramp CAV
merged inside the zone, how often it had to stop, the smallest gap after the merge, and
the mean speed of all vehicles over the section.

Run: ``source scripts/env.sh && python benchmarks/conflict_horizon_experiment.py``.
"""

from __future__ import annotations

import itertools
import math
import statistics

from rampgame_cav.sandbox import Vehicle, World
from rampgame_cav.strategy import LANE_RAMP, Geometry, Origin, StrategyConfig

HORIZONS = (0.02, 0.5, 1.0, 2.0, 3.0, 5.0)
SPACING = 26.0  # m front to front: 1.05 s headway at 20 m/s, a saturated lane
OFFSETS = [2.0 * i for i in range(13)]  # one spacing period


def one_case(horizon: float, time_gap: float, offset: float, mainline_cavs: bool) -> tuple[bool, bool, float, float]:
    """(merged in zone, stopped, min gap after merge, mean speed) of one case."""
    config = StrategyConfig(conflict_horizon=horizon, safe_distance_time_gap=time_gap)
    stream = [Vehicle(f"main.{i}", Origin.MAINLINE, 0, -200.0 + offset - SPACING * i, 20.0, mainline_cavs)
              for i in range(8)]
    world = World([Vehicle("ramp.1", Origin.RAMP, LANE_RAMP, -150.0, 15.0, True), *stream], config=config,
                  geometry=Geometry(mainline_lanes=1))
    ramp = world.by_id("ramp.1")
    stopped, min_gap, speeds = False, math.inf, []
    for _ in range(round(25.0 / 0.02)):
        world.advance()
        stopped |= ramp.speed < 1.0
        if ramp.lane == 0:
            min_gap = min(min_gap, world.min_gap_same_lane())
        speeds.append(statistics.fmean(v.speed for v in world.vehicles))
    merged = ramp.merged_at is not None and ramp.merged_at < world.geometry.merge_zone_length
    return merged, stopped, min_gap, statistics.fmean(speeds)


def main() -> None:
    print(f"{'mainline':>8} {'D_safe':>12} {'horizon s':>9} {'merged %':>9} {'stopped %':>10} {'min gap m':>10} "
          f"{'mean v m/s':>11}")
    for cavs, time_gap, horizon in itertools.product((True, False), (0.0, 1.0), HORIZONS):
        cases = [one_case(horizon, time_gap, offset, cavs) for offset in OFFSETS]
        merged = 100.0 * sum(c[0] for c in cases) / len(cases)
        stopped = 100.0 * sum(c[1] for c in cases) / len(cases)
        gap = min(c[2] for c in cases)
        speed = statistics.fmean(c[3] for c in cases)
        d_safe = f"5 m + {time_gap:g} s*v"
        print(f"{'CAV' if cavs else 'legacy':>8} {d_safe:>12} {horizon:>9.2f} {merged:>9.1f} {stopped:>10.1f} "
              f"{gap:>10.2f} {speed:>11.2f}")


if __name__ == "__main__":
    main()
