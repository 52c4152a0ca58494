"""The same runs of two sweeps made by two versions of the code: are their results the same?

Pairs the runs of two sweep folders by cell (``dNNNN_pP_sS``, in any strategy subfolder of the same name) and compares
their metrics.json key by key, into nested sections, leaving out what differs between any two runs (the wall time,
the software versions, the code's commit). A key only one version writes (a metric added later) is listed apart,
not counted as a difference. Prints each differing key with the runs it differs in, and the verdict.

Run: ``python benchmarks/compare_sweeps.py docs/learning_moves_comparison docs/fidelity_20_seeds``.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from bench_revisions import NOT_COMPARED


def runs_of(sweep: Path) -> dict[tuple[str, str], Path]:
    """A sweep's finished runs by (strategy subfolder or "", cell folder name)."""
    runs = {}
    for metrics in sorted(sweep.glob("runs/**/metrics.json")):
        relative = metrics.parent.relative_to(sweep / "runs")
        strategy = str(relative.parent) if relative.parent != Path(".") else ""
        runs[strategy, relative.name] = metrics
    return runs


def flat(document: dict, prefix: str = "") -> dict[str, object]:
    """A metrics.json as dotted keys, without :data:`NOT_COMPARED`."""
    out: dict[str, object] = {}
    for key, value in document.items():
        if not prefix and key in NOT_COMPARED:
            continue
        if isinstance(value, dict):
            out.update(flat(value, f"{prefix}{key}."))
        else:
            out[f"{prefix}{key}"] = value
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("first", type=Path, help="a sweep's output folder")
    parser.add_argument("second", type=Path, help="another sweep's output folder with some of the same cells")
    parser.add_argument("--strategy-map", default="game_theory=,no_cavs=",
                        help="subfolders of the first sweep read as the second's: OLD=NEW,... (default: the "
                             "multi-strategy layout's game_theory and no_cavs as a one-strategy sweep's runs)")
    args = parser.parse_args()
    renamed = dict(pair.split("=", 1) for pair in args.strategy_map.split(",") if pair)
    first = {(renamed.get(strategy, strategy), cell): path for (strategy, cell), path in runs_of(args.first).items()}
    second = runs_of(args.second)
    common = sorted(set(first) & set(second))
    if not common:
        raise SystemExit(f"no run of {args.first} has a counterpart in {args.second}")
    differing: dict[str, list[str]] = {}
    only: dict[str, int] = {}
    for key in common:
        a, b = (flat(json.loads(runs[key].read_text())) for runs in (first, second))
        for name in sorted(set(a) | set(b)):
            if name not in a or name not in b:
                only[name] = only.get(name, 0) + 1
            elif a[name] != b[name]:
                differing.setdefault(name, []).append("/".join(filter(None, key)))
    print(f"{len(common)} runs in both sweeps")
    for name, count in sorted(only.items()):
        print(f"  only one version writes {name} ({count} runs)")
    for name, cells in sorted(differing.items()):
        print(f"  DIFFERENT {name}: {len(cells)} runs, e.g. {', '.join(cells[:3])}")
    print("verdict: " + ("identical in every metric both write" if not differing else
                         f"{len(differing)} metrics differ"))


if __name__ == "__main__":
    main()
