"""Where two runs of the same traffic differ on the ramp: each ramp vehicle's time by stretch, paired by vehicle id,
and the roles of the unmerged ramp CAVs in the merging zone.

Takes two run folders of one cell and seed (``rampgame run`` or a sweep's ``runs/...``, each with its
``trajectories.npz`` and ``view.npz``), e.g. the game's and a learned policy's. For every ramp vehicle of both
runs: the time from its entry to the start of the merging zone, from there to its merge (its first sample in a
mainline lane), from the merge to the end of the zone and from there to its exit, each the mean over the paired
vehicles; then, from the view records (10 Hz), how long ramp vehicles stayed unmerged inside the zone and
the share of the ramp CAVs' frames there in each role (free, leader, follower). docs/learning.md reads the
learned merger's losses with it.

Run: ``source scripts/env.sh && python benchmarks/ramp_delay_breakdown.py RUN_A RUN_B``.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from rampgame_wire.enums import LANE_RAMP, Role
from sumo_bridge.metrics import TRAJECTORIES_FILE
from sumo_bridge.scenario import ScenarioConfig
from sumo_bridge.view_record import CLASS_CAV, VIEW_FILE, read_view

STRETCHES = ("entry to the zone", "zone start to the merge", "merge to the zone end", "zone end to the exit")


def stretch_times(run: Path, zone_length: float) -> dict[str, np.ndarray]:
    """Ramp vehicle id -> its times at entry, the zone's start, its merge, the zone's end and its last sample."""
    d = np.load(run / TRAJECTORIES_FILE)
    times = {}
    for code, vehicle_id in enumerate(d["ids"].tolist()):
        if not vehicle_id.startswith("ramp"):
            continue
        rows = d["vehicle"] == code
        t, s, lane = d["time"][rows], d["s"][rows], d["lane"][rows]
        if len(t) < 2:
            continue
        merged = np.flatnonzero(lane != LANE_RAMP)

        def passing(x: float) -> float:
            return t[min(int(np.searchsorted(s, x)), len(t) - 1)]
        times[vehicle_id] = np.array([t[0], passing(0.0), t[merged[0]] if len(merged) else np.nan,
                                      passing(zone_length), t[-1]])
    return times


def zone_roles(run: Path) -> tuple[int, int, dict[str, float]]:
    """Frames of unmerged ramp vehicles inside the zone, those of the ramp CAVs among them, and the share of each
    role in the CAVs' frames."""
    view = read_view(run / VIEW_FILE)
    vehicle = view["row_vehicle"]
    ramp = np.char.startswith(view["vehicle_id"].astype(str), "ramp")[vehicle]
    in_zone = ramp & (view["row_lane"] == LANE_RAMP) & (view["row_s"] >= 0.0)
    cav = in_zone & (view["vehicle_class"][vehicle] == CLASS_CAV)
    roles = view["row_role"][cav]
    shares = {role.name.lower(): float(np.mean(roles == role)) if len(roles) else float("nan")
              for role in (Role.FREE, Role.LEADER, Role.FOLLOWER)}
    return int(in_zone.sum()), int(cav.sum()), shares


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("a", type=Path, help="a run folder (the reference, e.g. the game's)")
    parser.add_argument("b", type=Path, help="a run folder of the same cell and seed")
    parser.add_argument("--zone-length", type=float,
                        default=ScenarioConfig().network.geometry.merge_zone_length,
                        help="the merging zone's length, m (default: the paper's network)")
    args = parser.parse_args()
    for run in (args.a, args.b):
        missing = [name for name in (TRAJECTORIES_FILE, VIEW_FILE) if not (run / name).is_file()]
        if missing:
            raise SystemExit(f"{run} has no {' or '.join(missing)}: give the folders of two finished runs")
    a, b = stretch_times(args.a, args.zone_length), stretch_times(args.b, args.zone_length)
    paired = sorted(set(a) & set(b))
    if not paired:
        raise SystemExit("the two runs share no ramp vehicle: not the same traffic")
    first, second = np.array([a[v] for v in paired]), np.array([b[v] for v in paired])
    print(f"{len(paired)} ramp vehicles in both runs; mean s per vehicle, {args.a.name} -> {args.b.name}")
    for k, name in enumerate(STRETCHES):
        da, db = np.diff(first[:, k:k + 2]).ravel(), np.diff(second[:, k:k + 2]).ravel()
        both = np.isfinite(da) & np.isfinite(db)
        print(f"  {name:24s} {da[both].mean():7.3f} -> {db[both].mean():7.3f}  ({(db - da)[both].mean():+.3f})")
    total_a, total_b = first[:, -1] - first[:, 0], second[:, -1] - second[:, 0]
    print(f"  {'entry to the exit':24s} {total_a.mean():7.3f} -> {total_b.mean():7.3f}  "
          f"({(total_b - total_a).mean():+.3f}); slower by > 0.1 s: {np.mean(total_b > total_a + 0.1):.0%} of them")
    for run in (args.a, args.b):
        frames, cav_frames, shares = zone_roles(run)
        print(f"  {run}: ramp vehicles unmerged in the zone {frames} frames (10 Hz), the CAVs {cav_frames}; the "
              "CAVs' roles there: " + ", ".join(f"{name} {share:.0%}" for name, share in shares.items()))


if __name__ == "__main__":
    main()
