"""The layers say what they are: no import cycle, pure layers free of ROS and SUMO, analysis without SUMO.

The import graph is read from the sources (every ``import`` and ``from ... import``, also inside functions:
a late import is still a dependency), so a violation fails here before it reaches a machine without ROS.
"""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import pytest

from conftest import REPO

SRC = REPO / "src"
# what must run without ROS and without SUMO: the strategy, the lockstep policy of both sides, the records,
# the enums, the configurations, the partitions and the fuel model
PURE = ("rampgame_cav.strategy", "rampgame_cav.lockstep", "sumo_bridge.lockstep", "rampgame_wire.records",
        "rampgame_wire.enums", "rampgame_wire.partitions", "rampgame_wire.config", "rampgame_fuel")
FORBIDDEN = ("rclpy", "libsumo", "traci", "sumolib", "sumo_bridge", "rampgame_msgs")


def _modules() -> dict[str, Path]:
    modules = {}
    for package in SRC.iterdir():
        root = package / package.name
        for path in root.rglob("*.py") if root.is_dir() else ():
            parts = path.relative_to(package).with_suffix("").parts
            modules[".".join(parts[:-1] if parts[-1] == "__init__" else parts)] = path
    return modules


MODULES = _modules()


def _imports(path: Path) -> set[str]:
    """Every module name ``path`` imports (absolute names, as written)."""
    names = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            names.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            names.add(node.module)
            names.update(f"{node.module}.{alias.name}" for alias in node.names)
    return names


def _project_edges() -> dict[str, set[str]]:
    """Module -> the project modules it imports (a package's ``__init__`` counts as the package)."""
    return {module: {name for name in _imports(path) if name in MODULES and name != module}
            for module, path in MODULES.items()}


def test_the_project_has_its_packages_modules():
    assert {"rampgame_cav.strategy.game_theory", "sumo_bridge.lockstep", "rampgame_fuel.movestar",
            "rampgame_observers.recorder_node", "rampgame_run.graph"} <= set(MODULES)


# What each package may not import, by job (docs/architecture.md): the nodes and what they stand on know nothing of
# runs, experiments, learning or the command; one run knows nothing of what is made of runs; the experiments and
# the learning bench stand side by side on runs; the command (rampgame_bringup) is imported by nobody.
HARNESS = ("rampgame_run", "rampgame_experiments", "rampgame_learning", "rampgame_bringup")
NEVER_IMPORTS = {
    **{package: HARNESS for package in ("rampgame_wire", "rampgame_fuel", "sumo_bridge", "rampgame_cav",
                                        "rampgame_observers")},
    "rampgame_run": ("rampgame_experiments", "rampgame_learning", "rampgame_bringup"),
    "rampgame_experiments": ("rampgame_learning", "rampgame_bringup"),
    "rampgame_learning": ("rampgame_experiments", "rampgame_bringup"),
}


@pytest.mark.parametrize("package", sorted(NEVER_IMPORTS))
def test_a_package_imports_nothing_above_its_job(package):
    offenders = [f"{module} imports {name}" for module, path in MODULES.items()
                 if module.split(".")[0] == package
                 for name in sorted(_imports(path)) if name.split(".")[0] in NEVER_IMPORTS[package]]
    assert not offenders, "\n".join(offenders)
    assert {m.split(".")[0] for m in MODULES} >= set(NEVER_IMPORTS)  # every package of the rules exists


def test_the_bringup_is_how_the_system_starts_and_holds_no_library_code():
    # the rampgame command (a parser over each package's subcommands) and the launch file: nothing else
    assert {m for m in MODULES if m.startswith("rampgame_bringup")} == {"rampgame_bringup", "rampgame_bringup.cli"}
    assert len(MODULES["rampgame_bringup.cli"].read_text().splitlines()) < 80


def test_no_import_cycle_among_the_projects_modules():
    edges = _project_edges()
    state: dict[str, int] = {}  # 1: on the path, 2: done
    cycles = []

    def visit(module: str, path: list[str]) -> None:
        state[module] = 1
        for target in sorted(edges[module]):
            if state.get(target) == 1:
                cycles.append(path[path.index(target):] + [target] if target in path else [module, target])
            elif target not in state:
                visit(target, path + [target])
        state[module] = 2

    for module in sorted(edges):
        if module not in state:
            visit(module, [module])
    # a package's __init__ importing its own modules is not a cycle of design
    real = [c for c in cycles if not all(m == c[0] or m.startswith(c[0] + ".") or c[0].startswith(m + ".")
                                         for m in c)]
    assert not real, "\n".join(" -> ".join(c) for c in real)


def _reachable(start: str, edges: dict[str, set[str]]) -> set[str]:
    seen, todo = set(), [start]
    while todo:
        module = todo.pop()
        if module in seen:
            continue
        seen.add(module)
        todo.extend(edges.get(module, ()))
        # importing a.b.c runs a/__init__ and a/b/__init__ first
        parts = module.split(".")
        todo.extend(".".join(parts[:i]) for i in range(1, len(parts)) if ".".join(parts[:i]) in MODULES)
    return seen


@pytest.mark.parametrize("layer", PURE)
def test_a_pure_layer_imports_neither_ros_nor_sumo_even_indirectly(layer):
    edges = _project_edges()
    starts = [m for m in MODULES if m == layer or m.startswith(layer + ".")]
    assert starts, layer
    offenders = []
    for start in starts:
        for module in _reachable(start, edges):
            bad = sorted(name for name in _imports(MODULES[module])
                         if name.split(".")[0] in FORBIDDEN and not name.startswith(layer))
            offenders += [f"{start} -> {module} imports {name}" for name in bad]
    assert not offenders, "\n".join(offenders)


def test_a_bag_is_analysed_without_sumo_installed(tmp_path):
    # every SUMO module made unimportable in a fresh interpreter: rampgame analyze still gives the metrics
    from test_recorder import _bag

    bag = _bag(tmp_path / "bag", scenario_last=False)
    code = ("import sys, importlib.abc\n"
            "class NoSumo(importlib.abc.MetaPathFinder):\n"
            "    def find_spec(self, name, path=None, target=None):\n"
            "        if name.split('.')[0] in ('libsumo', 'traci', 'sumolib', 'sumo'):\n"
            "            raise ImportError(f'{name} is not installed here')\n"
            "sys.meta_path.insert(0, NoSumo())\n"
            "from rampgame_bringup.cli import main\n"
            f"sys.exit(main(['analyze', {str(bag)!r}]))\n")
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    assert '"avg_speed_mps": 10.0' in result.stdout
