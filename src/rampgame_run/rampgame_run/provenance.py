"""What made a result: the software versions a run's numbers depend on and the project's own commit."""

from __future__ import annotations

import functools
import importlib.metadata
import subprocess
import sys
from pathlib import Path

VERSIONED = ("ros-jazzy-rclpy", "libsumo", "numpy", "numba", "rosbags")


def software_versions() -> dict[str, str]:
    """Versions that results depend on."""
    versions = {n: importlib.metadata.version(n) for n in VERSIONED}
    from sumo_bridge.simulation import sumo_version  # SUMO only where a run needs it (not rampgame analyze)

    versions["eclipse-sumo"] = sumo_version()
    versions["python"] = sys.version.split()[0]
    return versions


@functools.cache
def code_revision(source: Path = Path(__file__)) -> dict[str, str | bool | None]:
    """The project's commit that ``source`` belongs to and whether tracked files differ from it
    (``{"commit": None, "dirty": None}`` outside a git checkout, as in the Docker image).

    The installed packages are symlinks into ``src/`` (colcon's ``--symlink-install``), so the file is resolved
    to the checkout first. Untracked files (the outputs of runs in progress) do not make the tree dirty."""
    folder = source.resolve().parent

    def git(*args: str) -> str | None:
        try:
            done = subprocess.run(["git", "-C", str(folder), *args], capture_output=True, text=True, timeout=30)
        except (OSError, subprocess.TimeoutExpired):
            return None
        return done.stdout.strip() if done.returncode == 0 else None

    commit = git("rev-parse", "HEAD")
    if commit is None:
        return {"commit": None, "dirty": None}
    status = git("status", "--porcelain", "--untracked-files=no")
    return {"commit": commit, "dirty": None if status is None else bool(status)}
