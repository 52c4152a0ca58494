"""The Docker image's Python packages: requirements.lock less what the image takes from its ROS distribution.

The stock ROS 2 Jazzy image brings ROS itself and its build tools as apt packages; everything else the project
pins (SUMO, numpy, rosbags, matplotlib, SALib, Dask, PettingZoo, the test tools ...) is installed from the lock,
at the lock's versions, so the image runs what a bootstrapped checkout runs and never a second list.
Usage (in docker/Dockerfile): ``python3 docker/image_requirements.py requirements.lock > image.txt``.
"""

from __future__ import annotations

import re
import sys
from pathlib import Path

# what the ROS image has from apt: the ROS packages (PyPI's ros-jazzy-* wheels install as ros-*), colcon, and
# the Python tooling of ROS's build (rosidl's and colcon's own dependencies) and the CMake it builds with
FROM_APT_PREFIXES = ("ros-", "colcon-")
FROM_APT = frozenset({"catkin-pkg", "empy", "lark-parser", "cmake", "setuptools", "notify2", "distlib",
                      "argcomplete", "lazy-importer"})


def name_of(requirement: str) -> str:
    """A requirement's normalised project name (PEP 503)."""
    return re.sub(r"[-_.]+", "-", re.split(r"[\s=<>!~;\[]", requirement.strip(), maxsplit=1)[0]).lower()


def from_apt(name: str) -> bool:
    """Whether the image takes the package from its ROS distribution rather than from the lock."""
    return name.startswith(FROM_APT_PREFIXES) or name in FROM_APT


def image_requirements(lock: str) -> list[str]:
    """The lock's pinned lines the image installs with pip."""
    lines = [line.strip() for line in lock.splitlines()]
    return [line for line in lines if line and not line.startswith("#") and not from_apt(name_of(line))]


if __name__ == "__main__":
    print("\n".join(image_requirements(Path(sys.argv[1]).read_text())))
