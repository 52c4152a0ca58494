"""Every package's package.xml declares what its code imports, and nothing it does not: read from both.

An import of a ROS package (one in the ament index, or launch / launch_ros, which only the Docker image's ROS
install has: the launch-file path) or of a package of this project is an ``exec_depend`` of that name; a Python
library is its rosdep key (rosdistro's ``rosdep/python.yaml``) where one exists, and otherwise a version pinned in
requirements.lock, which the bootstrap installs. A package's ``test/`` folder may import ``pytest`` (its
``test_depend``); the tests under ``tests/`` are the workspace's, not a package's.
"""

from __future__ import annotations

import ast
import re
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from conftest import REPO

SRC = REPO / "src"
ROSDEP_KEYS = {"numpy": "python3-numpy", "yaml": "python3-yaml", "matplotlib": "python3-matplotlib",
               "scipy": "python3-scipy", "numba": "python3-numba", "sklearn": "python3-sklearn",
               "gymnasium": "python3-gymnasium-pip", "rosbags": "python3-rosbags-pip", "pytest": "python3-pytest"}
# imported Python distributions rosdep has no key for: import name -> the distribution requirements.lock pins
NO_ROSDEP_KEY = {"SALib": "SALib", "distributed": "distributed", "pettingzoo": "pettingzoo", "cma": "cma",
                 "threadpoolctl": "threadpoolctl", "libsumo": "libsumo", "sumo": "eclipse-sumo", "sumolib": "sumolib",
                 "traci": "traci", "markdown_it": "markdown-it-py", "selenium": "selenium"}
ROS_ONLY_IN_DOCKER = {"launch", "launch_ros"}
# declared for what no Python import shows: the message package's generated code at run time
RUNTIME_ONLY = {"rampgame_msgs": {"rosidl_default_runtime", "std_msgs"}}


def _top_level_imports(paths: list[Path]) -> set[str]:
    names = set()
    for path in paths:
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Import):
                names.update(alias.name.split(".")[0] for alias in node.names)
            elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
                names.add(node.module.split(".")[0])
    return names - set(sys.stdlib_module_names) - {"__future__"}


def _declared(manifest: Path, tags: tuple[str, ...]) -> set[str]:
    root = ET.parse(manifest).getroot()
    return {element.text.strip() for tag in tags for element in root.iter(tag)}


def _pinned() -> set[str]:
    lines = (REPO / "requirements.lock").read_text().splitlines()
    return {re.split(r"[=\[<> ]", line, maxsplit=1)[0].lower() for line in lines if line and not line.startswith("#")}


def _ros_packages() -> set[str]:
    from ament_index_python import get_packages_with_prefixes

    return set(get_packages_with_prefixes()) | ROS_ONLY_IN_DOCKER | {p.name for p in SRC.iterdir() if p.is_dir()}


def manifest_errors(package: Path, ros_packages: set[str], pinned: set[str]) -> list[str]:
    """What ``package``'s package.xml leaves out of what its code imports, or declares beyond it."""
    code = [*(package / package.name).rglob("*.py"), *(package / "launch").rglob("*.py")]  # not setup.py: the build
    tests = list((package / "test").rglob("*.py"))
    needed, errors = set(), []
    for name in sorted(_top_level_imports(code) - {package.name}):
        if name in ros_packages:
            needed.add(name)
        elif name in ROSDEP_KEYS:
            needed.add(ROSDEP_KEYS[name])
        elif name in NO_ROSDEP_KEY:
            if NO_ROSDEP_KEY[name].lower() not in pinned:
                errors.append(f"{package.name} imports {name}: {NO_ROSDEP_KEY[name]} is not pinned in "
                              "requirements.lock")
        else:
            errors.append(f"{package.name} imports {name}, which this test cannot map to a dependency")
    declared = _declared(package / "package.xml", ("depend", "exec_depend", "build_export_depend"))
    errors += [f"{package.name}: package.xml lacks <exec_depend>{name}</exec_depend>"
               for name in sorted(needed - declared)]
    extra = declared - needed - RUNTIME_ONLY.get(package.name, set())
    errors += [f"{package.name}: package.xml declares {name}, which its code does not import" for name in sorted(extra)]
    test_needed = {ROSDEP_KEYS[n] for n in _top_level_imports(tests) if n in ROSDEP_KEYS} - needed
    test_declared = _declared(package / "package.xml", ("test_depend",))
    errors += [f"{package.name}: package.xml lacks <test_depend>{name}</test_depend>"
               for name in sorted(test_needed - test_declared)]
    return errors


PACKAGES = sorted(p for p in SRC.iterdir() if (p / "package.xml").is_file())


@pytest.mark.parametrize("package", PACKAGES, ids=lambda p: p.name)
def test_the_manifest_declares_what_the_code_imports(package):
    assert manifest_errors(package, _ros_packages(), _pinned()) == []


def test_an_import_without_its_dependency_fails(tmp_path):
    package = tmp_path / "demo_pkg"
    (package / "demo_pkg").mkdir(parents=True)
    (package / "demo_pkg" / "__init__.py").write_text("import numpy\nfrom scipy import stats\nimport rclpy\n"
                                                      "import libsumo\nimport mystery\n")
    (package / "package.xml").write_text("<package format='3'><name>demo_pkg</name>"
                                         "<exec_depend>python3-numpy</exec_depend>"
                                         "<exec_depend>std_msgs</exec_depend></package>")
    errors = manifest_errors(package, {"rclpy", "std_msgs"}, {"numpy"})
    assert errors == ["demo_pkg imports libsumo: libsumo is not pinned in requirements.lock",
                      "demo_pkg imports mystery, which this test cannot map to a dependency",
                      "demo_pkg: package.xml lacks <exec_depend>python3-scipy</exec_depend>",
                      "demo_pkg: package.xml lacks <exec_depend>rclpy</exec_depend>",
                      "demo_pkg: package.xml declares std_msgs, which its code does not import"]
