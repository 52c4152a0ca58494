"""Direct mode against SUMO's own cost: where a direct step's time goes, measured in one run.

Runs one scenario (default: congested 3400 veh/h, 100 % CAVs, seed 1) in direct mode and times, step by step
in that same run, SUMO's own work (``simulationStep`` and the two subscription reads, through a timing proxy
on the libsumo module) and each part of the rest: the vehicle records, the step's columns, the radar, the
agents' decisions, applying the commands, the metrics. Prints each part per step and the full direct step's
ratio to SUMO's step plus its read (the run's start, building the network and SUMO's loading, excluded), and two
parts within those: SUMO's own calls that apply the commands (``setSpeed``, ``changeLane``, the speed and lane-change
modes; within "commands") and the playing CAVs' game code (``GameTheoryStrategy.decide_tracked``; within
"decisions"), with the ratio the step would have without each: the most compiling that code could gain.

Run: ``source scripts/env.sh && python benchmarks/bench_direct.py --duration 300``; with ``--growth``, SUMO's cost and
the rest per step at 1400, 3400 and 5100 veh/h (three lanes), each at 30 % and 100 % CAVs, in one invocation.
"""

from __future__ import annotations

import argparse
import tempfile
import time
from collections import defaultdict
from collections.abc import Callable
from pathlib import Path
from types import ModuleType
from typing import Any

from bench_args import add_cell_arguments
from rampgame_cav.strategy.game_theory import GameTheoryStrategy
from rampgame_run.direct import DirectAgents
from rampgame_run.run_config import RunConfig
from sumo_bridge.metrics import MetricsCollector
from sumo_bridge.scenario import ScenarioConfig
from sumo_bridge.scenario_run import ScenarioRun

TIMES: dict[str, float] = defaultdict(float)
VEHICLES = [0]  # vehicle-steps seen by the last measure() (the vehicle records' sizes)
# SUMO's per-vehicle calls that apply a command (libsumo.vehicle), timed as "SUMO commands"
COMMAND_CALLS = ("setSpeed", "changeLane", "setSpeedMode", "setLaneChangeMode")
REPO = Path(__file__).resolve().parents[1]


def timed(name: str, function: Callable) -> Callable:
    """``function``, its time added to ``TIMES[name]``."""

    def call(*args: Any, **kwargs: Any) -> Any:
        start = time.perf_counter()
        try:
            return function(*args, **kwargs)
        finally:
            TIMES[name] += time.perf_counter() - start

    return call


class Proxy:
    """A module (or domain) whose named functions are timed; everything else passes through."""

    def __init__(self, wrapped: ModuleType, timed_functions: dict[str, str], **domains: "Proxy") -> None:
        self._wrapped = wrapped
        for attribute, name in timed_functions.items():
            setattr(self, attribute, timed(name, getattr(wrapped, attribute)))
        for attribute, domain in domains.items():
            setattr(self, attribute, domain)

    def __getattr__(self, attribute: str) -> Any:
        return getattr(self._wrapped, attribute)


def measure(demand: float, penetration: float, duration: float, scenario: ScenarioConfig | None = None
            ) -> tuple[int, float, dict[str, float]]:
    """One direct run, timed part by part: (steps, the whole loop's seconds, seconds per part)."""
    TIMES.clear()
    with tempfile.TemporaryDirectory() as work:
        config = RunConfig.cell(demand, penetration, 1, Path(work), duration, scenario)
        core = ScenarioRun(config.scenario, Path(work) / "sumo")
        api = core.sim._api
        core.sim._api = Proxy(api, {"simulationStep": "SUMO step"},
                              simulation=Proxy(api.simulation, {"getSubscriptionResults": "SUMO read, simulation"}),
                              vehicle=Proxy(api.vehicle, {"getAllSubscriptionResults": "SUMO read, vehicles",
                                                          **dict.fromkeys(COMMAND_CALLS, "SUMO commands")}))
        read_vehicles = timed("vehicle records", core.sim.vehicles)

        def vehicles() -> dict:
            samples = read_vehicles()
            VEHICLES[0] += len(samples)
            return samples

        VEHICLES[0] = 0
        core.sim.vehicles = vehicles
        core._step_data = timed("step columns", core._step_data)
        core.radar.scan = timed("radar", core.radar.scan)
        collector = MetricsCollector(config.scenario.bridge.step_length, core.frame.merge_zone_length)
        agents = DirectAgents(core, config.strategy_name, config.strategy)
        observe, decide, advance = (timed("metrics", collector.observe_data), timed("decisions", agents.step),
                                    timed("advance", core.advance))
        game = GameTheoryStrategy.decide_tracked
        GameTheoryStrategy.decide_tracked = timed("game code", game)
        try:
            steps, start = 0, time.perf_counter()
            while not core.finished:
                data = core.current
                observe(data)
                advance(*decide(data))
                steps += 1
            total = time.perf_counter() - start
        finally:
            GameTheoryStrategy.decide_tracked = game
        core.close()
    read = TIMES["SUMO read, simulation"] + TIMES["SUMO read, vehicles"]
    parts = {
        "SUMO step": TIMES["SUMO step"],
        "SUMO read": read,
        "vehicle records": TIMES["vehicle records"] - TIMES["SUMO read, vehicles"],
        "step columns": TIMES["step columns"] - TIMES["radar"],
        "radar": TIMES["radar"],
        "commands, V2V, counters": TIMES["advance"] - TIMES["SUMO step"] - TIMES["SUMO read, simulation"]
        - TIMES["vehicle records"] - TIMES["step columns"],
        "decisions": TIMES["decisions"],
        "metrics": TIMES["metrics"],
    }
    parts["loop"] = total - sum(parts.values())
    parts.update({"of which SUMO commands": TIMES["SUMO commands"], "of which game code": TIMES["game code"]})
    return steps, total, parts


# the growth grid (--growth): the two-lane road at three demands, the three-lane one above two lanes' capacity
GROWTH = ((1400.0, "two lanes"), (3400.0, "two lanes"), (5100.0, "three lanes"))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    add_cell_arguments(parser)
    parser.add_argument("--growth", action="store_true", help="instead: SUMO's share and the rest per step at 1400, "
                        "3400 and (three lanes) 5100 veh/h, each at 30 %% and 100 %% CAVs, in this one invocation")
    args = parser.parse_args()
    if args.growth:
        three = ScenarioConfig.from_yaml(REPO / "src" / "rampgame_experiments" / "config" / "stress" /
                                         "three_lanes.yaml")
        print(f"{args.duration:g} s of demand, seed 1; per step: SUMO's step and read, the rest, their ratio")
        print(f"{'demand':>8} {'road':>12} {'CAVs':>5} {'vehicles':>9} {'SUMO us':>8} {'rest us':>8} {'ratio':>6}")
        for demand, road in GROWTH:
            for penetration in (0.3, 1.0):
                steps, total, parts = measure(demand, penetration, args.duration,
                                              three if road == "three lanes" else None)
                sumo = parts["SUMO step"] + parts["SUMO read"]
                print(f"{demand:>8g} {road:>12} {penetration:>5.0%} {VEHICLES[0] / steps:>9.1f} "
                      f"{1e6 * sumo / steps:>8.1f} {1e6 * (total - sumo) / steps:>8.1f} {total / sumo:>6.2f}")
        return
    steps, total, parts = measure(args.demand, args.penetration, args.duration)
    sumo = parts["SUMO step"] + parts["SUMO read"]
    print(f"{steps} steps, {args.demand:g} veh/h, {args.penetration:.0%} CAVs, seed 1, {args.duration:g} s of demand")
    print(f"{'part':>24} {'us/step':>9} {'share':>7}")
    for name, seconds in parts.items():
        print(f"{name:>24} {1e6 * seconds / steps:>9.1f} {seconds / total:>7.1%}")
    print(f"{'direct step':>24} {1e6 * total / steps:>9.1f}")
    print(f"direct step / (SUMO step + read) = {total / sumo:.2f}")
    for part in ("SUMO commands", "game code"):
        print(f"  without {part}: {(total - parts['of which ' + part]) / sumo:.2f}")


if __name__ == "__main__":
    main()
