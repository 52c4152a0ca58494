"""The subcommands of one run: ``rampgame run``, ``launch``, ``drive`` and ``smoke`` (each an ``add_*`` for the
``rampgame`` command's table, rampgame_bringup.cli, and its handler), and the exit codes of every subcommand
(:func:`guarded`, :func:`execute_run`)."""

from __future__ import annotations

import argparse
import signal
import sys
from collections.abc import Callable
from pathlib import Path
from typing import TypeVar

from rampgame_run.direct import run_direct_mode
from rampgame_run.options import add_run_arguments, config_from
from rampgame_run.ros_mode import run_ros_mode
from rampgame_run.run_config import RunConfig
from sumo_bridge.scenario import ScenarioConfig

T = TypeVar("T")


def _run(args: argparse.Namespace) -> int:
    config = config_from(args, args.demand, args.penetration, args.seed, args.out)
    config.validate()  # before anything is written
    return execute_run(config)


def _launch(args: argparse.Namespace) -> int:
    from rampgame_run.graph import GraphSpec, start

    spec = GraphSpec.read(args.spec)
    with open(spec.out / "graph.log", "w") as log:
        graph = start(spec, log)
        try:
            code = graph.wait()
        except KeyboardInterrupt:
            graph.stop()
            raise
    print(f"the graph ended with exit code {code}; logs in {spec.out}")
    return 0 if code == 0 else 1


def _drive(args: argparse.Namespace) -> int:
    from rampgame_run.drive import run_drive

    scenario = ScenarioConfig.from_yaml(args.config) if args.config else None
    config = RunConfig.cell(args.demand, args.penetration, args.seed, args.out, args.duration, scenario)
    metrics = run_drive(config, args.vehicle, gui=not args.no_gui)
    if metrics is None:
        return 130
    print(f"{metrics['human_vehicle']} driven for {metrics['human_steps']} steps; collisions {metrics['collisions']}"
          f" -> {args.out / 'metrics.json'}, bag {args.out / 'bag'}")
    return 0


def _smoke(args: argparse.Namespace) -> int:
    from rampgame_run.smoke import run_smoke

    result = run_smoke(Path(args.out), flow_veh_per_h=args.flow, duration=args.duration, seed=args.seed)
    print(f"smoke: {result.demanded} demanded, {result.inserted} inserted, {result.arrived} arrived, "
          f"{result.collisions} collisions, network empty at t = {result.sim_time:.2f} s")
    return 0 if result.arrived == result.demanded and result.collisions == 0 else 1


def add_run(sub) -> None:
    """``rampgame run``: one scenario into DIR/metrics.json."""
    run = sub.add_parser("run", help="run one scenario into DIR/metrics.json")
    run.add_argument("--demand", type=float, required=True, help="veh/h, e.g. 1400, 2400, 3400")
    run.add_argument("--penetration", type=float, required=True, help="CAV share in [0, 1]")
    run.add_argument("--seed", type=int, default=1, help="random seed of demand, drivers, radar and V2V (default 1)")
    run.add_argument("--bag", type=Path, help="record every topic to this MCAP rosbag2 folder (ros mode)")
    run.add_argument("--dashboard", action="store_true", help="ros mode: a live line (sim time, real-time "
                     "factor, vehicles, CAVs controlled, games/s, collisions) on the terminal")
    run.add_argument("--out", type=Path, required=True, help="output folder (metrics.json, logs, SUMO outputs)")
    add_run_arguments(run)
    run.set_defaults(handler=_run)


def add_launch(sub) -> None:
    """``rampgame launch``: a run's graph again from its specification."""
    launch = sub.add_parser("launch", help="start a run's ROS graph again from its specification (the graph.json "
                            "rampgame run --mode ros writes): one process per node, or composed")
    launch.add_argument("spec", type=Path, help="a graph specification, DIR/graph.json")
    launch.set_defaults(handler=_launch)


def add_drive(sub) -> None:
    """``rampgame drive``: drive one vehicle yourself among the CAVs."""
    drive = sub.add_parser("drive", help="drive one vehicle yourself among the CAVs, in real time, in sumo-gui")
    drive.add_argument("--vehicle", help="vehicle to drive (default: the first legacy ramp vehicle after 8 s)")
    drive.add_argument("--demand", type=float, default=2400.0, help="veh/h (default 2400)")
    drive.add_argument("--penetration", type=float, default=0.7, help="CAV share (default 0.7)")
    drive.add_argument("--seed", type=int, default=1, help="random seed (default 1)")
    drive.add_argument("--duration", type=float, default=120.0, help="demand window, s (default 120)")
    drive.add_argument("--config", type=Path, help="scenario YAML (default: the calibrated scenario)")
    drive.add_argument("--no-gui", action="store_true", help="without sumo-gui (e.g. with RViz/Foxglove only)")
    drive.add_argument("--out", type=Path, default=Path("results/drive"), help="output folder (default results/drive)")
    drive.set_defaults(handler=_drive)


def add_smoke(sub) -> None:
    """``rampgame smoke``: a short all-legacy SUMO scenario."""
    smoke = sub.add_parser("smoke", help="a short all-legacy SUMO scenario (checks the stack)")
    smoke.add_argument("--flow", type=float, default=1400.0, help="demand, veh/h (default 1400)")
    smoke.add_argument("--duration", type=float, default=120.0, help="demand window, s (default 120)")
    smoke.add_argument("--seed", type=int, default=1, help="random seed (default 1)")
    smoke.add_argument("--out", default="results/smoke", help="output folder (default results/smoke)")
    smoke.set_defaults(handler=_smoke)


def execute_run(config: RunConfig) -> int:
    """Run a validated configuration and say how it went: exit code 0, or 1 with ``out/FAILED`` naming why."""
    try:
        metrics = run_ros_mode(config) if config.mode == "ros" else run_direct_mode(config)
    except (RuntimeError, ValueError, OSError) as error:
        return _run_failed(config.out, error)
    (config.out / "FAILED").unlink(missing_ok=True)  # left by an earlier attempt
    print(f"ramp {metrics['ramp']['avg_speed_mps']:.2f} m/s, mainline {metrics['mainline']['avg_speed_mps']:.2f} m/s, "
          f"collisions {metrics['collisions']}, sim {metrics['sim_time_s']:.0f} s in {metrics['wall_time_s']:.0f} s "
          f"-> {config.out / 'metrics.json'}", flush=True)
    return 0


def _run_failed(out: Path, error: Exception) -> int:
    """A run that failed after its inputs were accepted: one line naming the cause and where its logs are,
    ``out/FAILED`` holding the cause (so nobody mistakes the partial output for a result); exit code 1."""
    cause = " ".join(str(error).split()) or type(error).__name__
    try:
        out.mkdir(parents=True, exist_ok=True)
        (out / "FAILED").write_text(cause + "\n")
    except OSError:
        pass  # the cause may be the folder itself; the message below still names it
    print(f"rampgame: the run failed: {cause} (partial output and logs in {out}, marked by {out / 'FAILED'})",
          file=sys.stderr)
    return 1


def _interrupt(signum, frame) -> None:
    raise KeyboardInterrupt(f"signal {signum}")


def guarded(command: Callable[[T], int], argument: T) -> int:
    """``command(argument)``'s exit code; bad input is 2 with its message, an interruption 130."""
    # a closed terminal or a kill ends a ROS run like Ctrl-C does: the graph is stopped, not left behind
    for signum in (signal.SIGTERM, signal.SIGHUP):
        signal.signal(signum, _interrupt)
    try:
        return command(argument)
    except ValueError as error:
        print(f"rampgame: {error}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("rampgame: interrupted", file=sys.stderr)
        return 130
