"""Compile every per-step kernel into numba's disk cache (or load it from there) and say how long that took.

The bootstrap runs this once per build (``python -m rampgame_run.compiled``), so that no run pays the compilation
at its start: a fleet compiling for half a minute could outlast the bridge's ``startup_timeout``. Later processes
load the cached kernels in about a second (numba's import included).
"""

from __future__ import annotations

import time


def load_every_kernel() -> float:
    """Build the objects that hold compiled kernels (each loads its own on construction); the seconds it took."""
    start = time.perf_counter()
    from rampgame_cav.strategy import Geometry, StrategyConfig
    from rampgame_cav.strategy.batch import GameTheoryBatch
    from sumo_bridge.metrics import MetricsCollector
    from sumo_bridge.radar import Radar, RadarConfig

    GameTheoryBatch(StrategyConfig(), Geometry())
    Radar(RadarConfig(), 1)
    MetricsCollector(0.02, 89.0)
    return time.perf_counter() - start


def main() -> None:
    """Print the time the kernels took to compile or load."""
    print(f"the per-step kernels compiled or loaded in {load_every_kernel():.1f} s")


if __name__ == "__main__":
    main()
