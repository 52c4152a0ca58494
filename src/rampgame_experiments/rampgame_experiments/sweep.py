"""The paper's grid: every (demand, penetration, seed) as a run in a fresh process of its own, for one
strategy or several side by side (the all-legacy baseline, which runs no strategy, once for all), and
once per variant of the parameters (``--set``, variant files: :mod:`rampgame_experiments.overrides`).

Runs go in parallel (``jobs`` local processes, or the workers of a Dask distributed scheduler
with ``cluster``), each ROS run on a DDS domain of its own; a run that fails is reported with
its log and the sweep goes on; a run whose metrics.json exists is skipped unless ``force``.
Results land in ``out/results.csv``, one row per run. On a cluster every worker runs in a
sourced workspace of the same checkout and sees ``out`` at the same path (a shared folder):
see docs/cluster.md.
"""

from __future__ import annotations

import dataclasses
import itertools
import json
import signal
import subprocess
import sys
import threading
import time
from collections.abc import Iterable
from concurrent.futures import ThreadPoolExecutor, as_completed
from dataclasses import dataclass
from pathlib import Path

import yaml

from rampgame_run.fresh_process import start_run
from rampgame_experiments.overrides import Variant, apply
from rampgame_run.results import VARIANTS_FILE, WALL_TIME_FILE, row_of, write_csv
from rampgame_run.run_config import RunConfig
from rampgame_cav.strategy.registry import strategy_folder


CLUSTER_CONNECT_TIMEOUT_S = 10  # s to reach the scheduler
# Wall time of one 30-minute run at 3400 veh/h on one core of this 2-core machine, measured (docs/architecture.md:
# direct mode about 98 s; the composed graph 1.65x and separate processes about 2.2x direct): the estimate a sweep
# prints before it starts, taken to scale with the demand window and the demand.
RUN_SECONDS = {("direct", "processes"): 98.0, ("ros", "composed"): 162.0, ("ros", "processes"): 216.0}


@dataclass(frozen=True)
class Cell:
    """One run of a sweep: a strategy ("" without CAVs) at a demand, penetration and seed, in a variant."""

    strategy: str
    demand: float
    penetration: float
    seed: int
    variant: int = 0


@dataclass(frozen=True)
class SweepSpec:
    """A grid of runs: each strategy's base configuration at every (demand, penetration, seed).

    ``bases`` maps a strategy's name (as the user gave it: a preset keeps its name) to its base run; the
    first is the reference of the report's Tables 4-5. Runs without CAVs run no strategy: once, with the first.
    The grid runs once per variant (parameter overrides of every base; the first: the report's Tables 4-5).
    """

    bases: dict[str, RunConfig]
    demands: tuple[float, ...]
    penetrations: tuple[float, ...]
    seeds: tuple[int, ...]
    out: Path
    jobs: int
    force: bool = False
    cluster: str | None = None  # address of a Dask scheduler (tcp://host:port); None: local processes
    variants: tuple[Variant, ...] = ({},)

    def cells(self) -> list[Cell]:
        """Every run of the grid, slowest (congested, many CAVs) first for a better ETA."""
        names = list(self.bases)
        grid = [Cell(name if penetration > 0 else "", demand, penetration, seed, variant)
                for variant, demand, penetration, seed in itertools.product(
                    range(len(self.variants)), self.demands, self.penetrations, self.seeds)
                for name in (names if penetration > 0 else names[:1])]
        return sorted(grid, key=lambda c: (-c.demand, -c.penetration, c.seed, c.variant,
                                           names.index(c.strategy or names[0])))

    def base_of(self, cell: Cell) -> RunConfig:
        """The base run of a cell's strategy (the first strategy's for a run without CAVs), in its variant."""
        return apply(self.bases[cell.strategy or next(iter(self.bases))], self.variants[cell.variant])

    def folder_of(self, cell: Cell) -> Path:
        """Folder of one run: ``runs/d…_p…_s…``, under the strategy's name when several are compared and under
        ``vNNN`` (the variant's index) when there are several variants."""
        folder = self.out / "runs"
        if len(self.bases) > 1:
            folder /= strategy_folder(cell.strategy) if cell.strategy else "no_cavs"
        if len(self.variants) > 1:
            folder /= f"v{cell.variant:03d}"
        return folder / f"d{cell.demand:g}_p{cell.penetration:g}_s{cell.seed}"

    def override_keys(self) -> list[str]:
        """Every parameter some variant overrides, sorted (results.csv's last columns)."""
        return sorted({key for variant in self.variants for key in variant})


def _identity(spec: SweepSpec, cell: Cell) -> dict:
    """The columns that say which run a row is: its cell, its variant and the values the variant overrides."""
    return {"demand": cell.demand, "penetration": cell.penetration, "seed": cell.seed, "strategy": cell.strategy,
            "variant": cell.variant, **spec.variants[cell.variant]}


_RUNNING: set[subprocess.Popen] = set()  # the runs in progress, stopped with the sweep
_STARTING = threading.Lock()  # a run starts and is registered, or the sweep stops: never in between
_STOPPING = threading.Event()


def _one(spec: SweepSpec, cell: Cell) -> dict:
    folder = spec.folder_of(cell)
    metrics_file = folder / "metrics.json"
    if not (metrics_file.exists() and not spec.force):
        folder.mkdir(parents=True, exist_ok=True)
        with open(folder / "run.log", "w") as log:
            with _STARTING:
                if _STOPPING.is_set():
                    return {**_identity(spec, cell), "status": "not started (sweep stopped)", "run_dir": str(folder)}
                process = start_run(spec.base_of(cell).for_cell(cell.demand, cell.penetration, cell.seed, folder),
                                    log)
                _RUNNING.add(process)
            try:
                code = process.wait()
            finally:
                _RUNNING.discard(process)
        if code != 0 or not metrics_file.exists():
            return {**_identity(spec, cell), "status": f"failed ({code})", "run_dir": str(folder)}
    return row_of(json.loads(metrics_file.read_text()), _identity(spec, cell), folder)


def run_sweep(spec: SweepSpec, progress=sys.stderr) -> list[dict]:
    """Run the grid and write results.csv; returns the rows (failed runs included)."""
    cells = spec.cells()
    spec.out.mkdir(parents=True, exist_ok=True)
    if spec.override_keys():
        (spec.out / VARIANTS_FILE).write_text(yaml.safe_dump({"variants": [dict(v) for v in spec.variants]},
                                                             sort_keys=False))
    print(estimate(spec, cells), file=progress, flush=True)
    to_run = len(_to_run(spec, cells))
    rows, start = [], time.monotonic()
    if spec.cluster:
        _run_on_cluster(spec, cells, rows, start, progress)
    else:
        _run_locally(spec, cells, rows, start, progress)
    names = list(spec.bases)
    rows.sort(key=lambda r: (r["variant"], r["demand"], r["penetration"], names.index(r["strategy"] or names[0]),
                             r["seed"]))
    write_csv(spec.out / "results.csv", rows, spec.override_keys())
    if to_run:  # a sweep that only collects finished runs keeps the wall time of the one that ran them
        (spec.out / WALL_TIME_FILE).write_text(f"{time.monotonic() - start:.1f} {to_run}\n")
    return rows


def _to_run(spec: SweepSpec, cells: list[Cell]) -> list[Cell]:
    """The cells without a finished run (all of them with ``force``)."""
    return [c for c in cells if spec.force or not (spec.folder_of(c) / "metrics.json").exists()]


def estimate(spec: SweepSpec, cells: list[Cell]) -> str:
    """How long the runs still to do will take at the measured rate (:data:`RUN_SECONDS`), said before they start."""
    todo = _to_run(spec, cells)
    seconds = 0.0
    for cell in todo:
        base = spec.base_of(cell)
        rate = RUN_SECONDS.get((base.mode, base.graph), RUN_SECONDS[("ros", "processes")])
        seconds += rate * base.scenario.demand.duration / 1800.0 * max(cell.demand, 1400.0) / 3400.0
    hours = seconds / (1 if spec.cluster else spec.jobs) / 3600.0
    span = (f"{hours * 3600:.0f} s" if hours < 1 / 60 else f"{hours * 60:.0f} min" if hours < 2
            else f"{hours:.1f} h" if hours < 48 else f"{hours / 24:.1f} days")
    where = f"the cluster at {spec.cluster}: about {span} of one core" if spec.cluster \
        else f"{spec.jobs} parallel run(s): about {span}"
    return (f"sweep: {len(cells)} runs, {len(todo)} to run on {where} at the measured rate of this 2-core "
            f"machine (each finished run is kept: a stopped sweep goes on where it stopped)")


def _run_locally(spec: SweepSpec, cells: list, rows: list[dict], start: float, progress) -> None:
    with ThreadPoolExecutor(max_workers=spec.jobs) as pool:
        futures = [pool.submit(_one, spec, cell) for cell in cells]
        try:
            _collect(as_completed(futures), rows, len(cells), start, progress)
        except KeyboardInterrupt:  # Ctrl-C, SIGTERM, SIGHUP: no new run starts, the running ones are stopped
            with _STARTING:
                _STOPPING.set()
                running = list(_RUNNING)
            pool.shutdown(wait=False, cancel_futures=True)
            for process in running:
                # rampgame run stops its graph on SIGTERM as on Ctrl-C; SIGINT would not reach a run that
                # inherited SIGINT ignored (a sweep started in the background of a non-interactive shell)
                process.send_signal(signal.SIGTERM)
            for process in running:
                process.wait()
            raise


def _run_on_cluster(spec: SweepSpec, cells: list, rows: list[dict], start: float, progress) -> None:
    """Each run a task on the scheduler's workers (``out`` made absolute: the workers' cwd is not ours)."""
    from distributed import Client, as_completed as completed_on_cluster

    spec = dataclasses.replace(spec, out=spec.out.resolve())
    try:
        client = Client(spec.cluster, timeout=CLUSTER_CONNECT_TIMEOUT_S)
    except (OSError, TimeoutError) as error:
        raise ValueError(f"no Dask scheduler reachable at {spec.cluster}: {error}") from error
    with client:
        print(f"cluster {spec.cluster}: {len(client.scheduler_info()['workers'])} workers", file=progress, flush=True)
        futures = [client.submit(_one, spec, cell, pure=False,
                                 key="rampgame-run-" + "-".join(spec.folder_of(cell).relative_to(spec.out).parts[1:]))
                   for cell in cells]
        try:
            _collect(completed_on_cluster(futures), rows, len(cells), start, progress)
        except KeyboardInterrupt:  # the runs not started are cancelled; running ones finish on their workers
            client.cancel(futures)
            raise


def _collect(completed: Iterable, rows: list[dict], total: int, start: float, progress) -> None:
    """Gather finished runs into ``rows`` as they complete, with a progress line each."""
    for done, future in enumerate(completed, start=1):
        row = future.result()
        rows.append(row)
        elapsed = time.monotonic() - start
        eta = elapsed / done * (total - done)
        bar = "#" * round(30 * done / total)
        status = row["status"] if row["status"] != "ok" else f"ramp {row['ramp_avg_speed_mps']:.2f} m/s"
        strategy = f" {row['strategy']}" if row["strategy"] else ""
        print(f"[{bar:<30}] {done}/{total}{strategy} d={row['demand']:g} p={row['penetration']:g} "
              f"s={row['seed']}: {status}; elapsed {elapsed:.0f} s, ETA {eta:.0f} s", file=progress, flush=True)
        if row["status"] != "ok":
            print(f"  run failed, log: {row['run_dir']}/run.log", file=progress, flush=True)
