"""The bootstrapped workspace: installed executables start, the bootstrap is idempotent."""

from __future__ import annotations

import ast
import json
import os
import subprocess
from pathlib import Path

import pytest

from conftest import REPO

PACKAGES = ["rampgame_wire", "rampgame_cav", "sumo_bridge", "rampgame_run", "rampgame_experiments", "rampgame_learning",
            "rampgame_bringup"]


def _declared_executables() -> list[tuple[str, str]]:
    """(package, executable) for every console script declared in a package's setup.py."""
    found = []
    for package in PACKAGES:
        tree = ast.parse((REPO / "src" / package / "setup.py").read_text())
        for node in ast.walk(tree):
            if isinstance(node, ast.Dict):
                for key, value in zip(node.keys, node.values):
                    if isinstance(key, ast.Constant) and key.value == "console_scripts":
                        for item in value.elts:
                            found.append((package, item.value.split("=")[0].strip()))
    return found


EXECUTABLES = _declared_executables()


def test_some_executables_are_declared():
    assert ("rampgame_bringup", "rampgame") in EXECUTABLES


@pytest.mark.parametrize("package,executable", EXECUTABLES, ids=lambda v: str(v))
def test_installed_executable_starts_with_help(package, executable):
    path = REPO / "ros_ws" / "install" / package / "lib" / package / executable
    assert path.is_file() and os.access(path, os.X_OK), f"{path} not installed"
    result = subprocess.run([str(path), "--help"], capture_output=True, text=True, timeout=60)
    assert result.returncode == 0, result.stderr
    assert "usage" in (result.stdout + result.stderr).lower()


def _tree_state(root: Path) -> dict[str, tuple[int, int]]:
    return {str(p.relative_to(root)): (p.stat().st_mtime_ns, p.stat().st_size)
            for p in root.rglob("*") if p.is_file() and not p.is_symlink()}


def test_bootstrap_is_idempotent():
    install = REPO / "ros_ws" / "install"
    before = _tree_state(install)
    result = subprocess.run([str(REPO / "scripts" / "bootstrap.sh")], capture_output=True, text=True,
                            timeout=600)
    assert result.returncode == 0, result.stderr
    assert "requirements up to date" in result.stderr
    assert "ros_ws up to date" in result.stderr
    assert "per-step kernels up to date" in result.stderr
    assert _tree_state(install) == before


def test_workspace_imports_in_a_clean_interpreter():
    code = "import rclpy, libsumo; from rampgame_msgs.msg import *; print(libsumo.getVersion()[1])"
    result = subprocess.run(["python", "-c", code], capture_output=True, text=True, timeout=60)
    assert result.returncode == 0, result.stderr
    assert "SUMO 1.28.0" in result.stdout


def test_env_sourced_by_a_relative_path_works_from_any_folder(tmp_path):
    # source by a relative path, then leave the checkout: rampgame (on PATH) and rampgame_exec still work,
    # and the graph finds the installed executables of the workspace (its ament prefixes), not the checkout
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    script = (f"cd {REPO.parent} && source ./{REPO.name}/scripts/env.sh && cd {elsewhere} && "
              "rampgame --help >/dev/null && rampgame_exec rampgame_bringup rampgame smoke --help >/dev/null && "
              "echo shell-still-open && env -u RAMPGAME_REPO python -c "
              "'from rampgame_run.graph import executable; print(*executable(\"sumo_bridge\", \"sumo_bridge\"))'")
    result = subprocess.run(["bash", "-c", script], capture_output=True, text=True, timeout=120,
                            env={k: v for k, v in os.environ.items() if k != "RAMPGAME_REPO"})
    assert result.returncode == 0, result.stderr
    lines = result.stdout.split()
    assert lines[0] == "shell-still-open"  # rampgame_exec runs as a child: the calling shell goes on
    assert lines[1] == str(REPO / "ros_ws" / "install" / "sumo_bridge" / "lib" / "sumo_bridge" / "sumo_bridge")


@pytest.mark.slow
@pytest.mark.parametrize("mode_arguments, mode", [((), "ros"), (("--mode", "direct"), "direct"),
                                                  (("--mode=direct",), "direct")])
def test_the_main_job_runs_in_the_mode_asked_for(tmp_path, mode_arguments, mode):
    # README: scripts/run.sh runs the composed graph; `scripts/run.sh --seeds 1,2,3,4,5 --mode direct` the same grid
    # in direct mode (the main job's own --graph composed must not make that bad input)
    out = tmp_path / "sweep"
    result = subprocess.run([str(REPO / "scripts" / "run.sh"), *mode_arguments, "--demands", "1400",
                             "--penetrations", "0", "--duration", "10", "--jobs", "1", "--out", str(out)],
                            capture_output=True, text=True, timeout=600)
    assert result.returncode == 0, result.stderr[-2000:]
    run = out / "runs" / "d1400_p0_s1"
    assert json.loads((run / "metrics.json").read_text())["mode"] == mode
    graph = run / "graph.json"
    assert (json.loads(graph.read_text())["composed"] is True) if mode == "ros" else not graph.exists()
