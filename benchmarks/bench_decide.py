"""Micro-benchmark: time of one ``decide`` per CAV per step, for 1, 3, 5 and 20 competitors.

Run inside the workspace: ``source scripts/env.sh && python benchmarks/bench_decide.py``.
Each case replays a ramp CAV beside a mainline stream whose every vehicle is a conflicting
CAV (so every game is cooperative and every message is exchanged: the expensive path).
Prints the median over repeats, and the implied cost of a fleet of 40 CAVs per 0.02 s step.
"""

from __future__ import annotations

import statistics
import time

from rampgame_cav.strategy import (LANE_RAMP, Detection, EgoState, GameTheoryStrategy, Observation, Origin,
                                   V2VKind, V2VMessage)


def observations(competitors: int, steps: int) -> list[Observation]:
    """A fixed sequence of observations: the ego with ``competitors`` CAVs in conflict."""
    result = []
    for step in range(steps):
        ego = EgoState("ramp.1", Origin.RAMP, LANE_RAMP, -60.0 + 0.01 * (step % 50), 18.0, 0.0, 5.0)
        detections = tuple(Detection(f"main.{i}", 0, -8.0 + 16.0 * i / max(1, competitors - 1),
                                     0.5, 5.0) for i in range(competitors))
        v2v = tuple(V2VMessage(V2VKind.INVITATION, f"main.{i}", "ramp.1", step - 1, ego.s + d.distance, 18.5,
                               0.0, 5.0, Origin.MAINLINE, 0, 0.8, 0.6)
                    for i, d in enumerate(detections)) if step else ()
        result.append(Observation(step, ego, detections, v2v))
    return result


def time_per_decide(competitors: int, steps: int = 200, repeats: int = 15) -> float:
    """Median seconds per ``decide`` over ``repeats`` replays of ``steps`` observations."""
    sequence = observations(competitors, steps)
    samples = []
    for _ in range(repeats):
        strategy = GameTheoryStrategy()
        start = time.perf_counter()
        for observation in sequence:
            strategy.decide(observation)
        samples.append((time.perf_counter() - start) / steps)
    return statistics.median(samples)


def main() -> None:
    free = time_per_decide(0)
    print(f"{'competitors':>12} {'us/decide':>10} {'x free-road':>12} {'40 CAVs, ms/step':>17}")
    for n in (0, 1, 3, 5, 20):
        t = free if n == 0 else time_per_decide(n)
        print(f"{n:>12} {t * 1e6:>10.1f} {t / free:>12.2f} {40 * t * 1e3:>17.2f}")


if __name__ == "__main__":
    main()
