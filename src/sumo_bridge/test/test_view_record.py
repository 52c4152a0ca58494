"""The live view's record: kept steps, classes, roles and games, by hand."""

from __future__ import annotations

import json
from types import SimpleNamespace

import numpy as np
import pytest

from rampgame_wire.enums import ROLE_FALLBACK, GameType, Role
from rampgame_wire.records import Command
from sumo_bridge.view_record import (CLASS_CAV, CLASS_HUMAN, CLASS_LEGACY, QUANTUM, ViewRecorder, as_stored,
                                     read_view, view_every)

ROAD = {"lanes": [{"id": "a_0", "kind": "mainline", "width": 3.2, "shape": [[0.0, 0.0], [100.0, 0.0]]}],
        "junctions": []}


def _step(step: int, ids: tuple[str, ...], is_cav: list[bool], s: list[float]) -> SimpleNamespace:
    n = len(ids)
    return SimpleNamespace(step=step, time=step * 0.02, ids=ids, is_cav=np.array(is_cav), s=np.array(s),
                           lane=np.array([0, -1, 1][:n], dtype=np.int8), x=np.array(s) + 0.123456, y=np.full(n, -1.6),
                           heading=np.full(n, 0.1), speed=np.full(n, 12.5), length=np.array([5.0, 4.5, 6.0][:n]))


def test_the_fallback_code_is_no_role_of_the_game():
    assert ROLE_FALLBACK not in {int(role) for role in Role}


def test_ten_hertz_of_simulated_time_whatever_the_step():
    assert view_every(0.02) == 5 and view_every(0.1) == 1 and view_every(0.05) == 2 and view_every(0.5) == 1


def test_kept_steps_classes_roles_and_games(tmp_path):
    recorder = ViewRecorder(0.02, ROAD, human_vehicle="me")
    ids = ("legacy.1", "cav.1", "me")
    for step in range(11):
        game = ("legacy.1", int(GameType.NON_COOPERATIVE))
        commands = [Command(step, "cav.1", 0.5, None, int(Role.FOLLOWER), games=(game,))] if step != 10 else []
        recorder.observe(_step(step, ids, [False, True, False], [10.0 + step, 20.0, 30.0]), commands)
    view = recorder.arrays()
    assert view["frame_step"].tolist() == [0, 5, 10]
    assert view["frame_time"].tolist() == pytest.approx([0.0, 0.1, 0.2])
    assert view["vehicle_id"].tolist() == list(ids)
    assert view["vehicle_class"].tolist() == [CLASS_LEGACY, CLASS_CAV, CLASS_HUMAN]
    assert view["vehicle_length"].tolist() == [5.0, 4.5, 6.0]
    assert view["row_s"].tolist() == [10.0, 20.0, 30.0, 15.0, 20.0, 30.0, 20.0, 20.0, 30.0]
    # the CAV follows while it is commanded and is SUMO's once no command comes; the others carry no role
    assert view["row_role"].tolist() == [0, Role.FOLLOWER, 0] * 2 + [0, ROLE_FALLBACK, 0]
    assert view["row_lane"].tolist() == [0, -1, 1] * 3
    # one game a commanded step: ego cav.1 (vehicle 1) against legacy.1 (vehicle 0)
    assert view["game_frame"].tolist() == [0, 1] and view["game_ego"].tolist() == [1, 1]
    assert view["game_competitor"].tolist() == [0, 0] and view["game_type"].tolist() == [0, 0]
    recorder.write(tmp_path / "view.npz")
    again = read_view(tmp_path / "view.npz")  # positions and speeds to the cm, headings to the mrad
    assert all(np.allclose(again[k], view[k], rtol=0, atol=0.005) if k in QUANTUM else np.array_equal(again[k], view[k])
               for k in view) and json.loads(str(again["road"])) == ROAD
    stored = as_stored(view)  # what a bag's record is compared as
    assert all(np.array_equal(stored[k], again[k]) for k in view) and not np.array_equal(stored["row_x"], view["row_x"])
    assert list(tmp_path.iterdir()) == [tmp_path / "view.npz"]  # nothing half-written beside it


def test_a_file_that_is_not_a_view_record_is_named(tmp_path):
    with pytest.raises(ValueError, match="kept no view record"):
        read_view(tmp_path / "view.npz")
    np.savez(tmp_path / "other.npz", row_s=np.zeros(2))
    with pytest.raises(ValueError, match="not a view record: it has no row_frame, row_vehicle"):
        read_view(tmp_path / "other.npz")
