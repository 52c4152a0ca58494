"""A training's checkpoint: what it keeps, which settings it holds a resumed training to, and bad files refused."""

from __future__ import annotations

import pickle

import pytest

from rampgame_learning.checkpoint import Checkpoint

SETTINGS = {"seed": 1, "population": 8, "generations": 10, "sigma": 0.05}


def test_a_saved_state_comes_back_with_its_settings_and_only_the_last_save_is_kept(tmp_path):
    path = tmp_path / "two" / "deep" / "m.checkpoint.pkl"
    checkpoint = Checkpoint(path, SETTINGS)
    assert checkpoint.load() is None  # nothing saved yet: a fresh training
    checkpoint.save(clone="c")
    checkpoint.save(clone="c", history=[{"generation": 0}])
    assert checkpoint.load() == {"clone": "c", "history": [{"generation": 0}], "settings": SETTINGS}
    assert [p.name for p in path.parent.iterdir()] == ["m.checkpoint.pkl"]  # no partial file left


def test_more_generations_continue_a_training_and_any_other_setting_is_refused_by_name(tmp_path):
    path = tmp_path / "m.checkpoint.pkl"
    Checkpoint(path, SETTINGS).save(clone="c")
    assert Checkpoint(path, {**SETTINGS, "generations": 20}).load()["clone"] == "c"
    with pytest.raises(ValueError, match=r"other settings \(population: 8 there, 9 here\); use those settings to "
                                         r"resume it, or remove it to start over"):
        Checkpoint(path, {**SETTINGS, "population": 9}).load()
    with pytest.raises(ValueError, match=r"other settings \(hidden: None there, \[4\] here; seed: 1 there, None "):
        Checkpoint(path, {**{k: v for k, v in SETTINGS.items() if k != "seed"}, "hidden": [4]}).load()


@pytest.mark.parametrize("content", [b"", b"not a pickle", pickle.dumps(["a list"]), pickle.dumps({"clone": 1})])
def test_a_file_that_is_no_checkpoint_is_refused_with_the_way_out(tmp_path, content):
    path = tmp_path / "m.checkpoint.pkl"
    path.write_bytes(content)
    with pytest.raises(ValueError, match="is not a training checkpoint .*remove it to start over"):
        Checkpoint(path, SETTINGS).load()
