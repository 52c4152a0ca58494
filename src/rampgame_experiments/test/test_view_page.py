"""``rampgame view`` without a browser: the page's data decode to the record, bad input exits 2 and writes nothing
(the page in a real browser: tests/test_view_in_browser.py)."""

from __future__ import annotations

import base64
import json
import re
import zlib

import numpy as np
import pytest
from rosbags.typesys.stores.ros2_jazzy import std_msgs__msg__String as String

from rampgame_bringup.cli import main
from rampgame_experiments.live_view import page
from rampgame_observers.bag import BagWriter
from rampgame_run.direct import DirectAgents, run_direct
from sumo_bridge.frame import road_of
from sumo_bridge.scenario import ScenarioConfig
from sumo_bridge.scenario_run import ScenarioRun
from sumo_bridge.view_record import ViewRecorder


@pytest.fixture(scope="module")
def recorded(tmp_path_factory) -> ViewRecorder:
    """The view record of a 40 s congested run with 70 % CAVs (games of both kinds)."""
    scenario = ScenarioConfig().replace("demand", flow_veh_per_h=3400.0, penetration=0.7, duration=40.0, seed=2)
    core = ScenarioRun(scenario, tmp_path_factory.mktemp("run"))
    recorder = ViewRecorder(scenario.bridge.step_length, road_of(core.net_file, core.frame))
    try:
        run_direct(core, DirectAgents(core), view=recorder)
    finally:
        core.close()
    assert set(recorder.arrays()["game_type"]) == {0, 1}
    return recorder


def _meta(html: str) -> dict:
    return json.loads(re.search(r'<script id="view-data" type="application/json">(.*?)</script>', html, re.S)
                      .group(1).replace("<\\/", "</"))


def _decoded(meta: dict) -> dict[str, np.ndarray]:
    """The page's columns as its script decodes them: inflate, then the running sum of the differences, scaled."""
    buffer = zlib.decompress(base64.b64decode(meta["payload"]))
    out = {}
    for c in meta["columns"]:
        values = np.frombuffer(buffer, dtype=c["dtype"], count=c["length"], offset=c["offset"]).astype(np.int64)
        out[c["name"]] = (np.cumsum(values) if c["delta"] else values) / c["scale"]
    return out


def test_the_pages_columns_decode_to_the_record_within_half_a_centimetre(recorded):
    view = recorded.arrays()
    meta = _meta(page(view, "a run </script> & more"))
    columns = _decoded(meta)
    order = np.lexsort((view["row_frame"], view["row_vehicle"]))  # the page holds each vehicle's rows together
    for name, tolerance in (("row_x", 0.005), ("row_y", 0.005), ("row_s", 0.005), ("row_speed", 0.005),
                            ("row_heading", 0.0005), ("row_frame", 0), ("row_lane", 0), ("row_role", 0)):
        assert np.max(np.abs(columns[name] - view[name][order])) <= tolerance, name
    for name in ("game_frame", "game_ego", "game_competitor", "game_type"):
        assert columns[name].tolist() == view[name].tolist()
    counts = np.bincount(view["row_vehicle"])
    assert meta["track_count"] == counts.tolist() and meta["track_first"] == [0, *np.cumsum(counts)[:-1].tolist()]
    assert meta["frame_dt"] == pytest.approx(0.1) and meta["frame_count"] == len(view["frame_step"])


def test_the_page_asks_for_nothing_outside_itself(recorded):
    html = page(recorded.arrays(), "run")
    policy = re.search(r'http-equiv="Content-Security-Policy" content="([^"]+)"', html).group(1)
    assert "default-src 'none'" in policy
    assert not re.search(r'(src|href)="(?!data:)', html)  # no script, style or image from anywhere
    assert "http://" not in html and "https://" not in html


def test_a_folder_without_the_views_data_exits_2_and_writes_nothing(tmp_path, capsys):
    (tmp_path / "run").mkdir()
    assert main(["view", str(tmp_path / "run")]) == 2
    assert "view.npz does not exist" in capsys.readouterr().err
    assert list((tmp_path / "run").iterdir()) == []
    assert main(["view", str(tmp_path / "nowhere")]) == 2


def test_an_unwritable_out_exits_2_and_leaves_nothing(recorded, tmp_path, capsys):
    (tmp_path / "run").mkdir()
    recorded.write(tmp_path / "run" / "view.npz")
    assert main(["view", str(tmp_path / "run"), "--out", str(tmp_path / "no" / "such" / "view.html")]) == 2
    assert "cannot write" in capsys.readouterr().err
    assert not (tmp_path / "no").exists()


def test_a_bag_without_the_views_topics_exits_2_naming_them(tmp_path, capsys):
    writer = BagWriter(tmp_path / "bag")
    kind = "std_msgs/msg/String"
    writer.write("/chat", kind, 0, writer.store.serialize_cdr(String(data="hi"), kind))
    writer.close()
    assert main(["view", str(tmp_path / "bag")]) == 2
    assert "has no /scenario message" in capsys.readouterr().err
    assert not (tmp_path / "bag.html").exists()


def test_an_empty_record_is_refused():
    with pytest.raises(ValueError, match="no kept step"):
        page(ViewRecorder(0.02, {"lanes": [], "junctions": []}).arrays(), "run")


def test_the_page_is_titled_by_its_run(recorded, tmp_path):
    run = tmp_path / "run"
    run.mkdir()
    recorded.write(run / "view.npz")
    assert main(["view", str(run)]) == 0
    assert "<title>rampgame: run</title>" in (run / "view.html").read_text()  # no metrics.json: the folder
    (run / "metrics.json").write_text(json.dumps({"demand_veh_per_h": 3400.0, "penetration": 0.7, "seed": 2,
                                                  "strategy": "game_theory"}))
    assert main(["view", str(run), "--out", str(tmp_path / "titled.html")]) == 0
    assert "<title>run: 3400 veh/h, 70% CAVs, seed 2, game_theory</title>" in (tmp_path / "titled.html").read_text()
