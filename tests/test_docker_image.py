"""The Docker image's Python packages come from requirements.lock: every package the lock pins is installed by
the Dockerfile, but for what the ROS image has from apt, and that is only ROS, colcon and their own tooling (the
image cannot be built on these machines: no Docker engine; README.md)."""

from __future__ import annotations

import importlib.metadata
import importlib.util
import re

from conftest import REPO

SPEC = importlib.util.spec_from_file_location("image_requirements", REPO / "docker" / "image_requirements.py")
image = importlib.util.module_from_spec(SPEC)
SPEC.loader.exec_module(image)
LOCK = (REPO / "requirements.lock").read_text()


def _pinned() -> dict[str, str]:
    return {image.name_of(line): line.strip() for line in LOCK.splitlines()
            if line.strip() and not line.startswith("#")}


def _required_by_ros() -> set[str]:
    """Every installed distribution that a ROS or colcon distribution needs, transitively (its metadata)."""
    dists = {image.name_of(d.metadata["Name"]): d for d in importlib.metadata.distributions()}
    stack = [name for name in dists if name.startswith(image.FROM_APT_PREFIXES)]
    seen: set[str] = set()
    while stack:
        name = stack.pop()
        if name in seen or name not in dists:
            continue
        seen.add(name)
        stack.extend(image.name_of(r) for r in dists[name].requires or () if "extra ==" not in r)
    return seen


def test_the_image_installs_every_package_the_lock_pins_but_what_ros_brings_from_apt():
    installed = {image.name_of(line) for line in image.image_requirements(LOCK)}
    pinned = _pinned()
    missing = [line for name, line in pinned.items() if name not in installed and not image.from_apt(name)]
    assert not missing
    for name in ("eclipse-sumo", "libsumo", "numpy", "numba", "rosbags", "matplotlib", "salib", "dask", "distributed",
                 "pettingzoo", "gymnasium", "pytest", "hypothesis"):
        assert name in installed, name
    # what is left to apt is ROS and its build's own tooling: a name no ROS or colcon distribution needs is not
    left_to_apt = {name for name in pinned if image.from_apt(name)}
    ros_side = _required_by_ros() | {"cmake"}  # and the CMake that colcon builds with, the distribution's
    assert not {name for name in left_to_apt if not name.startswith(image.FROM_APT_PREFIXES)} - ros_side
    assert image.FROM_APT <= set(pinned)  # no stale name


def test_the_dockerfile_pins_nothing_by_hand_and_installs_the_lock_through_the_filter():
    dockerfile = (REPO / "docker" / "Dockerfile").read_text()
    assert "image_requirements.py" in dockerfile and "requirements.lock" in dockerfile
    assert not re.search(r"[A-Za-z0-9_.-]+==\d", dockerfile)  # no second list of versions
