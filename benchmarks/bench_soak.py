"""Soak: the composed graph over a long demand window against a short one, memory and step time at both ends.

Runs ``rampgame run --mode ros --graph composed`` (or ``--graph processes``: each node's process apart) twice in
this one invocation (default: 3400 veh/h, 70 % CAVs, seed 4; 600 s and 7200 s of demand, ``bridge.max_time``
raised so the long one clears its network) and, once a second, samples the anonymous memory of every process of
the run (its heaps: Linux's ``Anonymous`` of ``/proc/PID/smaps_rollup``; resident memory also counts its
libraries' file pages, which the kernel evicts and reloads under load) and the bridge's progress report
(``progress.json``: simulated time against wall time). Prints per run each process's peak anonymous memory, its
memory at a tenth of the demand window and at its end, and the wall time per simulated step over the first and
the last tenth of the demand window: what grows with the run's length, and how fast.

Run: ``source scripts/env.sh && python benchmarks/bench_soak.py`` (about 25 minutes on this 2-core machine).
"""

from __future__ import annotations

import argparse
import json
import math
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import psutil
import yaml

from sumo_bridge.progress import PROGRESS_FILE


def anonymous_mb(pid: int | str = "self") -> float:
    """A process's anonymous resident memory, MB (Linux)."""
    for line in Path(f"/proc/{pid}/smaps_rollup").read_text().splitlines():
        if line.startswith("Anonymous:"):
            return int(line.split()[1]) / 1024.0
    raise RuntimeError(f"no Anonymous line in /proc/{pid}/smaps_rollup")


def sample_run(duration: float, args: argparse.Namespace, work: Path) -> dict:
    """One run, sampled once a second: {process: [(sim time, anonymous MB)]}, [(sim time, wall s)], its wall
    time."""
    config = work / f"scenario_{duration:g}.yaml"
    config.write_text(yaml.safe_dump({"bridge": {"max_time": duration + 3600.0}}))
    out = work / f"run_{duration:g}"
    command = [sys.executable, "-m", "rampgame_bringup.cli", "run", "--mode", "ros", "--graph", args.graph,
               "--demand", f"{args.demand:g}", "--penetration", f"{args.penetration:g}", "--seed", str(args.seed),
               "--duration", f"{duration:g}", "--config", str(config), "--out", str(out)]
    start = time.monotonic()
    run = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    memory: dict[str, list[tuple[float, float]]] = {}
    clock: list[tuple[float, float]] = []
    sim_time = 0.0
    while run.poll() is None:
        try:
            report = json.loads((out / "sumo" / PROGRESS_FILE).read_text())
            sim_time = report["time"]
            if not clock or clock[-1][0] != sim_time:
                clock.append((sim_time, report["wall_s"]))
        except (OSError, ValueError, KeyError):
            pass
        try:
            processes = [psutil.Process(run.pid), *psutil.Process(run.pid).children(recursive=True)]
            for process in processes:
                name = "rampgame run" if process.pid == run.pid else Path(process.cmdline()[1] if len(
                    process.cmdline()) > 1 else process.name()).name
                memory.setdefault(name, []).append((sim_time, anonymous_mb(process.pid)))
        except (psutil.Error, OSError):
            pass
        time.sleep(1.0)
    if run.returncode != 0:
        raise SystemExit(f"the {duration:g} s run failed ({run.returncode}): see {out}")
    return {"memory": memory, "clock": clock, "wall": time.monotonic() - start}


def per_step_ms(clock: list[tuple[float, float]], t0: float, t1: float, step: float = 0.02) -> float:
    """Wall ms per simulated step from the last report at or before sim time t0 to the first at or after t1 (the
    bridge reports every 10 s of wall time: a window spans at least two reports); NaN with fewer than two."""
    if len(clock) < 2:
        return float("nan")
    first = max([c for c in clock if c[0] <= t0], default=clock[0])
    last = min([c for c in clock if c[0] >= t1], default=clock[-1])
    if last[0] <= first[0]:
        first, last = clock[0], clock[-1]
    return 1000.0 * (last[1] - first[1]) / ((last[0] - first[0]) / step)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--demand", type=float, default=3400.0, help="veh/h (default 3400)")
    parser.add_argument("--penetration", type=float, default=0.7, help="CAV share, 0..1 (default 0.7)")
    parser.add_argument("--seed", type=int, default=4, help="seed (default 4)")
    parser.add_argument("--durations", default="600,7200", help="demand windows, s (default 600,7200)")
    parser.add_argument("--graph", choices=("composed", "processes"), default="composed",
                        help="the graph's nodes in one process (default) or one process each")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as work:
        for duration in (float(d) for d in args.durations.split(",")):
            result = sample_run(duration, args, Path(work))
            print(f"== {duration:g} s of demand ({args.demand:g} veh/h, {args.penetration:.0%} CAVs, seed "
                  f"{args.seed}): {result['wall']:.0f} s wall")
            for name, samples in result["memory"].items():
                early = [m for t, m in samples if t <= duration / 10] or [samples[0][1]]
                late = [m for t, m in samples if duration * 0.9 <= t <= duration] or [samples[-1][1]]
                print(f"  {name:>16}: peak {max(m for _, m in samples):7.1f} MB, at a tenth of the demand "
                      f"{max(early):7.1f} MB, at its end {max(late):7.1f} MB")
                tenths = [max([m for t, m in samples if t <= duration * k / 10] or [math.nan]) for k in range(1, 11)]
                print(f"  {'':>16}  by each tenth of the demand: {' '.join(f'{m:.1f}' for m in tenths)} MB")
            clock = result["clock"]
            print(f"  wall per step: {per_step_ms(clock, 0.0, duration / 10):.2f} ms over the first tenth, "
                  f"{per_step_ms(clock, duration * 0.9, duration):.2f} ms over the last tenth of the demand")


if __name__ == "__main__":
    main()
