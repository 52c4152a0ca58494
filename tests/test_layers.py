"""The layers say what they are: the import rules of docs/architecture.md, read from its table, and no cycle;
its package table names every module.

The import graph is read from the sources (every ``import`` and ``from ... import``, also inside functions:
a late import is still a dependency) of src/'s packages, benchmarks/ and examples/, so a violation fails here
before it reaches a machine without ROS. Each rule of the table is also broken by hand, to show it would fail.
"""

from __future__ import annotations

import ast
import re
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

import pytest

from conftest import REPO

SRC = REPO / "src"
RULES_DOC = REPO / "docs" / "architecture.md"
EVERY_MODULE = "*"


def _modules() -> dict[str, Path]:
    """Module name -> source: src/'s packages (``pkg.module``), benchmarks/ and examples/ (``benchmarks.name``)."""
    modules = {}
    for package in SRC.iterdir():
        root = package / package.name
        for path in root.rglob("*.py") if root.is_dir() else ():
            parts = path.relative_to(package).with_suffix("").parts
            modules[".".join(parts[:-1] if parts[-1] == "__init__" else parts)] = path
    for folder in ("benchmarks", "examples"):
        modules.update({f"{folder}.{path.stem}": path for path in (REPO / folder).glob("*.py")})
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


IMPORTS = {module: _imports(path) for module, path in MODULES.items()}


def _project_edges() -> dict[str, set[str]]:
    """Module -> the project modules it imports (a package's ``__init__`` counts as the package)."""
    return {module: {name for name in IMPORTS[module] if name in MODULES and name != module} for module in MODULES}


def _within(name: str, patterns: tuple[str, ...]) -> bool:
    return any(p == EVERY_MODULE or name == p or name.startswith(p + ".") for p in patterns)


@dataclass(frozen=True)
class Rule:
    """One row of docs/architecture.md's import rules."""

    name: str
    modules: tuple[str, ...]
    excepted: tuple[str, ...]
    kind: str  # "only" (the standard library, ``imports`` and the row's modules) or "never" (not ``imports``)
    imports: tuple[str, ...]

    def applies_to(self, module: str) -> bool:
        return _within(module, self.modules) and not _within(module, self.excepted)

    def allows(self, name: str) -> bool:
        if self.kind == "never":
            return not _within(name, self.imports)
        top = name.split(".")[0]
        return top in sys.stdlib_module_names or top == "__future__" or _within(name, self.imports + self.modules)

    def breaches(self, imports: dict[str, set[str]]) -> list[str]:
        """Each ``module imports name`` that breaks this rule."""
        return [f"{self.name}: {module} imports {name}" for module in sorted(imports) if self.applies_to(module)
                for name in sorted(imports[module]) if not self.allows(name)]


def read_rules(text: str) -> list[Rule]:
    """The rows between the ``import rules`` markers of docs/architecture.md."""
    table = text.split("<!-- import rules: begin -->")[1].split("<!-- import rules: end -->")[0]
    rules = []
    for line in table.strip().splitlines()[2:]:  # the header and its rule
        name, modules, excepted, kind, imports = (cell.strip() for cell in line.strip().strip("|").split("|"))
        names = [tuple(re.findall(r"`([^`]+)`", cell)) for cell in (modules, excepted, imports)]
        if kind not in ("only", "never") or not names[0]:
            raise ValueError(f"malformed import rule: {line}")
        rules.append(Rule(name, names[0], names[1], kind, names[2]))
    return rules


RULES = read_rules(RULES_DOC.read_text())


def test_the_project_has_its_packages_modules_and_its_rules():
    assert {"rampgame_cav.strategy.game_theory", "sumo_bridge.lockstep", "rampgame_fuel.movestar",
            "rampgame_observers.recorder_node", "rampgame_run.graph", "benchmarks.bench_direct",
            "examples.my_strategy"} <= set(MODULES)
    assert len(RULES) >= 12
    for rule in RULES:  # every module a rule names exists (a renamed module cannot leave a rule that binds nothing)
        assert all(p == EVERY_MODULE or any(_within(m, (p,)) for m in MODULES)
                   for p in rule.modules + rule.excepted), rule.name


@pytest.mark.parametrize("rule", RULES, ids=lambda r: r.name)
def test_the_code_keeps_the_rule(rule):
    breaches = rule.breaches(IMPORTS)
    assert not breaches, "\n".join(breaches)


@pytest.mark.parametrize("rule", RULES, ids=lambda r: r.name)
def test_a_module_made_to_break_the_rule_fails_it(rule):
    # a temporary module inside the rule's first modules (or any module, for "every module"), importing across
    # its line: a name the rule forbids, or for an "only" rule, ROS itself
    inside = "rampgame_cav.violation" if rule.modules[0] == EVERY_MODULE else f"{rule.modules[0]}.violation"
    assert rule.applies_to(inside), rule.name
    crossing = rule.imports[0] if rule.kind == "never" else "rclpy.node"
    assert rule.breaches({inside: {crossing}}) == [f"{rule.name}: {inside} imports {crossing}"]
    assert rule.breaches({inside: {"math", "__future__"}}) == []  # the standard library is never a breach


def test_a_malformed_rule_is_an_error():
    with pytest.raises(ValueError, match="malformed import rule"):
        read_rules("<!-- import rules: begin -->\n| a | b | c | d | e |\n|---|\n| x | `m` | | sometimes | `y` |\n"
                   "<!-- import rules: end -->")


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


PACKAGE_ROW = re.compile(r"^\| `(\w+)` \| (.*) \|$", re.M)


def undocumented_modules(document: str, src: Path) -> list[str]:
    """The modules (and subpackages) of each package that its row of the document's package table does not name."""
    rows = {m.group(1): m.group(2) for m in PACKAGE_ROW.finditer(document)}
    missing = []
    for package in sorted(p for p in src.iterdir() if (p / "package.xml").is_file() and (p / p.name).is_dir()):
        code = package / package.name
        names = [p.name for p in code.glob("*.py") if p.name != "__init__.py"]
        names += [f"{p.name}/" for p in code.iterdir() if (p / "__init__.py").is_file()]
        missing += [f"{package.name}: {name}" for name in sorted(names)
                    if f"`{name}" not in rows.get(package.name, "") and f"`{name.rstrip('/')}`" not in
                    rows.get(package.name, "")]
    return missing


def test_the_package_table_names_every_module():
    assert undocumented_modules(RULES_DOC.read_text(), REPO / "src") == []


def test_a_module_missing_from_the_package_table_is_named(tmp_path):
    package = tmp_path / "src" / "demo_pkg"
    (package / "demo_pkg").mkdir(parents=True)
    (package / "package.xml").write_text("<package/>")
    (package / "demo_pkg" / "told.py").write_text("")
    (package / "demo_pkg" / "untold.py").write_text("")
    document = "| package | responsibility |\n| --- | --- |\n| `demo_pkg` | `told.py` (a job) |\n"
    assert undocumented_modules(document, tmp_path / "src") == ["demo_pkg: untold.py"]
