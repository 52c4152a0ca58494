"""MOVESTAR's two ways of making a 1 Hz trace of sub-second data, on one run (docs/scenario.md, "Fuel").

MOVESTAR takes a second-by-second speed trace. For sub-second data it offers the mean over each second
(``sbsSpd.m``: the project's convention) or the sample at each whole second (a commented line of
``MOVESTAR.m``). This replays one cell in direct mode, keeps every vehicle's speed at every 0.02 s step and
prints each class's g/mile both ways, with the same MOVESTAR model (``rampgame_fuel``), beside the run's own
metrics (which must equal the mean's).

Run: ``source scripts/env.sh && python benchmarks/fuel_per_second.py [DEMAND PENETRATION SEED DURATION]``
(default: 2400 veh/h, 100 % CAVs, seed 1, 120 s of demand).
"""

from __future__ import annotations

import sys
import tempfile
from pathlib import Path

import numpy as np

from rampgame_run.direct import DirectAgents, run_direct
from rampgame_run.run_config import RunConfig
from rampgame_fuel import FuelModel
from rampgame_wire.records import StepData
from sumo_bridge.scenario_run import ScenarioRun
from sumo_bridge.metrics import CLASSES, MetricsCollector


def main() -> None:
    demand, penetration, seed, duration = (float(a) for a in (sys.argv[1:] or (2400, 1.0, 1, 120)))
    config = RunConfig.cell(demand, penetration, int(seed), Path(tempfile.mkdtemp()), duration=duration,
                            mode="direct")
    core = ScenarioRun(config.scenario, config.out / "sumo")
    collector = MetricsCollector(config.scenario.bridge.step_length, core.frame.merge_zone_length)
    steps: dict[str, list[tuple[int, float]]] = {}
    origin: dict[str, int] = {}

    def observe(data: StepData) -> None:
        collector.observe_data(data)
        for i, vehicle in enumerate(data.ids):
            steps.setdefault(vehicle, []).append((data.step, float(data.speed[i])))
            origin[vehicle] = int(data.origin[i])

    try:
        run_direct(core, DirectAgents(core, config.strategy_name, config.strategy), observe)
    finally:
        core.close()
    moves, per_second = FuelModel.load(), round(1.0 / config.scenario.bridge.step_length)
    metrics = collector.result(moves)
    print(f"{demand:g} veh/h, {penetration:.0%} CAVs, seed {int(seed)}, {duration:g} s of demand: g/mile")
    print(f"{'class':>9} {'mean of each second':>20} {'sample at each second':>22} {'run metrics':>12}")
    for o, name in CLASSES.items():
        means, samples = [], []
        for vehicle in (v for v in steps if origin[v] == o):
            step, speed = np.array(steps[vehicle]).T
            second = step.astype(int) // per_second
            means.append(np.array([speed[second == k].mean() for k in np.unique(second)]))
            samples.append(speed[step.astype(int) % per_second == 0])
        print(f"{name:>9} {moves.fuel_g_per_mile(means):>20.2f} {moves.fuel_g_per_mile(samples):>22.2f} "
              f"{metrics[name]['fuel_g_per_mile']:>12.2f}")


if __name__ == "__main__":
    main()
