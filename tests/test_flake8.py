"""The tree passes ament_flake8 (ROS 2's flake8 settings) at this project's 120-column lines."""

from __future__ import annotations

from pathlib import Path

from ament_flake8.main import main_with_errors

REPO = Path(__file__).resolve().parents[1]
LINTED = ("src", "tests", "benchmarks", "docs", "scripts", "examples")


def test_the_tree_passes_ament_flake8():
    rc, errors = main_with_errors(argv=["--linelength", "120", *(str(REPO / d) for d in LINTED)])
    assert rc == 0, "\n".join(errors)
