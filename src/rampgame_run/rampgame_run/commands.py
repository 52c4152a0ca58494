"""The subcommands of one run: ``rampgame run``, ``launch``, ``drive`` and ``smoke`` (each an ``add_*`` for the
``rampgame`` command's table, rampgame_bringup.cli, and its handler)."""

from __future__ import annotations

import argparse
from pathlib import Path

from rampgame_run.options import add_run_arguments, config_from
from rampgame_run.runner import RunConfig, execute_run
from sumo_bridge.scenario import ScenarioConfig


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
