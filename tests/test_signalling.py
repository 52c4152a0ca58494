"""A merging CAV's signal reaches SUMO's drivers, and SUMO never moves a commanded CAV by itself."""

from __future__ import annotations

from rampgame_run.direct import DirectAgents, run_direct
from rampgame_wire.enums import Origin
from sumo_bridge.scenario_run import ScenarioRun, RunCounters
from sumo_bridge.demand import CAV_TYPE, Departure, DemandSpec, VehicleParameters, routes_xml
from sumo_bridge.network import NetworkGeometry, build_network
from sumo_bridge.scenario import NetworkSource, ScenarioConfig
from sumo_bridge.simulation import SumoOptions, SumoSimulation

CONGESTED = ScenarioConfig().replace("demand", flow_veh_per_h=3400.0, duration=150.0, penetration=0.7,
                                     seed=1).replace("bridge", end_time=150.0)


def _counters(scenario: ScenarioConfig, out) -> RunCounters:
    core = ScenarioRun(scenario, out)
    try:
        run_direct(core, DirectAgents(core))
    finally:
        core.close()
    return core.counters


def test_cavs_signal_their_merges_and_sumo_never_moves_them(tmp_path):
    c = _counters(CONGESTED, tmp_path)
    assert c.controlled_steps > 10_000
    assert c.signalled_steps > 100  # congested: ramp CAVs wait for room in the acceleration lane
    assert c.uncommanded_lane_changes == 0
    assert c.speed_mismatches == 0  # every commanded end speed is the one SUMO applied
    assert c.collisions == 0 and c.teleports == 0


def test_with_the_switch_off_no_cav_is_ever_shown_to_sumo(tmp_path):
    c = _counters(CONGESTED.replace("bridge", humans_yield_to_cavs=False), tmp_path)
    assert c.signalled_steps == 0 and c.uncommanded_lane_changes == 0 and c.speed_mismatches == 0


def _merge_run(tmp_path, how: str, replay: list[float] | None = None) -> tuple[list[dict], list[float], list[tuple]]:
    """A platoon of 12 humans on lane 0 at 14 m/s, 0.8 s apart, and one vehicle of the CAV type merging from the
    ramp. ``how``: "sumo" (SUMO drives the merging vehicle, as a human), "signal" or "silent" (the bridge's
    commanded modes, its speeds replayed from the "sumo" run). Returns, per step from the merging vehicle's
    first, the humans' speeds, and that vehicle's speed and (edge, lane)."""
    net = build_network(NetworkGeometry(), tmp_path)
    departures = sorted([Departure(f"main.{k}", 0.8 * k, 0, 0, 14.0, "driver3", False) for k in range(12)]
                        + [Departure("ramp.0", 3.0, Origin.RAMP, 0, 14.0, CAV_TYPE, True)], key=lambda d: d.time)
    route_file = tmp_path / f"{how}.rou.xml"
    route_file.write_text(routes_xml(DemandSpec(), VehicleParameters(), departures, 20.0, NetworkSource().routes()))
    humans: list[dict[str, float]] = []
    speeds, lanes = [], []
    with SumoSimulation(SumoOptions(net_file=net, route_file=route_file, step_length=0.02, seed=1)) as sim:
        for _ in range(1500):
            if speeds and how != "sumo":
                if len(speeds) == 1:
                    sim.take_control("ramp.0")
                sim.hold_speeds(["ramp.0"], [replay[len(speeds)] if len(speeds) < len(replay) else 0.0])
                sim.signal("ramp.0", how == "signal")
            sim.step()
            vehicles = sim.vehicles()
            if "ramp.0" not in vehicles:
                if speeds:
                    break
                continue
            speeds.append(vehicles["ramp.0"].speed)
            lanes.append((vehicles["ramp.0"].edge, vehicles["ramp.0"].lane_index))
            humans.append({v: sample.speed for v, sample in vehicles.items() if v.startswith("main")})
    return humans, speeds, lanes


def test_sumo_drivers_yield_to_a_signalling_cav_exactly_as_to_a_human(tmp_path):
    human, speeds, lanes = _merge_run(tmp_path, "sumo")
    acceleration_lane = ("merge_zone", 0)
    merged = next(i for i, lane in enumerate(lanes) if lane != acceleration_lane and lane[0] != "ramp_in")
    signal, _, signal_lanes = _merge_run(tmp_path, "signal", speeds)
    silent, _, silent_lanes = _merge_run(tmp_path, "silent", speeds)
    # the same vehicle in the same states: every human drives exactly as when a human merges ...
    assert signal[:merged] == human[:merged]
    # ... and not so with the CAV silent: the humans that made room for the merger do not
    differing = {v for k in range(merged) for v in human[k] if silent[k].get(v) != human[k][v]}
    assert len(differing) >= 3
    # with the signal on SUMO also performs the change itself as soon as its test passes, at the very step it
    # did for the human: why the bridge shows the signal only while that test cannot pass
    assert signal_lanes[merged] == lanes[merged] and silent_lanes[merged] == acceleration_lane
