"""Mutation testing of one module against its fast tests (mutmut), with the score and every survivor.

``scripts/mutation.sh MODULE [MODULE ...]`` (or ``all``): MODULE is a path under its package, e.g.
``sumo_bridge/v2v.py``; ``tests/mutation.yaml`` names each module's fast tests and the surviving mutants
judged equivalent, with the reason. The package's code and tests are copied to a temporary folder and mutmut
runs there: its mutated copy of the package comes first on ``sys.path`` in that folder, ahead of the
workspace's develop-mode install (which points at ``src/`` and would otherwise win), so the tests import the
mutants. Nothing under ``src/`` is touched. Score: killed (and timed out) over the mutants not judged
equivalent; the functions mutmut leaves alone (decorated ones: ``unreached`` in ``tests/mutation.yaml``, kept true by
``tests/test_mutation_reach.py``) are listed beside it. Exit code 1 if a module scores below ``--min-score`` (default 0:
report only).
"""

from __future__ import annotations

import argparse
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import yaml

REPO = Path(__file__).resolve().parents[1]
CONFIG = REPO / "tests" / "mutation.yaml"
KILLED = {"killed", "timeout"}


def _results(folder: Path) -> dict[str, str]:
    listed = subprocess.run(["mutmut", "results", "--all", "true"], cwd=folder, capture_output=True, text=True,
                            check=True).stdout
    return dict(m.groups() for m in re.finditer(r"^\s*(\S+): (.+)$", listed, re.MULTILINE))


def run_module(module: str, entry: dict) -> tuple[int, int, list[tuple[str, str, str]]]:
    """Mutate ``module`` (``<package>/<path>``) and run its tests: (killed, counted, survivors as (name, status,
    reason or "")) with the mutants judged equivalent not counted."""
    package = module.split("/")[0]
    source = REPO / "src" / package
    with tempfile.TemporaryDirectory(prefix="rampgame-mutation-") as tmp:
        folder = Path(tmp)
        shutil.copytree(source / package, folder / package, ignore=shutil.ignore_patterns("__pycache__"))
        shutil.copytree(source / "test", folder / "test", ignore=shutil.ignore_patterns("__pycache__"))
        (folder / "pyproject.toml").write_text(
            "[tool.mutmut]\n"
            f'source_paths = ["{package}"]\n'
            f'only_mutate = ["{module}"]\n'
            f"pytest_add_cli_args_test_selection = {list(entry['tests'])!r}\n".replace("'", '"')
            + 'pytest_add_cli_args = ["-p", "no:cacheprovider"]\n')
        subprocess.run(["mutmut", "run"], cwd=folder, check=True, stdout=subprocess.DEVNULL)
        results = _results(folder)
        equivalent = entry.get("equivalent") or {}
        survivors = [(name, status, equivalent.get(name.split(".")[-1], ""))
                     for name, status in sorted(results.items()) if status not in KILLED]
        diffs = {name: subprocess.run(["mutmut", "show", name], cwd=folder, capture_output=True,
                                      text=True).stdout for name, _, _ in survivors}
    stale = sorted(set(equivalent) - {name.split(".")[-1] for name in results})
    if stale:
        print(f"  tests/mutation.yaml lists mutants {module} no longer has (re-judge them): {', '.join(stale)}")
    killed = sum(status in KILLED for status in results.values())
    counted = len(results) - sum(1 for _, _, reason in survivors if reason)
    for name, status, reason in survivors:
        print(f"  {status}: {name}" + (f"  [equivalent: {reason}]" if reason else ""))
        print("\n".join("    " + line for line in diffs[name].splitlines() if line.startswith(("+", "-"))
                        and not line.startswith(("+++", "---"))))
    return killed, counted, survivors


def main() -> int:
    """Entry point of scripts/mutation.sh."""
    config = yaml.safe_load(CONFIG.read_text())["modules"]
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("modules", nargs="+", help=f"modules of {CONFIG.relative_to(REPO)} ({', '.join(config)}), "
                        "or all")
    parser.add_argument("--min-score", type=float, default=0.0, help="fail below this score, 0-1 (default 0)")
    args = parser.parse_args()
    modules = list(config) if args.modules == ["all"] else args.modules
    unknown = [m for m in modules if m not in config]
    if unknown:
        parser.error(f"no entry in {CONFIG.relative_to(REPO)} for {', '.join(unknown)}; known: {', '.join(config)}")
    rows, failed = [], False
    for module in modules:
        print(f"{module}:", flush=True)
        killed, counted, survivors = run_module(module, config[module])
        score = killed / counted if counted else 1.0
        failed |= score < args.min_score
        unreached = config[module].get("unreached") or {}
        for name, reason in unreached.items():
            print(f"  not mutated: {name} [{reason}]")
        rows.append(f"| `{module}` | {killed + len(survivors)} | {killed} | "
                    f"{sum(1 for s in survivors if s[2])} | {score:.0%} | {len(unreached)} |")
    print("\n| module | mutants | killed | equivalent | score | functions not mutated (decorated) |\n"
          "|---|---|---|---|---|---|\n" + "\n".join(rows))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
