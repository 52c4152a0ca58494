"""rampgame sweep --cluster: the runs as tasks on a real Dask scheduler with two workers on localhost."""

from __future__ import annotations

import csv
import socket
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path

import pytest

from conftest import REPO

GRID = ["--demands", "1400,3400", "--penetrations", "0,1", "--duration", "20", "--mode", "direct"]
DIFFERS_BY_PLACE = ("wall_time_s", "run_dir")  # all else must be equal


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture
def scheduler(tmp_path: Path) -> Iterator[tuple[str, list[Path]]]:
    """A Dask scheduler and two one-thread workers on localhost: (address, the workers' log files)."""
    address = f"tcp://127.0.0.1:{_free_port()}"
    dask = [str(Path(sys.executable).with_name("dask"))]
    logs = [tmp_path / f"{name}.log" for name in ("scheduler", "worker1", "worker2")]
    commands = [dask + ["scheduler", "--host", "127.0.0.1", "--port", address.rsplit(":", 1)[1], "--no-dashboard"]]
    commands += [dask + ["worker", address, "--nthreads", "1", "--no-dashboard", "--name", f"w{i}",
                         "--local-directory", str(tmp_path / f"w{i}")] for i in (1, 2)]
    processes = []
    try:
        for command, log in zip(commands, logs):
            processes.append(subprocess.Popen(command, stdout=log.open("w"), stderr=subprocess.STDOUT))
        from distributed import Client

        with Client(address, timeout=60) as client:
            client.wait_for_workers(2, timeout=60)
        yield address, logs[1:]
    finally:
        for process in reversed(processes):
            process.terminate()
        for process in processes:
            try:
                process.wait(timeout=30)
            except subprocess.TimeoutExpired:
                process.kill()


def _sweep(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "rampgame_bringup.cli", "sweep", *args], capture_output=True,
                          text=True, timeout=900, cwd=REPO)


def _rows(path: Path) -> list[dict]:
    return [{k: v for k, v in row.items() if k not in DIFFERS_BY_PLACE} for row in csv.DictReader(open(path))]


def test_a_sweep_on_a_dask_cluster_gives_the_local_pools_results(scheduler, tmp_path):
    address, worker_logs = scheduler
    local = _sweep(*GRID, "--jobs", "2", "--out", str(tmp_path / "local"))
    assert local.returncode == 0, local.stderr
    on_cluster = _sweep(*GRID, "--cluster", address, "--out", str(tmp_path / "cluster"))
    assert on_cluster.returncode == 0, on_cluster.stderr
    assert f"cluster {address}: 2 workers" in on_cluster.stderr and "ETA" in on_cluster.stderr
    rows = _rows(tmp_path / "cluster" / "results.csv")
    assert len(rows) == 4 and all(r["status"] == "ok" for r in rows)
    assert rows == _rows(tmp_path / "local" / "results.csv")
    assert (tmp_path / "cluster" / "report.md").is_file()
    # resumed like the local pool: a second sweep finds every metrics.json and runs nothing
    logs = sorted((tmp_path / "cluster").glob("runs/*/run.log"))
    stamps = [p.stat().st_mtime_ns for p in logs]
    again = _sweep(*GRID, "--cluster", address, "--out", str(tmp_path / "cluster"))
    assert again.returncode == 0 and [p.stat().st_mtime_ns for p in logs] == stamps


def test_an_unreachable_scheduler_is_a_clear_error(tmp_path):
    started = time.monotonic()
    result = _sweep(*GRID, "--cluster", f"tcp://127.0.0.1:{_free_port()}", "--out", str(tmp_path / "x"))
    assert result.returncode == 2 and "no Dask scheduler reachable at" in result.stderr
    assert "Traceback" not in result.stderr and time.monotonic() - started < 120
