"""Speed of the full DDS graph (bridge process + fleet process(es)) against direct mode.

Runs one scenario (default: congested 3400 veh/h, 100 % CAVs, seed 1) both ways in this one
invocation and prints steps per second, the real-time factor and the ratio of wall times
(ROS / direct). ROS wall time includes process start and DDS discovery (a few seconds).

Run: ``source scripts/env.sh && python benchmarks/bench_graph.py --duration 300``.
"""

from __future__ import annotations

import argparse
import json
import os
import tempfile
from pathlib import Path

from rampgame_bringup.runner import RunSpec, run_direct_mode, run_ros_mode


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--demand", type=float, default=3400.0)
    parser.add_argument("--penetration", type=float, default=1.0)
    parser.add_argument("--duration", type=float, default=300.0, help="demand window, s")
    parser.add_argument("--fleets", type=int, default=1)
    args = parser.parse_args()
    launch = Path(os.environ["RAMPGAME_REPO"]) / "scripts" / "launch.sh"
    with tempfile.TemporaryDirectory() as work:
        results = {}
        for mode in ("direct", "ros"):
            spec = RunSpec(demand=args.demand, penetration=args.penetration, seed=1, out=Path(work) / mode,
                           duration=args.duration, mode=mode, fleets=args.fleets)
            metrics = run_direct_mode(spec) if mode == "direct" else run_ros_mode(spec, launch)
            steps = json.loads((Path(work) / mode / "sumo" / "bridge_summary.json").read_text())["steps"] \
                if mode == "ros" else round(metrics["sim_time_s"] / 0.02)
            results[mode] = (metrics["sim_time_s"], metrics["wall_time_s"], steps)
    print(f"{'mode':>7} {'sim s':>8} {'wall s':>8} {'steps/s':>9} {'x real time':>12}")
    for mode, (sim, wall, steps) in results.items():
        print(f"{mode:>7} {sim:>8.1f} {wall:>8.1f} {steps / wall:>9.0f} {sim / wall:>12.1f}")
    print(f"wall-time ratio ros / direct: {results['ros'][1] / results['direct'][1]:.2f}")


if __name__ == "__main__":
    main()
