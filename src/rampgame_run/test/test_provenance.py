"""A run names the code that made it: the commit and whether tracked files differed from it."""

from __future__ import annotations

import subprocess
from pathlib import Path

from rampgame_run.provenance import code_revision

GIT = ["git", "-c", "user.name=t", "-c", "user.email=t@t", "-c", "init.defaultBranch=main"]


def _repo_with_a_module(tmp_path: Path) -> Path:
    subprocess.run([*GIT, "init", "-q", str(tmp_path)], check=True)
    module = tmp_path / "pkg" / "module.py"
    module.parent.mkdir()
    module.write_text("x = 1\n")
    subprocess.run([*GIT, "-C", str(tmp_path), "add", "-A"], check=True)
    subprocess.run([*GIT, "-C", str(tmp_path), "commit", "-qm", "one"], check=True)
    return module


def test_a_clean_checkout_gives_its_commit_and_not_dirty(tmp_path):
    module = _repo_with_a_module(tmp_path)
    head = subprocess.run(["git", "-C", str(tmp_path), "rev-parse", "HEAD"], capture_output=True, text=True,
                          check=True).stdout.strip()
    code_revision.cache_clear()
    assert code_revision(module) == {"commit": head, "dirty": False}
    # a run's outputs (untracked files) beside the code do not make it dirty
    (tmp_path / "results.csv").write_text("a\n")
    code_revision.cache_clear()
    assert code_revision(module)["dirty"] is False


def test_a_changed_tracked_file_is_dirty_and_a_symlink_is_followed_to_its_checkout(tmp_path):
    module = _repo_with_a_module(tmp_path / "repo")
    module.write_text("x = 2\n")
    installed = tmp_path / "install" / "module.py"  # as colcon's --symlink-install lays it out
    installed.parent.mkdir()
    installed.symlink_to(module)
    code_revision.cache_clear()
    found = code_revision(installed)
    assert found["dirty"] is True and len(found["commit"]) == 40


def test_outside_a_checkout_there_is_no_commit(tmp_path):
    lone = tmp_path / "module.py"
    lone.write_text("x = 1\n")
    code_revision.cache_clear()
    assert code_revision(lone) == {"commit": None, "dirty": None}
