"""Network generation from plain XML with netconvert."""

from __future__ import annotations

import sumolib
import pytest

from sumo_bridge.network import (MAINLINE_IN_EDGE, MAINLINE_OUT_EDGE, MERGE_EDGE, RAMP_EDGE,
                                 NetworkGeometry, build_network)


def test_generation_is_deterministic(tmp_path):
    first = build_network(NetworkGeometry(), tmp_path / "a")
    second = build_network(NetworkGeometry(), tmp_path / "b")
    assert first.name == second.name
    assert first.read_bytes() == second.read_bytes()


def test_table3_geometry(tmp_path):
    net = sumolib.net.readNet(str(build_network(NetworkGeometry(), tmp_path)), withInternal=True)
    assert net.getEdge(RAMP_EDGE).getLength() == pytest.approx(250.0, abs=0.01)
    assert net.getEdge(MAINLINE_IN_EDGE).getLength() == pytest.approx(280.0, abs=0.01)
    assert net.getEdge(MERGE_EDGE).getLength() == pytest.approx(89.0, abs=0.01)
    assert net.getEdge(MAINLINE_OUT_EDGE).getLength() >= 300.0
    assert net.getEdge(MERGE_EDGE).getLaneNumber() == 3
    assert net.getEdge(MAINLINE_IN_EDGE).getLaneNumber() == 2
    assert net.getEdge(MERGE_EDGE).getSpeed() == pytest.approx(20.0)
    # the acceleration lane (lane 0 of the merge edge) ends: ramp vehicles must change lanes
    assert net.getEdge(MERGE_EDGE).getLanes()[0].getOutgoing() == []
    assert net.getEdge(RAMP_EDGE).getLanes()[0].getOutgoing()[0].getToLane().getIndex() == 0


def test_other_layouts(tmp_path):
    geometry = NetworkGeometry(mainline_lanes=3, merge_zone_length=50.0)
    net = sumolib.net.readNet(str(build_network(geometry, tmp_path)))
    assert net.getEdge(MERGE_EDGE).getLaneNumber() == 4
    assert net.getEdge(MERGE_EDGE).getLength() == pytest.approx(50.0, abs=0.01)


@pytest.mark.parametrize("kwargs", [{"mainline_lanes": 0}, {"merge_zone_length": -1.0},
                                    {"speed_limit": float("nan")}, {"ramp_length": 5.0}])
def test_bad_geometry_is_rejected_with_the_field_name(kwargs):
    with pytest.raises(ValueError, match=next(iter(kwargs))):
        NetworkGeometry(**kwargs)
