"""What a run's memory grows with: direct mode under tracemalloc, the allocations still alive at two moments compared.

Runs one scenario in direct mode (default: 3400 veh/h, 70 % CAVs, seed 4, 3600 s of demand: the soak's cell) and takes
a tracemalloc snapshot after a tenth of the demand window and at its end; prints the source lines whose live
allocations grew most between the two, with the growth per 1000 s of demand. Direct mode runs the same ScenarioRun,
AgentHost and MetricsCollector as the graph (the graph adds its DDS endpoints and messages, which keep no history:
every per-step topic is KEEP_LAST), so what grows here is what grows in the bridge and the fleet.

Run: ``source scripts/env.sh && python benchmarks/memory_growth.py`` (tracemalloc slows the run about threefold).
"""

from __future__ import annotations

import argparse
import tempfile
import tracemalloc
from pathlib import Path

from rampgame_run.direct import DirectAgents
from rampgame_run.runner import RunConfig
from sumo_bridge.metrics import MetricsCollector
from sumo_bridge.scenario_run import ScenarioRun


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--demand", type=float, default=3400.0, help="veh/h (default 3400)")
    parser.add_argument("--penetration", type=float, default=0.7, help="CAV share, 0..1 (default 0.7)")
    parser.add_argument("--seed", type=int, default=4, help="seed (default 4)")
    parser.add_argument("--duration", type=float, default=3600.0, help="demand window, s (default 3600)")
    parser.add_argument("--top", type=int, default=12, help="source lines to print (default 12)")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as work:
        config = RunConfig.cell(args.demand, args.penetration, args.seed, Path(work), args.duration)
        tracemalloc.start()
        core = ScenarioRun(config.scenario, Path(work) / "sumo")
        collector = MetricsCollector(config.scenario.bridge.step_length, core.frame.merge_zone_length)
        agents = DirectAgents(core, config.strategy_name, config.strategy)
        early, snapshots = args.duration / 10, {}
        while not core.finished:
            data = core.current
            collector.observe_data(data)
            core.advance(*agents.step(data))
            for name, at in (("early", early), ("end", args.duration)):
                if name not in snapshots and core.current.time >= at:
                    snapshots[name] = (core.current.time, tracemalloc.take_snapshot(),
                                       tracemalloc.get_traced_memory()[0])
        core.close()
    (t0, first, live0), (t1, last, live1) = snapshots["early"], snapshots["end"]
    per_1000 = 1000.0 / (t1 - t0)
    print(f"{args.demand:g} veh/h, {args.penetration:.0%} CAVs, seed {args.seed}: live Python memory "
          f"{live0 / 2 ** 20:.1f} MB at t = {t0:.0f} s, {live1 / 2 ** 20:.1f} MB at t = {t1:.0f} s "
          f"({(live1 - live0) / 2 ** 20 * per_1000:.2f} MB per 1000 s of demand)")
    print(f"{'grew, KB per 1000 s':>20}  where")
    for stat in last.compare_to(first, "lineno")[:args.top]:
        frame = stat.traceback[0]
        where = f"{Path(frame.filename).parent.name}/{Path(frame.filename).name}:{frame.lineno}"
        print(f"{stat.size_diff / 1024 * per_1000:>20.1f}  {where}")


if __name__ == "__main__":
    main()
