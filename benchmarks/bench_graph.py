"""Speed of the DDS graph, composed in one process and as separate processes, against direct mode.

Runs one scenario (default: congested 3400 veh/h, 100 % CAVs, seed 1) in direct mode, as the
composed graph (every node in one process on one executor) and as separate processes, all in
this one invocation (this machine is shared: only ratios within one invocation mean much), and
prints steps per second, the real-time factor and each wall time's ratio to direct mode's; then SUMO's own step
and subscription read in the same scenario (a direct run timed as ``bench_direct.py`` times it, in this invocation
too), and each mode's step in those units, with what the separate processes' transport adds a step over the
composed graph. The graphs' wall times include process start and DDS discovery (a few seconds).

Run: ``source scripts/env.sh && python benchmarks/bench_graph.py --duration 300``.
"""

from __future__ import annotations

import argparse
import tempfile
from pathlib import Path

from bench_args import add_cell_arguments
from bench_direct import measure
from rampgame_run.direct import run_direct_mode
from rampgame_run.ros_mode import run_ros_mode
from rampgame_run.run_config import RunConfig

MODES = {"direct": ("direct", "processes"), "composed": ("ros", "composed"), "processes": ("ros", "processes")}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    add_cell_arguments(parser)
    parser.add_argument("--fleets", type=int, default=1, help="cav_fleet nodes in the graphs (default 1)")
    parser.add_argument("--bag", action="store_true", help="record a bag in the graphs (the recorder in the loop)")
    args = parser.parse_args()
    results = {}
    with tempfile.TemporaryDirectory() as work:
        for name, (mode, graph) in MODES.items():
            out = Path(work) / name
            bag = out.with_suffix(".bag") if args.bag and mode == "ros" else None
            config = RunConfig.cell(args.demand, args.penetration, 1, out, args.duration, mode=mode, graph=graph,
                                    fleets=args.fleets, bag=bag)
            metrics = run_direct_mode(config) if mode == "direct" else run_ros_mode(config)
            results[name] = (metrics["sim_time_s"], metrics["wall_time_s"], round(metrics["sim_time_s"] / 0.02))
    direct_wall = results["direct"][1]
    print(f"{'mode':>9} {'sim s':>8} {'wall s':>8} {'steps/s':>9} {'x real time':>12} {'wall / direct':>14}")
    for name, (sim, wall, steps) in results.items():
        print(f"{name:>9} {sim:>8.1f} {wall:>8.1f} {steps / wall:>9.0f} {sim / wall:>12.1f} "
              f"{wall / direct_wall:>14.2f}")
    timed_steps, loop, parts = measure(args.demand, args.penetration, args.duration)
    sumo = (parts["SUMO step"] + parts["SUMO read"]) / timed_steps
    print(f"SUMO's step + read: {1e6 * sumo:.1f} us a step; the timed direct run's loop alone (no start-up): "
          f"{1e6 * loop / timed_steps:.1f} us = {loop / timed_steps / sumo:.2f}x")
    step = {name: wall / steps for name, (_, wall, steps) in results.items()}
    for name, seconds in step.items():  # the whole run's wall time a step: start-up and discovery included
        print(f"{name:>9} run's wall a step {1e6 * seconds:8.1f} us = {seconds / sumo:5.2f}x SUMO's step + read")
    print(f"the separate processes' transport: {1e6 * (step['processes'] - step['composed']):.1f} us a step "
          "over the composed graph")


if __name__ == "__main__":
    main()
