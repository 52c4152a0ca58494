"""The ``rampgame`` command line: run one scenario, sweep the paper's grid, report, analyse a bag.

Exit codes: 0 success, 1 a run failed, 2 bad input (the message names the field and the
allowed range; nothing is written).
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import sys
from pathlib import Path

from rampgame_bringup.runner import GRAPHS, MODES, RunConfig, execute_run, guarded
from rampgame_cav.strategy import StrategyConfig
from rampgame_cav.strategy.registry import resolve_preset
from sumo_bridge.scenario import ScenarioConfig


def _add_run_arguments(parser: argparse.ArgumentParser, mode: str = "ros") -> None:
    parser.add_argument("--mode", choices=MODES, default=mode, help="ros: the DDS graph (see --graph); "
                        f"direct: the scenario run (SUMO, radar, V2V) and the agents in this process (default {mode})")
    parser.add_argument("--duration", type=float, default=1800.0, help="demand window, s (default 1800)")
    parser.add_argument("--config", type=Path, help="scenario YAML (default: the calibrated scenario)")
    parser.add_argument("--strategy", default="game_theory", help="strategy: game_theory, fifo, the preset "
                        "game_theory_eco (game_theory with strategy.eco_weight 1), policy:FILE (a policy trained "
                        "with rampgame train) or package.module:Class (default game_theory)")
    parser.add_argument("--strategy-config", type=Path, help="strategy parameter YAML (default: the paper's "
                        "Table 3 and docs/algorithm.md)")
    parser.add_argument("--fleets", type=int, default=1, help="cav_fleet nodes (partitions) in ros mode (default 1)")
    parser.add_argument("--graph", choices=GRAPHS, default="processes", help="ros mode: processes, one process per "
                        "node as ros2 run starts them; composed, every node in one process on one executor, still "
                        "over DDS (default processes)")
    parser.add_argument("--markers", action="store_true", help="ros mode: publish the game as MarkerArray on "
                        "/game_markers (recorded in the bag)")


def _config_from(args: argparse.Namespace, demand: float, penetration: float, seed: int, out: Path,
                 strategy_name: str | None = None) -> RunConfig:
    """The run the options describe (with ``strategy_name`` instead of ``--strategy`` if given): the scenario
    and strategy files read once, this cell's values applied."""
    scenario = ScenarioConfig.from_yaml(args.config) if args.config else None
    strategy = StrategyConfig.from_yaml(args.strategy_config) if args.strategy_config else StrategyConfig()
    strategy_name, strategy = resolve_preset(strategy_name or args.strategy, strategy)
    return RunConfig.cell(demand, penetration, seed, out, args.duration, scenario, strategy=strategy,
                          strategy_name=strategy_name, mode=args.mode, bag=getattr(args, "bag", None),
                          fleets=args.fleets, graph=args.graph, markers=args.markers,
                          dashboard=getattr(args, "dashboard", False))


def _run(args: argparse.Namespace) -> int:
    config = _config_from(args, args.demand, args.penetration, args.seed, args.out)
    config.validate()  # before anything is written
    return execute_run(config)


def _floats(text: str) -> tuple[float, ...]:
    try:
        return tuple(float(v) for v in text.split(",") if v)
    except ValueError as error:
        raise argparse.ArgumentTypeError(f"expected comma-separated numbers, got {text!r}") from error


def _ints(text: str) -> tuple[int, ...]:
    try:
        return tuple(int(v) for v in text.split(",") if v)
    except ValueError as error:
        raise argparse.ArgumentTypeError(f"expected comma-separated integers, got {text!r}") from error


def _names(text: str) -> tuple[str, ...]:
    return tuple(v.strip() for v in text.split(",") if v.strip())


def _sweep(args: argparse.Namespace) -> int:
    from rampgame_bringup.overrides import apply, grid_of, load_variants, parse_set
    from rampgame_bringup.report import write_report
    from rampgame_bringup.sweep import SweepSpec, run_sweep

    names = args.strategies or (args.strategy,)
    if len(set(names)) < len(names):
        raise ValueError(f"--strategies names a strategy twice: {','.join(names)}")
    bases = {name: _config_from(args, args.demands[0] if args.demands else 1400.0, 0.0, 1, args.out, name)
             for name in names}
    listed = load_variants(args.variants) if args.variants else [{}]
    variants = tuple({**listed_one, **set_one} for listed_one in listed
                     for set_one in grid_of([parse_set(text) for text in args.set]))
    for base in bases.values():
        for variant in variants:
            varied = apply(base, variant)
            for demand in args.demands:
                varied.for_cell(demand, 0.0, 1, args.out).validate()
            for penetration in args.penetrations:
                varied.for_cell(varied.scenario.demand.flow_veh_per_h, penetration, 1, args.out).validate()
    if args.jobs < 1:
        raise ValueError(f"--jobs must be >= 1, got {args.jobs}")
    spec = SweepSpec(bases, args.demands, args.penetrations, args.seeds, args.out, args.jobs, args.force,
                     args.cluster, variants)
    rows = run_sweep(spec)
    report = write_report(args.out)
    print(report.read_text())
    failed = [r for r in rows if r["status"] != "ok"]
    for r in failed:
        print(f"rampgame: run d={r['demand']:g} p={r['penetration']:g} s={int(r['seed'])} failed "
              f"({r['status']}), log: {r['run_dir']}/run.log", file=sys.stderr)
    return 1 if failed else 0


def _train(args: argparse.Namespace) -> int:
    from rampgame_bringup.merging_env import EnvConfig
    from rampgame_bringup.training import TrainConfig, train

    if args.jobs < 1:
        raise ValueError(f"--jobs must be >= 1, got {args.jobs}")
    if args.out.suffix != ".npz":
        raise ValueError(f"--out must name a .npz policy file, got {str(args.out)!r}")
    scenario = ScenarioConfig.from_yaml(args.config) if args.config else ScenarioConfig()
    strategy = StrategyConfig.from_yaml(args.strategy_config) if args.strategy_config else StrategyConfig()
    env = EnvConfig(demand=args.demand, duration=args.duration, end_time=args.end_time, scenario=scenario,
                    strategy=strategy)
    config = TrainConfig(seed=args.seed, generations=args.generations, population=args.population, elite=args.elite,
                         hidden=args.hidden, penetrations=args.penetrations, env=env)
    for penetration in config.penetrations:  # every episode's scenario checked before the search starts
        dataclasses.replace(env, penetration=penetration).scenario_for(args.seed)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    network = train(config, args.jobs, args.out.with_suffix(".csv"))
    network.provenance["command"] = (
        f"rampgame train --out {args.out} --seed {args.seed} --generations {args.generations} --population "
        f"{args.population} --elite {args.elite} --hidden {','.join(map(str, args.hidden))} --demand {args.demand:g} "
        f"--penetrations {','.join(f'{p:g}' for p in args.penetrations)} --duration {args.duration:g} "
        f"--end-time {args.end_time:g}"
        + (f" --config {args.config}" if args.config else "")
        + (f" --strategy-config {args.strategy_config}" if args.strategy_config else ""))
    network.save(args.out)
    print(f"policy written to {args.out} (history: {args.out.with_suffix('.csv')}); run it with "
          f"--strategy policy:{args.out}")
    return 0


def _sensitivity(args: argparse.Namespace) -> int:
    from rampgame_bringup.sensitivity import StudySpec, load_factors, run_study

    factors = tuple(load_factors(args.factors or default_factors_file()))
    if args.jobs < 1:
        raise ValueError(f"--jobs must be >= 1, got {args.jobs}")
    spec = StudySpec(_config_from(args, args.demand, 0.0, args.seed, args.out), factors, args.out,
                     args.trajectories, args.levels, args.seed, args.demand, args.jobs, args.cluster)
    spec.validate()
    print(run_study(spec).read_text())
    return 0


def default_factors_file() -> Path:
    """The shipped factors of the sensitivity study (config/sensitivity.yaml of rampgame_bringup)."""
    from ament_index_python.packages import get_package_share_directory

    return Path(get_package_share_directory("rampgame_bringup")) / "config" / "sensitivity.yaml"


def _launch(args: argparse.Namespace) -> int:
    from rampgame_bringup.graph import GraphSpec, start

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


def _report(args: argparse.Namespace) -> int:
    from rampgame_bringup.report import write_report

    if not (args.dir / "results.csv").is_file():
        raise ValueError(f"{args.dir} has no results.csv")
    print(write_report(args.dir).read_text())
    return 0


def _analyze(args: argparse.Namespace) -> int:
    import json

    from rampgame_bringup.analysis import metrics_from_bag

    if not (args.bag / "metadata.yaml").is_file():
        raise ValueError(f"{args.bag} is not a readable rosbag2 folder (no metadata.yaml)")
    if args.merge or args.time_space:
        from rampgame_bringup.merge_plots import plot_merge, plot_time_space

        if args.time_space:
            print(f"time-space diagram -> {plot_time_space(args.bag, args.time_space)}")
        if args.merge:
            plot = args.plot or args.bag.parent / f"merge_{args.merge}.png"
            print(json.dumps(plot_merge(args.bag, args.merge, plot), indent=2))
        return 0
    print(json.dumps(metrics_from_bag(args.bag), indent=2, sort_keys=True))
    return 0


def _drive(args: argparse.Namespace) -> int:
    from rampgame_bringup.drive import run_drive

    scenario = ScenarioConfig.from_yaml(args.config) if args.config else None
    config = RunConfig.cell(args.demand, args.penetration, args.seed, args.out, args.duration, scenario)
    metrics = run_drive(config, args.vehicle, gui=not args.no_gui)
    if metrics is None:
        return 130
    print(f"{metrics['human_vehicle']} driven for {metrics['human_steps']} steps; collisions {metrics['collisions']}"
          f" -> {args.out / 'metrics.json'}, bag {args.out / 'bag'}")
    return 0


def _safety(args: argparse.Namespace) -> int:
    from rampgame_bringup.safety import safety_report

    report = safety_report(args.dir)
    (args.dir / "safety.md").write_text(report)
    print(report)
    return 0


def _smoke(args: argparse.Namespace) -> int:
    from rampgame_bringup.smoke import run_smoke

    result = run_smoke(Path(args.out), flow_veh_per_h=args.flow, duration=args.duration, seed=args.seed)
    print(f"smoke: {result.demanded} demanded, {result.inserted} inserted, {result.arrived} arrived, "
          f"{result.collisions} collisions, network empty at t = {result.sim_time:.2f} s")
    return 0 if result.arrived == result.demanded and result.collisions == 0 else 1


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of every subcommand."""
    parser = argparse.ArgumentParser(prog="rampgame", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True)

    run = sub.add_parser("run", help="run one scenario into DIR/metrics.json")
    run.add_argument("--demand", type=float, required=True, help="veh/h, e.g. 1400, 2400, 3400")
    run.add_argument("--penetration", type=float, required=True, help="CAV share in [0, 1]")
    run.add_argument("--seed", type=int, default=1, help="random seed of demand, drivers, radar and V2V (default 1)")
    run.add_argument("--bag", type=Path, help="record every topic to this MCAP rosbag2 folder (ros mode)")
    run.add_argument("--dashboard", action="store_true", help="ros mode: a live line (sim time, real-time "
                     "factor, vehicles, CAVs controlled, games/s, collisions) on the terminal")
    run.add_argument("--out", type=Path, required=True, help="output folder (metrics.json, logs, SUMO outputs)")
    _add_run_arguments(run)
    run.set_defaults(handler=_run)

    sweep = sub.add_parser("sweep", help="the paper's grid into DIR/results.csv, report.md and plots")
    sweep.add_argument("--demands", type=_floats, default=(1400.0, 2400.0, 3400.0),
                       help="comma-separated demands, veh/h (default 1400,2400,3400)")
    sweep.add_argument("--penetrations", type=_floats, default=(0.0, 0.3, 0.7, 1.0),
                       help="comma-separated CAV shares in [0, 1] (default 0,0.3,0.7,1)")
    sweep.add_argument("--seeds", type=_ints, default=(1,),
                       help="comma-separated seeds; several give mean and 95 %% CI per cell (default 1)")
    sweep.add_argument("--jobs", type=int, default=os.cpu_count() or 1, help="parallel runs (default: cores)")
    sweep.add_argument("--cluster", metavar="ADDRESS", default=None,
                       help="run each cell as a task on the Dask scheduler at ADDRESS (e.g. tcp://host:8786); its "
                            "workers run in a sourced workspace and see --out at the same path (docs/cluster.md); "
                            "--jobs is then unused (default: local processes)")
    sweep.add_argument("--force", action="store_true", help="re-run finished runs")
    sweep.add_argument("--strategies", type=_names, default=(), help="comma-separated strategies to compare on the "
                       "same grid and seeds (e.g. game_theory,game_theory_eco,fifo; each as --strategy takes it, "
                       "--strategy-config applied to all); the report puts them side by side (default: --strategy)")
    sweep.add_argument("--set", action="append", default=[], metavar="KEY=VALUES",
                       help="override a parameter for the whole grid, e.g. demand.ramp_share=0.35,0.45 or "
                            "strategy.comfortable_decel=2.5; several values (or several --set) run the grid once "
                            "per combination; list values as YAML: demand.drivers.sigma=[[0.4,0.8],[0.5,0.9]]")
    sweep.add_argument("--variants", type=Path, metavar="FILE", help="YAML 'variants: [{KEY: VALUE, ...}, ...]': the "
                       "grid once per variant (combined with --set); a sweep writes its own to DIR/variants.yaml")
    sweep.add_argument("--out", type=Path, required=True,
                       help="output folder: runs/, results.csv, report.md, figures; finished runs are kept")
    _add_run_arguments(sweep)
    sweep.set_defaults(handler=_sweep)

    study = sub.add_parser("sensitivity", help="Morris elementary effects of the inputs the paper does not give "
                           "on the congested row's gains, through the sweep (docs/fidelity.md, \"What decides the "
                           "gains\")")
    study.add_argument("--factors", type=Path, help="factors YAML (default: the shipped config/sensitivity.yaml)")
    study.add_argument("--trajectories", type=int, default=4, help="Morris trajectories, each on its own seed "
                       "(default 4)")
    study.add_argument("--levels", type=int, default=4, help="Morris grid levels, even (default 4)")
    study.add_argument("--seed", type=int, default=1, help="the design's seed and the first trajectory's (default 1)")
    study.add_argument("--demand", type=float, default=3400.0, help="veh/h (default 3400, the congested row)")
    study.add_argument("--jobs", type=int, default=os.cpu_count() or 1, help="parallel runs (default: cores)")
    study.add_argument("--cluster", metavar="ADDRESS", default=None, help="run on the Dask scheduler at ADDRESS, as "
                       "rampgame sweep --cluster does (docs/cluster.md)")
    study.add_argument("--out", type=Path, required=True, help="output folder: a sweep per trajectory, design.csv, "
                       "effects.json, tornado.png, sensitivity.md; finished runs are kept")
    _add_run_arguments(study, mode="direct")
    study.set_defaults(handler=_sensitivity)

    from rampgame_bringup.training import TRAINING_DURATION, TRAINING_END_TIME, TrainConfig

    learn = sub.add_parser("train", help="train a policy for --strategy policy:FILE with the cross-entropy method "
                           "on the PettingZoo environment (docs/learning.md)")
    learn.add_argument("--out", type=Path, required=True, help="the policy file to write (.npz; the per-generation "
                       "history beside it as .csv)")
    learn.add_argument("--seed", type=int, default=TrainConfig.seed,
                       help=f"the search's seed (default {TrainConfig.seed})")
    learn.add_argument("--generations", type=int, default=TrainConfig.generations,
                       help=f"generations (default {TrainConfig.generations})")
    learn.add_argument("--population", type=int, default=TrainConfig.population,
                       help=f"candidates per generation (default {TrainConfig.population})")
    learn.add_argument("--elite", type=int, default=TrainConfig.elite,
                       help=f"the best candidates the next mean is made of (default {TrainConfig.elite})")
    learn.add_argument("--hidden", type=_ints, default=TrainConfig.hidden, help="hidden layer widths, comma-separated "
                       f"(default {','.join(map(str, TrainConfig.hidden))})")
    learn.add_argument("--demand", type=float, default=3400.0, help="the episodes' demand, veh/h (default 3400)")
    learn.add_argument("--penetrations", type=_floats, default=TrainConfig.penetrations, help="one episode per CAV "
                       f"share per candidate (default {','.join(f'{p:g}' for p in TrainConfig.penetrations)})")
    learn.add_argument("--duration", type=float, default=TRAINING_DURATION,
                       help=f"the episodes' demand window, s (default {TRAINING_DURATION:g})")
    learn.add_argument("--end-time", type=float, default=TRAINING_END_TIME, help="an episode ends at this "
                       f"simulated time at the latest, s (0: when the network is empty; default {TRAINING_END_TIME:g})")
    learn.add_argument("--config", type=Path, help="scenario YAML (default: the calibrated scenario)")
    learn.add_argument("--strategy-config", type=Path, help="strategy parameter YAML: the safety filter's")
    learn.add_argument("--jobs", type=int, default=os.cpu_count() or 1, help="parallel episodes (default: cores)")
    learn.set_defaults(handler=_train)

    launch = sub.add_parser("launch", help="start a run's ROS graph again from its specification (the graph.json "
                            "rampgame run --mode ros writes): one process per node, or composed")
    launch.add_argument("spec", type=Path, help="a graph specification, DIR/graph.json")
    launch.set_defaults(handler=_launch)

    report = sub.add_parser("report", help="rebuild report.md and plots from DIR/results.csv")
    report.add_argument("dir", type=Path, help="a sweep's output folder (with results.csv)")
    report.set_defaults(handler=_report)

    analyze = sub.add_parser("analyze", help="per-class metrics recomputed from a recorded bag alone, or its figures")
    analyze.add_argument("bag", type=Path, help="a rosbag2 folder recorded with rampgame run --bag")
    analyze.add_argument("--merge", metavar="VEHICLE_ID", help="plot this ramp vehicle's merge: both vehicles' "
                         "speeds, their gap and roles over time (to --plot, default BAG/../merge_ID.png)")
    analyze.add_argument("--plot", type=Path, help="where --merge writes its PNG")
    analyze.add_argument("--time-space", type=Path, metavar="PNG", help="write the run's time-space diagram "
                         "with the merge events marked")
    analyze.set_defaults(handler=_analyze)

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

    safety = sub.add_parser("safety", help="one safety table over the campaign sweeps in DIR (scripts/stress.sh)")
    safety.add_argument("dir", type=Path, help="folder of campaign sweeps (scripts/stress.sh output)")
    safety.set_defaults(handler=_safety)

    smoke = sub.add_parser("smoke", help="a short all-legacy SUMO scenario (checks the stack)")
    smoke.add_argument("--flow", type=float, default=1400.0, help="demand, veh/h (default 1400)")
    smoke.add_argument("--duration", type=float, default=120.0, help="demand window, s (default 120)")
    smoke.add_argument("--seed", type=int, default=1, help="random seed (default 1)")
    smoke.add_argument("--out", default="results/smoke", help="output folder (default results/smoke)")
    smoke.set_defaults(handler=_smoke)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Entry point of the ``rampgame`` console script."""
    args = build_parser().parse_args(argv)
    return guarded(args.handler, args)


if __name__ == "__main__":
    sys.exit(main())
