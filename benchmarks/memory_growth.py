"""What a run's memory grows with: a direct run sampled at each tenth of its demand window.

Runs one scenario in direct mode (default: 3400 veh/h, 70 % CAVs, seed 4, 7200 s of demand: the soak's long cell) and
at each tenth of the demand window prints the process's anonymous memory (its heaps, Python's and SUMO's: Linux's
``Anonymous`` of ``/proc/self/smaps_rollup``; RSS and even USS also count the file pages of its libraries, which come
and go with the other processes mapping them), the vehicles in the network, the backlog (vehicles
whose departure time has passed and that SUMO has not inserted yet: they queue at the entry), and the 1 Hz samples
the metrics keep for the run's outputs (vehicle-seconds). With ``--trace``, tracemalloc also gives the live Python
memory at each sample and, at the end, the source lines whose live allocations grew most between the first tenth and
the end (tracemalloc slows the run about threefold). Direct mode runs the same ScenarioRun, AgentHost and
MetricsCollector as the graph (the graph adds its DDS endpoints and messages, which keep no history: every per-step
topic is KEEP_LAST), so what grows here is what grows in the bridge and the fleet.

Run: ``source scripts/env.sh && python benchmarks/memory_growth.py [--trace]``.
"""

from __future__ import annotations

import argparse
import dataclasses
import tempfile
import time
import tracemalloc
from pathlib import Path

from bench_soak import anonymous_mb  # this folder, the script's own
from rampgame_run.direct import DirectAgents
from rampgame_run.run_config import RunConfig
from sumo_bridge.metrics import MetricsCollector
from sumo_bridge.scenario import ScenarioConfig
from sumo_bridge.scenario_run import ScenarioRun

MB = 2.0 ** 20


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--demand", type=float, default=3400.0, help="veh/h (default 3400)")
    parser.add_argument("--penetration", type=float, default=0.7, help="CAV share, 0..1 (default 0.7)")
    parser.add_argument("--seed", type=int, default=4, help="seed (default 4)")
    parser.add_argument("--duration", type=float, default=7200.0, help="demand window, s (default 7200)")
    parser.add_argument("--trace", action="store_true", help="tracemalloc: live Python memory and what grew")
    parser.add_argument("--top", type=int, default=12, help="source lines to print with --trace (default 12)")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as work:
        calibrated = ScenarioConfig()  # with time after the demand window to clear the network
        scenario = dataclasses.replace(calibrated, bridge=dataclasses.replace(
            calibrated.bridge, max_time=max(calibrated.bridge.max_time, args.duration + 3600.0)))
        config = RunConfig.cell(args.demand, args.penetration, args.seed, Path(work), args.duration, scenario)
        if args.trace:
            tracemalloc.start()
        core = ScenarioRun(config.scenario, Path(work) / "sumo")
        collector = MetricsCollector(config.scenario.bridge.step_length, core.frame.merge_zone_length)
        agents = DirectAgents(core, config.strategy_name, config.strategy)
        marks = [args.duration * k / 10 for k in range(1, 11)]
        snapshots = []
        print(f"{args.demand:g} veh/h, {args.penetration:.0%} CAVs, seed {args.seed}, {args.duration:g} s of demand")
        print(f"{'t, s':>6} {'anon, MB':>8} {'Python, MB':>10} {'in network':>10} {'backlog':>8} "
              f"{'kept vehicle-s':>14} {'ms/step':>8}")
        since, steps = time.perf_counter(), 0
        while not core.finished and marks:
            data = core.current
            collector.observe_data(data)
            core.advance(*agents.step(data))
            steps += 1
            if core.current.time >= marks[0]:
                marks.pop(0)
                progress = core.progress()
                kept = sum(len(p) for p in collector.positions.values())
                live = tracemalloc.get_traced_memory()[0] / MB if args.trace else float("nan")
                now = time.perf_counter()
                print(f"{progress.time:6.0f} {anonymous_mb():8.1f} {live:10.1f} "
                      f"{progress.in_network:10d} {core.waiting():8d} {kept:14d} "
                      f"{1000 * (now - since) / steps:8.2f}", flush=True)
                since, steps = time.perf_counter(), 0
                if args.trace and (not snapshots or not marks):  # the first tenth and the end
                    snapshots.append((progress.time, tracemalloc.take_snapshot()))
        core.close()
    if args.trace and len(snapshots) == 2:
        (t0, first), (t1, last) = snapshots
        per_1000 = 1000.0 / (t1 - t0)
        print(f"{'grew, KB per 1000 s':>20}  where (t = {t0:.0f} s to {t1:.0f} s)")
        for stat in last.compare_to(first, "lineno")[:args.top]:
            frame = stat.traceback[0]
            where = f"{Path(frame.filename).parent.name}/{Path(frame.filename).name}:{frame.lineno}"
            print(f"{stat.size_diff / 1024 * per_1000:>20.1f}  {where}")


if __name__ == "__main__":
    main()
