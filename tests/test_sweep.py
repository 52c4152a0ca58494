"""The sweep runner: grid, skip of finished runs, failed runs reported, report and plots."""

from __future__ import annotations

import csv
import subprocess

from conftest import REPO


def _sweep(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run(["python", "-m", "rampgame_bringup.cli", "sweep", *args], capture_output=True, text=True,
                          timeout=900, cwd=REPO)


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
    assert "Table 4" in report and "(9.07)" in report and "(167.5)" in report
    for png in ("fig4_speed.png", "fig5_fuel.png", "vs_penetration.png", "time_space.png"):
        assert (out / png).stat().st_size > 10_000
    logs = sorted(out.glob("runs/*/run.log"))
    stamps = [p.stat().st_mtime_ns for p in logs]
    again = _sweep(*args)
    assert again.returncode == 0
    assert [p.stat().st_mtime_ns for p in logs] == stamps, "finished runs were run again"


def test_failing_runs_are_reported_and_do_not_stop_the_sweep(tmp_path):
    broken = tmp_path / "broken.yaml"
    broken.write_text(f"network:\n  net_file: {tmp_path / 'missing.net.xml'}\n")
    out = tmp_path / "sweep"
    result = _sweep("--demands", "1400", "--penetrations", "0,0.3", "--duration", "10", "--mode", "direct",
                    "--jobs", "2", "--config", str(broken), "--out", str(out))
    assert result.returncode == 1
    rows = list(csv.DictReader(open(out / "results.csv")))
    assert len(rows) == 2 and all(r["status"].startswith("failed") for r in rows)
    assert "run failed, log:" in result.stderr
    assert "does not exist" in (out / "runs" / "d1400_p0_s1" / "run.log").read_text()
    assert "failed" in (out / "report.md").read_text()


def test_bad_input_is_exit_code_2_and_writes_nothing(tmp_path):
    out = tmp_path / "nothing"
    result = _sweep("--penetrations", "0,1.5", "--out", str(out))
    assert result.returncode == 2 and "penetration" in result.stderr
    assert not out.exists()
