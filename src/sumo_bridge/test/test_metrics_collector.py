"""The run metrics on hand-built traces: distance and time per class, the 1 Hz traces, stops, TTC, merges,
zone-end waits, fuel per mile, the files written, and SUMO's trip records read."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from rampgame_fuel import METERS_PER_MILE, FuelModel
from rampgame_wire.records import RadarReturns, StepData
from sumo_bridge.metrics import COLLECTED_FILE, TRAJECTORIES_FILE, MetricsCollector, tripinfo_summary

MOVES = FuelModel.load()
DT = 0.02
CAR = 5.0  # m, the vehicles' length in the hand-built traces


def _run(collector: MetricsCollector, steps: range, vehicles) -> None:
    """``vehicles(step)`` -> list of (id, origin, lane, s, speed, is_cav) present at that step."""
    for step in steps:
        rows = vehicles(step)
        collector.observe(step, [r[0] for r in rows], [r[1] for r in rows], [r[2] for r in rows],
                          [r[3] for r in rows], [r[4] for r in rows], [CAR] * len(rows), [r[5] for r in rows])


def test_distance_time_and_average_speed_per_class_in_miles_and_hours():
    # a mainline vehicle at 10 m/s for 100 steps (2 s, 20 m), a ramp vehicle at 5 m/s for the last 50 (1 s, 5 m)
    collector = MetricsCollector(DT, 89.0)
    _run(collector, range(100), lambda k: [("main.1", 0, 0, 10.0 * k * DT, 10.0, False)]
         + ([("ramp.1", 1, -1, -50.0, 5.0, False)] if k >= 50 else []))
    result = collector.result(MOVES)
    main, ramp = result["mainline"], result["ramp"]
    assert main["vmt_miles"] == pytest.approx(20.0 / 1609.34) and main["vht_hours"] == pytest.approx(2.0 / 3600.0)
    assert ramp["vmt_miles"] == pytest.approx(5.0 / 1609.34) and ramp["vht_hours"] == pytest.approx(1.0 / 3600.0)
    assert main["avg_speed_mps"] == pytest.approx(10.0) and ramp["avg_speed_mps"] == pytest.approx(5.0)
    assert (main["vehicles"], ramp["vehicles"]) == (1, 1)
    # fuel over the 1 Hz trace's distance: main's trace is [10, 10] (20 m), ramp's [5] (5 m)
    expected = MOVES.fuel_grams(np.array([10.0, 10.0])) / (20.0 / METERS_PER_MILE)
    assert main["fuel_g_per_mile"] == pytest.approx(expected)
    assert METERS_PER_MILE == 1609.34


def test_a_stop_is_counted_once_per_standstill_below_0_1_m_per_s():
    # speeds per step: moving, stopped for three steps (one stop), moving, 0.1 exactly (not stopped), stopped again
    speeds = [5.0, 0.05, 0.0, 0.09, 3.0, 0.1, 2.0, 0.0, 0.0]
    collector = MetricsCollector(DT, 89.0)
    _run(collector, range(len(speeds)), lambda k: [("ramp.1", 1, -1, -50.0, speeds[k], False),
                                                   ("ramp.2", 1, -1, -80.0, 5.0, False)])
    assert collector.stops == {"ramp.1": 2}
    assert collector.result(MOVES)["ramp"]["stops_per_vehicle"] == pytest.approx(1.0)  # 2 stops over 2 vehicles


def test_ttc_is_the_closing_pair_in_one_lane_with_a_5_m_car():
    # follower at s = 0, 10 m/s; leader at 25 m, 5 m/s: gap 25 - 5 = 20 m, closing 5 m/s: TTC 4 s
    collector = MetricsCollector(DT, 89.0)
    _run(collector, range(1), lambda k: [("a", 0, 0, 0.0, 10.0, False), ("b", 0, 0, 25.0, 5.0, False),
                                         # the same pair in two lanes, and an opening pair: neither counts
                                         ("c", 0, 1, 0.0, 10.0, False), ("d", 0, 0, 10.0, 12.0, True),
                                         ("e", 0, 1, 7.0, 1.0, False), ("f", 0, 1, 30.0, 20.0, False)])
    # lane 0 in order a (0, 10), d (10, 12), b (25, 5): a-d opening, d-b 10 m at 7 m/s: 1.43 s;
    # lane 1: c (0, 10) behind e (7, 1): gap 2 m, closing 9 m/s: 0.222 s; e behind f: opening
    safety = collector.result(MOVES)["safety"]
    assert safety["min_ttc_s"] == pytest.approx(2.0 / 9.0)
    assert safety["low_ttc_vehicle_steps"] == 2  # below 1.5 s: c-e and d-b
    lone = MetricsCollector(DT, 89.0)
    _run(lone, range(3), lambda k: [("a", 0, 0, 0.0, 10.0, False), ("b", 0, 0, 25.0, 5.0, False)])
    assert lone.result(MOVES)["safety"]["min_ttc_s"] == pytest.approx(4.0)
    assert lone.result(MOVES)["safety"]["low_ttc_vehicle_steps"] == 0
    close = MetricsCollector(DT, 89.0)
    _run(close, range(3), lambda k: [("a", 0, 0, 0.0, 10.0, False), ("b", 0, 0, 10.0, 5.0, False)])
    assert close.result(MOVES)["safety"]["low_ttc_vehicle_steps"] == 3  # TTC 1 s in each of 3 steps
    assert math.isinf(MetricsCollector(DT, 89.0).result(MOVES)["safety"]["min_ttc_s"])


def test_ttc_gaps_are_from_each_leaders_own_length_and_touching_vehicles_have_a_ttc_of_0():
    # a truck 12 m long at s = 40 (its rear at 28 m), 5 m/s; a follower at 20 m, 9 m/s: gap 8 m, closing 4: 2 s
    truck = MetricsCollector(DT, 89.0)
    truck.observe(0, ["a", "t"], [0, 0], [0, 0], [20.0, 40.0], [9.0, 5.0], [4.0, 12.0], [False, False])
    assert truck.result(MOVES)["safety"]["min_ttc_s"] == pytest.approx(2.0)
    # two vehicles driven into each other: the follower's front 1 m into the leader's rear, then touching (gap 0),
    # then the leader pulling away while still overlapping: TTC 0 in each step, never negative, each step counted
    crash = MetricsCollector(DT, 89.0)
    for step, (s_follow, v_follow, v_lead) in enumerate(((36.0, 8.0, 2.0), (35.0, 8.0, 2.0), (36.0, 1.0, 3.0))):
        crash.observe(step, ["f", "l"], [0, 0], [0, 0], [s_follow, 40.0], [v_follow, v_lead], [5.0, 5.0],
                      [True, False])
    safety = crash.result(MOVES)["safety"]
    assert safety["min_ttc_s"] == 0.0 and safety["low_ttc_vehicle_steps"] == 3


def test_ttc_pairs_vehicles_of_one_lane_only_whatever_lies_between_them_in_the_other():
    # lane 0: a (0 m, 10 m/s) behind b (25 m, 5 m/s): gap 20 m, closing 5 m/s, TTC 4 s. Lane 1: c (10 m, 2 m/s)
    # between them in s, behind d (100 m, 20 m/s): opening. Sorted by lane then s, b and c are neighbours with
    # c slower (closing 3 m/s at a gap of 10 - 25 - 5 = -20 m): a pair across lanes, never a TTC; sorted by s
    # first, a and b are no neighbours at all.
    collector = MetricsCollector(DT, 89.0)
    _run(collector, range(2), lambda k: [("c", 0, 1, 10.0, 2.0, False), ("a", 0, 0, 0.0, 10.0, False),
                                         ("d", 0, 1, 100.0, 20.0, True), ("b", 0, 0, 25.0, 5.0, False)])
    safety = collector.result(MOVES)["safety"]
    assert safety["min_ttc_s"] == pytest.approx(4.0)
    assert safety["low_ttc_vehicle_steps"] == 0


def test_merges_are_where_a_ramp_vehicle_left_the_ramp_lane_and_within_the_zone_means_before_its_end():
    # three ramp vehicles leave lane -1 at s = 30, 88.9 and 89.0 (the zone is [0, 89)); a fourth never does
    merge_at = {"ramp.1": 30.0, "ramp.2": 88.9, "ramp.3": 89.0}

    def vehicles(k: int):
        rows = [(v, 1, -1 if k < 2 else 0, s - 0.2 + 0.1 * k, 10.0, True) for v, s in merge_at.items()]
        return rows + [("ramp.4", 1, -1, 10.0, 10.0, False)]

    collector = MetricsCollector(DT, 89.0)
    _run(collector, range(4), vehicles)
    merge = collector.result(MOVES)["merge"]
    assert collector.merge_s == pytest.approx(merge_at)
    assert (merge["merged"], merge["within_zone"]) == (3, 2)
    assert merge["s_min_m"] == pytest.approx(30.0) and merge["s_max_m"] == pytest.approx(89.0)
    assert merge["s_mean_m"] == pytest.approx((30.0 + 88.9 + 89.0) / 3)


def test_the_trace_of_a_vehicle_is_its_mean_speed_in_each_second_it_was_seen_in():
    # steps of 0.25 s (4 per second): "a" from step 2 to 9, "b" from 0 to 3. Second 0 = steps 0-3, 1 = 4-7, 2 = 8-11.
    collector = MetricsCollector(0.25, 89.0)
    speeds = {"a": {2: 1.0, 3: 3.0, 4: 4.0, 5: 4.0, 6: 6.0, 7: 6.0, 8: 10.0, 9: 12.0},
              "b": {0: 2.0, 1: 2.0, 2: 5.0, 3: 7.0}}
    for step in range(10):
        ids = [v for v in ("a", "b") if step in speeds[v]]
        collector.observe(step, ids, [0] * len(ids), [0] * len(ids), [step * 2.0] * len(ids),
                          [speeds[v][step] for v in ids], [CAR] * len(ids), [True] * len(ids))
    # a: (1 + 3) / 2 = 2, (4 + 4 + 6 + 6) / 4 = 5, (10 + 12) / 2 = 11 (the second under way); b: 16 / 4 = 4
    assert collector.traces == {"a": [2.0, 5.0, 11.0], "b": [4.0]}
    # positions: the vehicle's first step of each second (t = 0.5, 1.0, 2.0 s for a)
    assert [t for t, _, _ in collector.positions["a"]] == [0.5, 1.0, 2.0]
    # fuel per mile over the traces' own distance: 18 m for a and 4 m for b
    assert collector.result(MOVES)["mainline"]["fuel_g_per_mile"] == pytest.approx(
        (MOVES.fuel_grams(np.array([2.0, 5.0, 11.0])) + MOVES.fuel_grams(np.array([4.0]))) / (22.0 / 1609.34))


def test_zone_end_waits_of_any_vehicle_and_of_cavs():
    # a human stands at the end of a 200 m zone for steps 0..100 (2 s), a CAV beside it for steps 10..60 (1 s)
    collector = MetricsCollector(0.02, 200.0)
    for step in range(120):
        human_speed = 0.0 if step <= 100 else 2.0
        cav_speed = 0.0 if 10 <= step <= 60 else 2.0
        collector.observe(step, ["ramp.1", "ramp.2"], [1, 1], [-1, -1], [199.0, 190.0], [human_speed, cav_speed],
                          [CAR, CAR], [False, True])
    safety = collector.result(MOVES)["safety"]
    assert safety["max_zone_end_wait_s"] == pytest.approx(2.0)
    assert safety["cav_max_zone_end_wait_s"] == pytest.approx(1.0)
    # waits that end, and where a stop is not a zone-end wait: moving (0.1 m/s), 10.01 m before the end, in lane 0
    collector = MetricsCollector(0.25, 89.0)
    rows = {"ramp.1": (-1, 80.0), "ramp.2": (-1, 78.99), "main.1": (0, 88.0), "ramp.3": (-1, 85.0)}
    for step in range(12):
        speed = {"ramp.1": 0.1, "ramp.2": 0.0, "main.1": 0.0, "ramp.3": 0.0 if step % 6 < 4 else 1.0}
        collector.observe(step, list(rows), [1, 1, 0, 1], [r[0] for r in rows.values()],
                          [r[1] for r in rows.values()], [speed[v] for v in rows], [CAR] * 4, [True] * 4)
    safety = collector.result(MOVES)["safety"]
    # ramp.3 stands in steps 0-3 and 6-9: each wait lasts 3 steps (0.75 s), the second does not add to the first
    assert safety["max_zone_end_wait_s"] == pytest.approx(0.75) == safety["cav_max_zone_end_wait_s"]
    assert MetricsCollector(0.02, 89.0).result(MOVES)["safety"]["max_zone_end_wait_s"] == 0.0


def test_a_collector_may_start_in_the_middle_of_a_second():
    # a bag or a run observed from step 7 on (4 steps per second): its first second is partial, like a vehicle's
    collector = MetricsCollector(0.25, 89.0)
    for step in range(7, 10):
        collector.observe(step, ["a"], [0], [0], [float(step)], [float(step)], [CAR], [False])
    assert collector.traces == {"a": [7.0, 8.5]}


def test_ttc_skips_pairs_that_are_not_closing_unless_they_overlap():
    # the same speed 8 m apart (a 5 m car: 3 m of gap): no TTC at all; 3 m apart (-2 m of gap: overlapping, a
    # collision): TTC 0; closing at 0.5 m/s over 10 m: 20 s; exactly 1.5 s (7.5 m at 5 m/s) is not below 1.5 s
    collector = MetricsCollector(DT, 89.0)
    _run(collector, range(1), lambda k: [("a", 0, 0, 0.0, 10.0, False), ("b", 0, 0, 8.0, 10.0, False)])
    assert collector.result(MOVES)["safety"]["min_ttc_s"] == math.inf
    overlapping = MetricsCollector(DT, 89.0)
    _run(overlapping, range(1), lambda k: [("a", 0, 0, 0.0, 10.0, False), ("b", 0, 0, 3.0, 10.0, False)])
    assert overlapping.result(MOVES)["safety"]["min_ttc_s"] == 0.0
    slow = MetricsCollector(DT, 89.0)
    _run(slow, range(1), lambda k: [("a", 0, 0, 0.0, 10.5, False), ("b", 0, 0, 15.0, 10.0, False)])
    assert slow.result(MOVES)["safety"]["min_ttc_s"] == pytest.approx(20.0)
    edge = MetricsCollector(DT, 89.0)
    _run(edge, range(1), lambda k: [("a", 0, 0, 0.0, 10.0, False), ("b", 0, 0, 12.5, 5.0, False)])
    safety = edge.result(MOVES)["safety"]
    assert safety["min_ttc_s"] == 1.5 and safety["low_ttc_vehicle_steps"] == 0


def test_a_merge_at_the_zone_start_is_within_it_and_no_merge_is_none_within():
    collector = MetricsCollector(DT, 89.0)
    _run(collector, range(2), lambda k: [("ramp.1", 1, -1 if k == 0 else 0, 0.0, 10.0, True),
                                         ("ramp.2", 1, -1 if k == 0 else 0, 0.5, 10.0, True)])
    assert collector.result(MOVES)["merge"]["within_zone"] == 2
    merge = MetricsCollector(DT, 89.0).result(MOVES)["merge"]
    assert (merge["merged"], merge["within_zone"]) == (0, 0) and math.isnan(merge["s_mean_m"])


def _step_data(step: int, ids: list[str], origin: list[int], lane: list[int], s: list[float],
               speed: list[float], is_cav: list[bool]) -> StepData:
    n, empty = len(ids), np.zeros(0)
    radar = RadarReturns(np.zeros(0, np.int64), np.zeros(0, np.int64), np.zeros(0, np.int64), np.zeros(0, np.int8),
                         empty, empty)
    return StepData(step, step * DT, tuple(ids), np.array(origin, np.uint8), np.array(lane, np.int8), np.array(s),
                    np.array(speed), np.zeros(n), np.full(n, 5.0), np.zeros(n), np.zeros(n), np.zeros(n),
                    np.array(is_cav), np.zeros(n, bool), radar, (), (), ())


def test_the_bridges_step_data_is_observed_as_its_columns(tmp_path):
    by_columns, by_data = MetricsCollector(DT, 89.0), MetricsCollector(DT, 89.0)
    for step in range(120):
        ids, origin, lane = ["main.1", "ramp.1", "ramp.2"], [0, 1, 1], [0, -1 if step < 60 else 0, -1]
        s, speed = [10.0 + 0.3 * step, 40.0 + 0.2 * step, 85.0], [15.0, 10.0 if step % 3 else 0.0, 0.0]
        by_columns.observe(step, ids, origin, lane, s, speed, [CAR] * 3, [False, False, True])
        by_data.observe_data(_step_data(step, ids, origin, lane, s, speed, [False, False, True]))
    assert by_data.result(MOVES) == by_columns.result(MOVES) and by_data.traces == by_columns.traces
    assert by_data.result(MOVES)["safety"]["cav_max_zone_end_wait_s"] == pytest.approx(119 * DT)  # ramp.2, a CAV
    assert by_data.merge_s == {"ramp.1": 52.0}
    # the files: the result as JSON and the 1 Hz trajectories (time, s, lane at the first step of each second, and
    # the mean speed over it), a row per vehicle-second
    by_data.write(tmp_path, MOVES)
    assert json.loads((tmp_path / COLLECTED_FILE).read_text())["ramp"]["vehicles"] == 2
    npz = np.load(tmp_path / TRAJECTORIES_FILE)
    assert npz["ids"].tolist() == ["main.1", "ramp.1", "ramp.2"] and npz["origin"].tolist() == [0, 1, 1]
    assert npz["vehicle"].tolist() == [0, 0, 0, 1, 1, 1, 2, 2, 2] and npz["vehicle"].dtype == np.int32
    assert npz["time"].tolist() == [0.0, 1.0, 2.0] * 3
    assert npz["s"].tolist() == pytest.approx([10.0, 25.0, 40.0, 40.0, 50.0, 60.0, 85.0, 85.0, 85.0])
    assert npz["lane"].tolist() == [0, 0, 0, -1, -1, 0, -1, -1, -1] and npz["lane"].dtype == np.int8
    # ramp.1 stands every third step: 17 of the steps 0-49 and 50-99, 6 of the 20 steps 100-119
    assert npz["speed"].tolist() == pytest.approx([15.0, 15.0, 15.0, 10.0 * 33 / 50, 10.0 * 33 / 50, 10.0 * 14 / 20,
                                                   0.0, 0.0, 0.0])


def test_sumos_trip_records_per_class(tmp_path):
    tripinfo = tmp_path / "tripinfo.xml"
    tripinfo.write_text("""<tripinfos>
    <tripinfo id="ramp.1" routeLength="600" duration="40" departDelay="2"><emissions fuel_abs="30000"/></tripinfo>
    <tripinfo id="ramp.2" routeLength="600" duration="60" departDelay="6"><emissions fuel_abs="50000"/></tripinfo>
    <tripinfo id="main.1" routeLength="700" duration="35" departDelay="0"><emissions fuel_abs="20000"/></tripinfo>
</tripinfos>""")
    summary = tripinfo_summary(tripinfo, lambda v: 1 if v.startswith("ramp") else 0)
    ramp, main = summary["ramp"], summary["mainline"]
    assert (ramp.vehicles, main.vehicles) == (2, 1)
    assert ramp.avg_speed_mps == pytest.approx(1200 / 100) and main.avg_speed_mps == pytest.approx(20.0)
    assert ramp.travel_time_s == pytest.approx(50.0) and ramp.depart_delay_s == pytest.approx(4.0)
    assert (ramp.depart_delay_total_s, main.depart_delay_total_s) == (8.0, 0.0)
    # 80 g over 1200 m = 0.74565 mi: 107.29 g/mile
    assert ramp.hbefa_fuel_g_per_mile == pytest.approx(80.0 / (1200 / 1609.34))
    assert main.hbefa_fuel_g_per_mile == pytest.approx(20.0 / (700 / 1609.34))
    only_main = tripinfo_summary(tripinfo, lambda v: 0)
    empty = only_main["ramp"]
    assert empty.depart_delay_total_s == 0.0
    assert empty.vehicles == 0 and all(math.isnan(x) for x in (empty.avg_speed_mps, empty.travel_time_s,
                                                               empty.depart_delay_s, empty.hbefa_fuel_g_per_mile))
    assert only_main["mainline"].vehicles == 3
    only_ramp = tripinfo_summary(tripinfo, lambda v: 1)  # the first class (mainline) empty: the next still counted
    assert only_ramp["ramp"].vehicles == 3 and only_ramp["mainline"].vehicles == 0
    # a trip without emissions (SUMO's emissions output off): no fuel, the rest as usual
    tripinfo.write_text('<tripinfos><tripinfo id="ramp.1" routeLength="600" duration="40" departDelay="2"/>'
                        "</tripinfos>")
    bare = tripinfo_summary(tripinfo, lambda v: 1)["ramp"]
    assert bare.avg_speed_mps == pytest.approx(15.0) and math.isnan(bare.hbefa_fuel_g_per_mile)


def test_waits_of_humans_only_leave_the_cavs_at_zero_and_one_step_per_second_works():
    collector = MetricsCollector(1.0, 89.0)  # one step per second: each step is its own second
    for step in range(4):
        collector.observe(step, ["ramp.1", "main.1"], [1, 0], [-1, 0], [85.0, 10.0 * step], [0.0, 10.0 + step],
                          [CAR, CAR], [False, True])
    safety = collector.result(MOVES)["safety"]
    assert safety["max_zone_end_wait_s"] == 3.0 and safety["cav_max_zone_end_wait_s"] == 0.0
    assert collector.traces["main.1"] == [10.0, 11.0, 12.0, 13.0]


def test_the_running_exact_sum_is_fsum_of_everything_added_bit_for_bit():
    from sumo_bridge.metrics import ExactSum

    rng = np.random.default_rng(11)
    for values in (rng.uniform(0.0, 20.0, 5000) * 0.02, rng.normal(0.0, 1e6, 3000), [1e100, 1.0, -1e100, 1e-100],
                   [0.1] * 10, [], [2.0 ** 53, 1.0, 1.0]):
        total = ExactSum()
        for v in values:
            total.add(float(v))
        assert total.value() == math.fsum(values)
    naive = ExactSum()
    for v in [0.1] * 10:
        naive.add(v)
    assert naive.value() == 1.0 != sum([0.1] * 10)  # exact, not the running float sum (0.9999999999999999)


def test_the_speed_with_the_entry_wait_counts_the_wait_in_the_time():
    from sumo_bridge.metrics import speed_with_entry_wait

    # 10 miles in 0.25 h on the network, and the class waited 900 s before it: 16093.4 m / 1800 s
    assert speed_with_entry_wait(10.0, 0.25, 900.0) == pytest.approx(16093.4 / 1800.0)
    assert speed_with_entry_wait(10.0, 0.25, 0.0) == pytest.approx(16093.4 / 900.0)  # no wait: VMT / VHT
    assert math.isnan(speed_with_entry_wait(0.0, 0.0, 0.0))  # a class that never drove has no speed
