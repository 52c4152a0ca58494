"""Scenario configuration, demand, and all-legacy runs checked against SUMO's own outputs."""

from __future__ import annotations

import math
import re
import shutil
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from sumo_bridge.scenario_run import ScenarioRun
from sumo_bridge.demand import DemandSpec, departures
from sumo_bridge.network import NetworkGeometry, build_network
from sumo_bridge.scenario import ScenarioConfig


def test_poisson_demand_split_and_penetration_are_seeded():
    spec = DemandSpec(flow_veh_per_h=3400.0, duration=1800.0, ramp_share=0.3, penetration=0.3, seed=7)
    deps = departures(spec, 2)
    assert deps == departures(spec, 2)
    assert deps != departures(DemandSpec(flow_veh_per_h=3400.0, duration=1800.0, seed=8), 2)
    n = len(deps)
    assert abs(n - 1700) < 4 * math.sqrt(1700)
    ramp = sum(d.origin == 1 for d in deps)
    assert ramp / n == pytest.approx(0.3, abs=0.03)
    assert sum(d.is_cav for d in deps) / n == pytest.approx(0.3, abs=0.03)
    gaps = [b.time - a.time for a, b in zip(deps, deps[1:])]
    assert sum(gaps) / len(gaps) == pytest.approx(3600 / 3400, rel=0.05)  # exponential mean 1/rate
    # common random numbers: CAVs at 30 % are a subset of CAVs at 70 %, same departures
    more = departures(DemandSpec(flow_veh_per_h=3400.0, duration=1800.0, ramp_share=0.3, penetration=0.7, seed=7), 2)
    assert [d.time for d in more] == [d.time for d in deps]
    assert {d.vehicle_id for d in deps if d.is_cav} <= {d.vehicle_id for d in more if d.is_cav}


def _run(scenario: ScenarioConfig, work) -> ScenarioRun:
    core = ScenarioRun(scenario, work)
    while not core.finished:
        core.advance([])
    core.close()
    return core


def test_five_minutes_of_legacy_traffic_are_served_and_cleared(tmp_path):
    scenario = ScenarioConfig().replace("demand", flow_veh_per_h=2400.0, duration=300.0, penetration=0.0, seed=5)
    core = _run(scenario, tmp_path)
    expected = 2400.0 * 300.0 / 3600.0
    c = core.counters
    assert abs(len(core.departures) - expected) < 4 * math.sqrt(expected)
    assert c.inserted == c.arrived == len(core.departures)
    assert not core.truncated and core.current.time >= 300.0 and not core.current.ids
    trips = list(ET.parse(core.tripinfo_file).getroot().iter("tripinfo"))
    assert len(trips) == len(core.departures)
    # every trip covers the whole section: ramp 250 + zone 89 + 300 m, mainline 280 + 89 + 300 m
    lengths = {t.get("id").split(".")[0]: float(t.get("routeLength")) for t in trips}
    assert lengths["main"] == pytest.approx(669.0 - 5.1, abs=0.5)  # departPos "base": front at 5.1 m
    assert lengths["ramp"] == pytest.approx(639.0 - 5.1, abs=0.5)
    assert c.collisions == 0 and c.teleports == 0


COLUMNS = ("origin", "lane", "s", "speed", "acceleration", "length", "x", "y", "heading", "is_cav", "controlled")


def test_an_empty_road_has_the_columns_a_full_one_has(tmp_path):
    # an empty road's steps share one set of arrays of no vehicle: of the dtypes a road with vehicles has
    scenario = ScenarioConfig().replace("demand", flow_veh_per_h=1400.0, duration=10.0, penetration=0.5, seed=2)
    core = ScenarioRun(scenario, tmp_path)
    full = None
    while not core.finished:
        core.advance([])
        if core.current.ids and full is None:
            full = core.current
    core.close()
    empty = core.current
    assert full is not None and not empty.ids and empty.step > 1
    for name in COLUMNS:
        column = getattr(empty, name)
        assert column.shape == (0,) and column.dtype == getattr(full, name).dtype, name
    assert empty.radar.first.dtype == full.radar.first.dtype and len(empty.radar.distance) == 0
    assert empty.active_cavs == () and empty.index == {}


def test_yaml_scenario_and_its_errors(tmp_path):
    good = tmp_path / "s.yaml"
    good.write_text("demand:\n  flow_veh_per_h: 1400\n  drivers:\n    sigma: [0.2, 0.4]\nv2v:\n  loss: 0.2\n")
    cfg = ScenarioConfig.from_yaml(good)
    assert cfg.demand.flow_veh_per_h == 1400.0 and cfg.demand.drivers.sigma == (0.2, 0.4) and cfg.v2v.loss == 0.2
    cases = {
        "demand:\n  flow: 1400\n": "unknown key",
        "demand:\n  flow_veh_per_h: -5\n": "flow_veh_per_h",
        "demand:\n  penetration: 1.2\n": "penetration",
        "network:\n  geometry:\n    merge_zone_length: -3\n": "merge_zone_length",
        "radar:\n  front_range: fast\n": "front_range",
        "demand:\n  drivers:\n    sigma: [0.5]\n": "sigma",
        "a: [1, 2\n": "malformed",
    }
    for text, message in cases.items():
        bad = tmp_path / "bad.yaml"
        bad.write_text(text)
        with pytest.raises(ValueError, match=message):
            ScenarioConfig.from_yaml(bad)
    with pytest.raises(ValueError, match="cannot read"):
        ScenarioConfig.from_yaml(tmp_path / "missing.yaml")


def test_an_existing_net_file_with_its_own_edge_names(tmp_path):
    # an "imported" network: the generated one with every edge renamed
    generated = build_network(NetworkGeometry(mainline_lanes=3, merge_zone_length=120.0), tmp_path / "gen")
    names = {"ramp_in": "onramp_7", "mainline_in": "fwy_a", "merge_zone": "fwy_b", "mainline_out": "fwy_c"}
    text = generated.read_text()
    for old, new in names.items():
        text = re.sub(rf"(?<!\w){old}(?=(_\d+)?(?!\w))", new, text)
    imported = tmp_path / "imported.net.xml"
    imported.write_text(text)
    scenario = ScenarioConfig.from_mapping({
        "network": {"net_file": str(imported), "ramp_edges": ["onramp_7", "fwy_b", "fwy_c"],
                    "mainline_edges": ["fwy_a", "fwy_b", "fwy_c"], "merge_edge": "fwy_b"},
        "demand": {"flow_veh_per_h": 2000.0, "duration": 60.0, "penetration": 0.0}})
    core = _run(scenario, tmp_path / "run")
    assert core.frame.mainline_lanes == 3 and core.frame.merge_zone_length == pytest.approx(120.0)
    assert core.counters.arrived == len(core.departures) > 0


def test_missing_net_file_and_unknown_edges_are_clear_errors(tmp_path):
    missing = ScenarioConfig.from_mapping({"network": {"net_file": str(tmp_path / "nope.net.xml")}})
    with pytest.raises(ValueError, match="does not exist"):
        ScenarioRun(missing, tmp_path)
    net = build_network(NetworkGeometry(), tmp_path / "n")
    wrong = ScenarioConfig.from_mapping({"network": {"net_file": str(net), "ramp_edges": ["x", "merge_zone"],
                                                     "mainline_edges": ["mainline_in", "merge_zone"]}})
    with pytest.raises(ValueError, match="no edge 'x'"):
        ScenarioRun(wrong, tmp_path)
    malformed = tmp_path / "bad.net.xml"
    malformed.write_text("<net><edge id=")
    with pytest.raises(ValueError, match="cannot read network"):
        ScenarioRun(ScenarioConfig.from_mapping({"network": {"net_file": str(malformed)}}), tmp_path)
    shutil.rmtree(tmp_path / "n")


def test_shipped_parameter_file_holds_the_defaults():
    shipped = Path(__file__).resolve().parents[1] / "config" / "scenario.yaml"
    assert ScenarioConfig.from_yaml(shipped) == ScenarioConfig()


def test_an_adaptive_departure_speed_lets_the_ramp_queue_enter_slower_and_sooner(tmp_path):
    # congested legacy traffic: with fixed departure speeds (15 m/s ramp) SUMO holds a ramp vehicle back until it
    # can enter at 15 m/s; SUMO's departSpeed="max" enters it at the highest safe speed behind the queue instead
    trips = {}
    for adaptive in (False, True):
        scenario = ScenarioConfig().replace("demand", flow_veh_per_h=3400.0, duration=240.0, penetration=0.0,
                                            seed=1, adaptive_depart_speed=adaptive)
        core = _run(scenario, tmp_path / str(adaptive))
        routes = ET.parse(core.work_dir / "scenario.rou.xml").getroot().iter("vehicle")
        assert {v.get("departSpeed") == "max" for v in routes} == {adaptive}
        trips[adaptive] = [(float(t.get("departSpeed")), float(t.get("departDelay")))
                           for t in ET.parse(core.tripinfo_file).getroot().iter("tripinfo")
                           if t.get("id").startswith("ramp")]
    fixed, adaptive = trips[False], trips[True]
    assert max(speed for speed, _ in fixed) <= 15.0 + 1e-9 and min(speed for speed, _ in fixed) >= 13.0
    assert min(speed for speed, _ in adaptive) < 10.0  # some enter behind the queue, slowly
    mean_delay = {k: sum(delay for _, delay in v) / len(v) for k, v in trips.items()}
    assert mean_delay[True] < 0.5 * mean_delay[False]


def test_the_adaptive_departure_speed_is_a_boolean():
    with pytest.raises(ValueError, match="adaptive_depart_speed must be true or false"):
        DemandSpec(adaptive_depart_speed="yes")
