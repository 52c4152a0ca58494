"""The learning environment's speed: simulation steps per second of ``MergingEnv`` (congested, 70 % CAVs).

One episode of the game's moves, every CAV choosing ``MERGE`` at every step (``decision_interval_steps`` 1: a ramp
CAV merges once module 6's gap test confirms it, the others follow their lane), its reset excluded: the cost a
trainer pays per sample. The machine is shared: compare two versions by running this in each in turn.

Run: ``source scripts/env.sh && python benchmarks/bench_learning_env.py --duration 120``.
"""

from __future__ import annotations

import argparse
import time

from rampgame_cav.strategy.moves import Move
from rampgame_learning.merging_env import EnvConfig, MergingEnv


def steps_per_second(duration: float) -> tuple[int, float]:
    """(simulation steps, seconds) of one episode, its reset excluded."""
    env = MergingEnv(EnvConfig(demand=3400.0, penetration=0.7, duration=duration, actions="moves"))
    env.reset(seed=1)
    steps, start = 0, time.perf_counter()
    while env.agents:
        env.step({agent: Move.MERGE for agent in env.agents})
        steps += 1
    seconds = time.perf_counter() - start
    env.close()
    return steps, seconds


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=120.0, help="s of demand (default 120)")
    args = parser.parse_args()
    steps, seconds = steps_per_second(args.duration)
    print(f"MergingEnv, 3400 veh/h, 70 % CAVs, seed 1, {args.duration:g} s of demand: {steps} steps in "
          f"{seconds:.1f} s, {steps / seconds:.0f} steps/s")


if __name__ == "__main__":
    main()
