"""The agents' decision time per step: the batched decide beside one ``decide`` per CAV.

Captures the inputs every CAV had in a direct-mode run (default: 3400 veh/h, 100 % CAVs, seed 1,
the first 120 s of demand), then replays the same steps into a fresh batched
:class:`~rampgame_cav.runtime.AgentHost` and a fresh per-CAV one, timing only their ``step``
calls, alternately in this one invocation (the machine is shared: read the ratio). Prints the
time per step, per CAV-step, the CAVs per step and the share of CAV-steps in a merging game.

Run: ``source scripts/env.sh && python benchmarks/bench_decide.py``.
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path

from bench_args import add_cell_arguments
from rampgame_run.direct import DirectAgents, run_direct
from rampgame_cav.runtime import AgentHost
from rampgame_cav.strategy import StrategyConfig
from sumo_bridge.scenario_run import ScenarioRun
from sumo_bridge.scenario import ScenarioConfig


def capture(scenario: ScenarioConfig, work: Path) -> tuple[DirectAgents, list[tuple]]:
    """Every step's (step, CavRows, RadarRows, inbox) of a direct run."""
    core = ScenarioRun(scenario, work)
    agents = DirectAgents(core)
    steps: list[tuple] = []
    host_step = agents.host.step

    def recording(step, cavs, radar, inbox):
        steps.append((step, cavs, radar, inbox))
        return host_step(step, cavs, radar, inbox)

    agents.host.step = recording
    try:
        run_direct(core, agents)
    finally:
        core.close()
    return agents, steps


def replay(host: AgentHost, steps: list[tuple]) -> float:
    """Seconds spent in ``host.step`` over the captured steps."""
    total = 0.0
    for step, cavs, radar, inbox in steps:
        start = time.perf_counter()
        host.step(step, cavs, radar, inbox)
        total += time.perf_counter() - start
    return total


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    add_cell_arguments(parser, duration=120.0)
    parser.add_argument("--repeats", type=int, default=3, help="replays of each path (default 3)")
    args = parser.parse_args()
    scenario = ScenarioConfig().replace("demand", flow_veh_per_h=args.demand, penetration=args.penetration,
                                        duration=args.duration, seed=1)
    with tempfile.TemporaryDirectory() as work:
        agents, steps = capture(scenario, Path(work))
    steps = [s for s in steps if len(s[1].vehicle_id)]
    cav_steps = sum(len(s[1].vehicle_id) for s in steps)
    geometry = agents.geometry
    playing = sum(((cavs.lane == -1) | (cavs.lane == 0)).__and__(cavs.s < geometry.merge_zone_length).sum()
                  for _, cavs, _, _ in steps)
    times: dict[bool, list[float]] = {True: [], False: []}
    for _ in range(args.repeats):
        for batched in (True, False):
            times[batched].append(replay(AgentHost("game_theory", StrategyConfig(), geometry, batched), steps))
    print(f"{len(steps)} steps with CAVs, {cav_steps / len(steps):.1f} CAVs per step, "
          f"{100 * playing / cav_steps:.0f} % of CAV-steps where merging games are played")
    print(f"{'path':>9} {'ms/step':>9} {'us/CAV-step':>12}")
    for batched, label in ((True, "batched"), (False, "per-CAV")):
        t = statistics.median(times[batched])
        print(f"{label:>9} {1e3 * t / len(steps):>9.3f} {1e6 * t / cav_steps:>12.1f}")
    print(f"per-CAV / batched: {statistics.median(times[False]) / statistics.median(times[True]):.2f}")


if __name__ == "__main__":
    main()
