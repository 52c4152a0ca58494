"""The sweep runner: grid, skip of finished runs, failed runs reported, report and plots."""

from __future__ import annotations

import csv
import json
import os
import subprocess
import time

from conftest import REPO

from rampgame_run.results import read_wall_time
from rampgame_run.run_config import RunConfig
from rampgame_experiments.sweep import SweepSpec


def _sweep(*args: str, env: dict | None = None) -> subprocess.CompletedProcess:
    return subprocess.run(["python", "-m", "rampgame_bringup.cli", "sweep", *args], capture_output=True, text=True,
                          timeout=900, cwd=REPO, env=env)


def test_small_grid_report_and_skip(tmp_path):
    out = tmp_path / "sweep"
    args = ["--demands", "1400,3400", "--penetrations", "0,1", "--duration", "20", "--mode", "direct",
            "--jobs", "2", "--out", str(out)]
    first = _sweep(*args)
    assert first.returncode == 0, first.stderr
    rows = list(csv.DictReader(open(out / "results.csv")))
    assert len(rows) == 4 and all(r["status"] == "ok" for r in rows)
    assert "ETA" in first.stderr
    report = (out / "report.md").read_text()
    # each cell is our number from results.csv beside the paper's (Table 4: 19.01 m/s and 18.9 m/s at 100 %,
    # congested; Table 5: 167.5 g/mile at 0 %)
    cell = {(r["demand"], r["penetration"]): r for r in rows}
    full, none = cell[("3400.0", "1.0")], cell[("3400.0", "0.0")]
    assert f"| {float(full['ramp_avg_speed_mps']):.2f} (19.01) |" in report
    assert f"| {float(full['mainline_avg_speed_mps']):.2f} (18.9) |" in report
    assert f"| {float(none['ramp_fuel_g_per_mile']):.2f} (167.5) |" in report
    for png in ("fig4_speed.png", "fig5_fuel.png", "vs_penetration.png", "time_space.png"):
        assert (out / png).stat().st_size > 10_000
    logs = sorted(out.glob("runs/*/run.log"))
    stamps = [p.stat().st_mtime_ns for p in logs]
    seconds, ran = (out / "sweep_wall_time_s.txt").read_text().split()
    assert ran == "4" and float(seconds) > 0
    own = sum(float(r["wall_time_s"]) for r in rows)
    assert f"Sweep wall time: {float(seconds):.1f} s for the 4 run(s) its last invocation ran, of 4; the runs' own " \
        f"wall times sum to {own:.0f} s." in report
    again = _sweep(*args)
    assert again.returncode == 0
    assert [p.stat().st_mtime_ns for p in logs] == stamps, "finished runs were run again"
    # collecting finished runs keeps the wall time of the invocation that ran them
    assert (out / "sweep_wall_time_s.txt").read_text().split() == [seconds, ran]


def test_a_crashing_scenario_is_reported_and_the_sweep_goes_on(tmp_path):
    # the strategy crashes at its first decision: the runs with CAVs fail, the all-legacy run does not
    out = tmp_path / "sweep"
    env = {**os.environ, "PYTHONPATH": f"{REPO / 'tests'}{os.pathsep}{os.environ.get('PYTHONPATH', '')}"}
    result = _sweep("--demands", "1400", "--penetrations", "0,0.3", "--duration", "10", "--mode", "direct",
                    "--jobs", "2", "--strategy", "crashing_strategy:CrashingStrategy", "--out", str(out), env=env)
    assert result.returncode == 1
    rows = {r["penetration"]: r for r in csv.DictReader(open(out / "results.csv"))}
    assert rows["0.0"]["status"] == "ok" and rows["0.3"]["status"].startswith("failed")
    assert "run failed, log:" in result.stderr
    run_log = (out / "runs" / "d1400_p0.3_s1" / "run.log").read_text()
    assert "deliberate crash of a user strategy" in run_log
    assert "Traceback" not in run_log and run_log.count("rampgame: the run failed:") == 1  # one line, no traceback
    assert (out / "runs" / "d1400_p0.3_s1" / "FAILED").read_text().strip() == "deliberate crash of a user strategy"
    assert "failed" in (out / "report.md").read_text()
    assert "rampgame: run d=1400 p=0.3 s=1 failed" in result.stderr  # the failed cell is named


def test_bad_input_is_exit_code_2_and_writes_nothing(tmp_path):
    out = tmp_path / "nothing"
    result = _sweep("--penetrations", "0,1.5", "--out", str(out))
    assert result.returncode == 2 and "penetration" in result.stderr
    assert not out.exists()


def test_safety_table_gains_against_the_grid_baseline(tmp_path):
    from rampgame_experiments.safety import safety_report
    from rampgame_run.results import CSV_COLUMNS, write_csv

    def row(p, ramp, mainline, **extra):
        values = {c: 0 for c in CSV_COLUMNS}
        values.update({"demand": 3400.0, "penetration": p, "seed": 1, "status": "ok", "ramp_avg_speed_mps": ramp,
                       "mainline_avg_speed_mps": mainline, "min_ttc_s": 2.5, "emergency_brakes": 4, **extra})
        return values

    for name, rows in {"grid": [row(0.0, 10.0, 15.0), row(1.0, 20.0, 18.0, emergency_brakes=2)],
                       "degraded": [row(1.0, 15.0, 16.5, min_ttc_s=1.25),
                                    {"demand": 3400.0, "penetration": 1.0, "seed": 2, "status": "failed (1)"}]}.items():
        (tmp_path / name).mkdir()
        write_csv(tmp_path / name / "results.csv", rows)
    table = safety_report(tmp_path)
    assert "| grid | 3400 | 100 % | 1 (0) | 0 (0) | 0 (0) | 2.50 | 2.0, 2 (0) | +100.0 % | +20.0 % |" in table
    assert "| degraded | 3400 | 100 % | 2 (1) | 0 (0) | 0 (0) | 1.25 | 4.0, 4 (0) | +50.0 % | +10.0 % |" in table
    assert "4 runs, 1 failed, 0 collisions, 0 teleports." in table


def test_a_terminated_sweep_stops_its_runs_and_starts_no_more(tmp_path):
    out = tmp_path / "sweep"
    sweep = subprocess.Popen(["python", "-m", "rampgame_bringup.cli", "sweep", "--demands", "3400",
                              "--penetrations", "0,0.3,0.7,1", "--duration", "600", "--mode", "direct", "--jobs", "2",
                              "--out", str(out)], cwd=REPO, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 120
    while len(list(out.glob("runs/*/run.log"))) < 2 and time.monotonic() < deadline:
        try:  # bounded: wake up on the sweep's exit or every 0.1 s to look for the runs' folders
            sweep.wait(timeout=0.1)
        except subprocess.TimeoutExpired:
            pass
    assert len(list(out.glob("runs/*/run.log"))) == 2
    sweep.terminate()
    assert sweep.wait(timeout=60) != 0
    left = subprocess.run(["pgrep", "-f", f"--out {out}/runs/"], capture_output=True, text=True).stdout.split()
    assert not left, "runs outlived their sweep"
    assert len(list(out.glob("runs/*"))) == 2  # no run started after the signal


def test_two_strategies_side_by_side_on_one_baseline(tmp_path):
    out = tmp_path / "sweep"
    done = _sweep("--demands", "3400", "--penetrations", "0,1", "--duration", "20", "--mode", "direct", "--jobs", "2",
                  "--strategies", "game_theory_eco,fifo", "--out", str(out))
    assert done.returncode == 0, done.stderr
    rows = list(csv.DictReader(open(out / "results.csv")))
    assert [(r["strategy"], r["penetration"]) for r in rows] == [("", "0.0"), ("game_theory_eco", "1.0"),
                                                                 ("fifo", "1.0")]
    assert all(r["status"] == "ok" and r["collisions"] == "0" for r in rows)
    eco = json.loads((out / "runs" / "game_theory_eco" / "d3400_p1_s1" / "metrics.json").read_text())
    assert eco["strategy"] == "game_theory" and eco["strategy_parameters"]["eco_weight"] == 1.0
    fifo = json.loads((out / "runs" / "fifo" / "d3400_p1_s1" / "metrics.json").read_text())
    assert fifo["strategy"] == "fifo" and fifo["strategy_parameters"]["eco_weight"] == 0.0
    assert (out / "runs" / "no_cavs" / "d3400_p0_s1" / "metrics.json").exists()
    report = (out / "report.md").read_text()
    assert "## Strategies side by side" in report
    assert "| 3400 | 100% | game_theory_eco |" in report and "| 3400 | 100% | fifo |" in report
    assert (out / "strategies.png").stat().st_size > 10_000
    twice = _sweep("--demands", "3400", "--penetrations", "0,1", "--duration", "20", "--mode", "direct",
                   "--strategies", "fifo,fifo", "--out", str(out))
    assert twice.returncode == 2 and "twice" in twice.stderr


def test_a_grid_per_variant_with_the_overrides_in_results_and_report(tmp_path):
    out, variants = tmp_path / "sweep", tmp_path / "variants.yaml"
    variants.write_text("variants:\n  - {}\n  - {vehicles.max_speed: 15.0, strategy.desired_speed: 15.0}\n")
    done = _sweep("--demands", "1400", "--penetrations", "0,1", "--duration", "20", "--mode", "direct",
                  "--jobs", "2", "--variants", str(variants), "--set", "v2v.delay_steps=2", "--out", str(out))
    assert done.returncode == 0, done.stderr
    rows = list(csv.DictReader(open(out / "results.csv")))
    assert [(r["variant"], r["penetration"], r["vehicles.max_speed"], r["v2v.delay_steps"]) for r in rows] == \
        [("0", "0.0", "", "2"), ("0", "1.0", "", "2"), ("1", "0.0", "15.0", "2"), ("1", "1.0", "15.0", "2")]
    assert all(r["status"] == "ok" for r in rows)
    # a lower top speed is a slower ramp, in the runs without and with CAVs
    speed = {(r["variant"], r["penetration"]): float(r["ramp_avg_speed_mps"]) for r in rows}
    assert speed[("1", "0.0")] < speed[("0", "0.0")] and speed[("1", "1.0")] < 15.01 < speed[("0", "1.0")]
    assert sorted(p.parent.parent.name for p in out.glob("runs/v*/d*_s1/metrics.json")) == \
        ["v000", "v000", "v001", "v001"]
    report = (out / "report.md").read_text()
    assert "Parameters overridden (variant 0, Tables 4-5): v2v.delay_steps=2." in report
    assert "## Variants" in report and "| 1 | 1400 | 100% | 1 |" in report
    assert "vehicles.max_speed=15.0, strategy.desired_speed=15.0, v2v.delay_steps=2 |" in report
    # each variant's ramp gains against its own 0 % row, its collisions and its longest CAV zone-end wait
    line = next(ln for ln in report.splitlines() if ln.startswith("| 1 | 1400 | 100% | 1 |")).split(" | ")
    gain = 100.0 * (speed[("1", "1.0")] / speed[("1", "0.0")] - 1.0)
    waited = {r["variant"]: float(r["cav_max_zone_end_wait_s"]) for r in rows if r["penetration"] == "1.0"}
    assert line[12] == f"{gain:+.1f}" and line[14:16] == ["0", f"{waited['1']:.1f}"]
    assert next(ln for ln in report.splitlines() if ln.startswith("| 1 | 1400 | 0% | 1 |")).split(" | ")[12:16] == \
        ["–", "–", "0", "–"]
    entry_wait = {(r["variant"], r["penetration"]): float(r["ramp_entry_wait_s"]) for r in rows}
    assert line[6] == f"{entry_wait[('1', '1.0')]:.1f}" and all(w >= 0.0 for w in entry_wait.values())


def test_the_wall_time_file_in_both_forms(tmp_path):
    path = tmp_path / "sweep_wall_time_s.txt"
    assert read_wall_time(path) is None
    path.write_text("2430.2\n")  # before issue 50: the seconds alone
    assert read_wall_time(path) == (2430.2, None)
    path.write_text("812.5 28\n")
    assert read_wall_time(path) == (812.5, 28)


def test_a_sweep_says_how_long_it_will_take_before_it_starts(tmp_path):
    from rampgame_experiments.sweep import RUN_SECONDS, estimate

    base = RunConfig.cell(3400.0, 0.0, 1, tmp_path, mode="direct")
    spec = SweepSpec({"game_theory": base}, (1400.0, 3400.0), (0.0, 0.3), (1, 2, 3, 4, 5), tmp_path, jobs=2)
    cells = spec.cells()
    # 10 runs at 3400 (98 s each) and 10 at 1400 (1400 / 3400 of it), on 2 cores
    minutes = RUN_SECONDS[("direct", "processes")] * (10 + 10 * 1400 / 3400) / 2 / 60
    assert f"sweep: 20 runs, 20 to run on 2 parallel run(s): about {minutes:.0f} min" in estimate(spec, cells)
    finished = spec.folder_of(cells[0])
    finished.mkdir(parents=True)
    (finished / "metrics.json").write_text("{}")
    assert "20 runs, 19 to run" in estimate(spec, cells)
    days = SweepSpec({"game_theory": base}, (3400.0,), (0.3,), tuple(range(1, 5001)), tmp_path, jobs=2)
    assert "days" in estimate(days, days.cells())


def test_a_progress_line_says_how_far_a_run_is():
    from sumo_bridge.progress import Progress

    assert Progress(600.0, 1800.0, 612, 1700, 41).line(60.0) == (
        "t = 600 s of 1800 s of demand: 612 of 1700 vehicles in, 41 in the network; 10.0x real time, 60 s so far")
    assert "clearing the network" in Progress(1850.0, 1800.0, 1700, 1700, 12).line(200.0)
