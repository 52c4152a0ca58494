"""Direct-mode runs of the working tree against another git revision, taken in turn in one invocation.

This machine is a virtual machine on a shared host: the same run's wall time varies by 15-40 % between
invocations minutes apart, more than most code changes save. Runs of the two versions taken in turn
share that noise, so their ratio is what to read. The other revision is checked out with ``git worktree``
into a temporary folder, and its Python packages (every package of src/ with a ``setup.py``) come first
on the PYTHONPATH of its runs' processes. The message package and the installed package data
(configuration, fuel tables) are the workspace's, so the two versions must have the same message
definitions (checked). Each run is a fresh process of this script (the scenario of bench_graph.py:
3400 veh/h, 100 % CAVs, seed 1, 300 s of demand by default). Prints every run's CPU time and
real-time factor, the least and the median CPU time of each version, their ratios, and whether the two versions'
metrics.json (all but the wall time and the software versions) are the same.

Run: ``source scripts/env.sh && python benchmarks/bench_revisions.py --base HEAD~3``.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from bench_args import add_cell_arguments

REPO = Path(__file__).resolve().parents[1]
MESSAGES = "src/rampgame_msgs"
NOT_COMPARED = ("wall_time_s", "software", "code")  # metrics that differ between any two runs or versions


def run_one(demand: float, penetration: float, duration: float) -> None:
    """One direct run in this process; prints its CPU time, real-time factor and metrics as one JSON line."""
    try:
        from rampgame_run.direct import run_direct_mode
        from rampgame_run.run_config import RunConfig
    except ImportError:  # a revision before runner.py was split by job
        from rampgame_run.runner import RunConfig, run_direct_mode
    with tempfile.TemporaryDirectory() as work:
        config = RunConfig.cell(demand, penetration, 1, Path(work) / "run", duration, mode="direct")
        start = time.process_time()
        metrics = run_direct_mode(config)
        cpu = time.process_time() - start
    compared = {k: v for k, v in metrics.items() if k not in NOT_COMPARED}
    print(json.dumps({"cpu_s": cpu, "factor": metrics["sim_time_s"] / metrics["wall_time_s"], "metrics": compared}))


def base_environment(worktree: Path) -> dict[str, str]:
    """This process's environment with the worktree's Python packages first on PYTHONPATH."""
    packages = sorted(str(p.parent) for p in (worktree / "src").glob("*/setup.py"))
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(packages + [p for p in [env.get("PYTHONPATH", "")] if p])
    return env


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--base", help="git revision to compare the working tree with, e.g. HEAD~3 (required)")
    parser.add_argument("--pairs", type=int, default=3, help="runs of each version, taken in turn (default 3)")
    add_cell_arguments(parser)
    parser.add_argument("--child", action="store_true", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.child:
        run_one(args.demand, args.penetration, args.duration)
        return
    if not args.base:
        parser.error("--base REVISION is required")
    if args.pairs < 1:
        parser.error(f"--pairs must be >= 1, got {args.pairs}")
    changed = subprocess.run(["git", "-C", str(REPO), "diff", "--quiet", args.base, "--", MESSAGES])
    if changed.returncode != 0:
        sys.exit(f"bench_revisions: {MESSAGES} differs from {args.base} (or the revision is unknown): "
                 "the two versions need the same messages")
    command = [sys.executable, __file__, "--child", "--demand", str(args.demand), "--penetration",
               str(args.penetration), "--duration", str(args.duration)]
    results: dict[str, list[dict]] = {"working tree": [], args.base: []}
    with tempfile.TemporaryDirectory() as work:
        worktree = Path(work) / "base"
        subprocess.run(["git", "-C", str(REPO), "worktree", "add", "--detach", str(worktree), args.base],
                       check=True, capture_output=True)
        try:
            environments = {"working tree": dict(os.environ), args.base: base_environment(worktree)}
            for pair in range(args.pairs):
                for label, env in environments.items():
                    done = subprocess.run(command, env=env, capture_output=True, text=True)
                    if done.returncode != 0:
                        sys.exit(f"bench_revisions: the run of {label} failed:\n{done.stderr}")
                    result = json.loads(done.stdout.strip().splitlines()[-1])
                    results[label].append(result)
                    print(f"pair {pair + 1}, {label:>14}: cpu {result['cpu_s']:6.2f} s, "
                          f"{result['factor']:5.1f}x real time")
        finally:
            subprocess.run(["git", "-C", str(REPO), "worktree", "remove", "--force", str(worktree)], check=False)
    for name, statistic in (("least", min), ("median", statistics.median)):  # noise only ever adds time
        ours, theirs = (statistic(r["cpu_s"] for r in results[k]) for k in results)
        print(f"{name} cpu: working tree {ours:.2f} s, {args.base} {theirs:.2f} s; "
              f"{args.base} / working tree = {theirs / ours:.3f}")
    reference = results["working tree"][0]["metrics"]
    differing = sorted({key for rs in results.values() for r in rs for key in _differences(reference, r["metrics"])})
    verdict = "identical" if not differing else "DIFFERENT in " + ", ".join(differing)
    print(f"metrics.json of the two versions: {verdict}")


def _differences(a: dict, b: dict, prefix: str = "") -> list[str]:
    """The keys (dotted, into nested sections) whose values differ between two metrics.json."""
    keys = []
    for key in sorted(set(a) | set(b)):
        x, y = a.get(key), b.get(key)
        if isinstance(x, dict) and isinstance(y, dict):
            keys += _differences(x, y, f"{prefix}{key}.")
        elif x != y:
            keys.append(f"{prefix}{key}")
    return keys


if __name__ == "__main__":
    main()
