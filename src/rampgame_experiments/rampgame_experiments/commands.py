"""The subcommands of the experiments: ``rampgame sweep``, ``sensitivity``, ``report``, ``compare``, ``analyze``,
``view`` and ``safety``
(each an ``add_*`` for the ``rampgame`` command's table, rampgame_bringup.cli, and its handler)."""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

from rampgame_run.options import add_run_arguments, config_from, floats, ints, names


def _sweep(args: argparse.Namespace) -> int:
    from rampgame_experiments.overrides import apply, grid_of, load_variants, parse_set
    from rampgame_experiments.report import write_report
    from rampgame_experiments.sweep import SweepSpec, run_sweep

    strategies = args.strategies or (args.strategy,)
    if len(set(strategies)) < len(strategies):
        raise ValueError(f"--strategies names a strategy twice: {','.join(strategies)}")
    bases = {name: config_from(args, args.demands[0] if args.demands else 1400.0, 0.0, 1, args.out, name)
             for name in strategies}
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


def _sensitivity(args: argparse.Namespace) -> int:
    from rampgame_experiments.sensitivity import StudySpec, load_factors, run_study

    factors = tuple(load_factors(args.factors or default_factors_file()))
    if args.jobs < 1:
        raise ValueError(f"--jobs must be >= 1, got {args.jobs}")
    spec = StudySpec(config_from(args, args.demand, 0.0, args.seed, args.out), factors, args.out,
                     args.trajectories, args.levels, args.seed, args.demand, args.jobs, args.cluster)
    spec.validate()
    print(run_study(spec).read_text())
    return 0


def default_factors_file() -> Path:
    """The shipped factors of the sensitivity study (config/sensitivity.yaml of rampgame_experiments)."""
    from ament_index_python.packages import get_package_share_directory

    return Path(get_package_share_directory("rampgame_experiments")) / "config" / "sensitivity.yaml"


def _report(args: argparse.Namespace) -> int:
    from rampgame_experiments.report import write_report

    if not (args.dir / "results.csv").is_file():
        raise ValueError(f"{args.dir} has no results.csv")
    print(write_report(args.dir).read_text())
    return 0


def _analyze(args: argparse.Namespace) -> int:
    import json

    from rampgame_experiments.analysis import metrics_from_bag

    if not (args.bag / "metadata.yaml").is_file():
        raise ValueError(f"{args.bag} is not a readable rosbag2 folder (no metadata.yaml)")
    if args.merge or args.time_space:
        from rampgame_experiments.merge_plots import plot_merge, plot_time_space

        if args.time_space:
            print(f"time-space diagram -> {plot_time_space(args.bag, args.time_space)}")
        if args.merge:
            plot = args.plot or args.bag.parent / f"merge_{args.merge}.png"
            print(json.dumps(plot_merge(args.bag, args.merge, plot), indent=2))
        return 0
    print(json.dumps(metrics_from_bag(args.bag), indent=2, sort_keys=True))
    return 0


def _view(args: argparse.Namespace) -> int:
    from rampgame_experiments.live_view import view_page_of

    if not args.source.exists():
        raise ValueError(f"{args.source} does not exist: give a run folder (rampgame run --out) or a bag")
    print(f"view -> {view_page_of(args.source, args.out, args.network)}")
    return 0


def _safety(args: argparse.Namespace) -> int:
    from rampgame_experiments.safety import safety_report

    report = safety_report(args.dir)
    (args.dir / "safety.md").write_text(report)
    print(report)
    return 0


def _compare(args: argparse.Namespace) -> int:
    from rampgame_experiments.comparison import comparison_table
    from rampgame_run.results import read_csv

    if not (args.dir / "results.csv").is_file():
        raise ValueError(f"{args.dir} has no results.csv")
    print("\n".join(comparison_table(read_csv(args.dir / "results.csv"), args.seeds, args.reference)))
    return 0


def add_sweep(sub) -> None:
    """``rampgame sweep``: the paper's grid into DIR/results.csv, report.md, report.html and plots."""
    sweep = sub.add_parser("sweep", help="the paper's grid into DIR/results.csv, report.md, report.html and plots")
    sweep.add_argument("--demands", type=floats, default=(1400.0, 2400.0, 3400.0),
                       help="comma-separated demands, veh/h (default 1400,2400,3400)")
    sweep.add_argument("--penetrations", type=floats, default=(0.0, 0.3, 0.7, 1.0),
                       help="comma-separated CAV shares in [0, 1] (default 0,0.3,0.7,1)")
    sweep.add_argument("--seeds", type=ints, default=(1,),
                       help="comma-separated seeds; several give mean and 95 %% CI per cell (default 1)")
    sweep.add_argument("--jobs", type=int, default=os.cpu_count() or 1, help="parallel runs (default: cores)")
    sweep.add_argument("--cluster", metavar="ADDRESS", default=None,
                       help="run each cell as a task on the Dask scheduler at ADDRESS (e.g. tcp://host:8786); its "
                            "workers run in a sourced workspace and see --out at the same path (docs/cluster.md); "
                            "--jobs is then unused (default: local processes)")
    sweep.add_argument("--force", action="store_true", help="re-run finished runs")
    sweep.add_argument("--strategies", type=names, default=(), help="comma-separated strategies to compare on the "
                       "same grid and seeds (e.g. game_theory,game_theory_eco,fifo; each as --strategy takes it, "
                       "--strategy-config applied to all); the report puts them side by side (default: --strategy)")
    sweep.add_argument("--set", action="append", default=[], metavar="KEY=VALUES",
                       help="override a parameter for the whole grid, e.g. demand.ramp_share=0.35,0.45 or "
                            "strategy.comfortable_decel=2.5; several values (or several --set) run the grid once "
                            "per combination; list values as YAML: demand.drivers.sigma=[[0.4,0.8],[0.5,0.9]]")
    sweep.add_argument("--variants", type=Path, metavar="FILE", help="YAML 'variants: [{KEY: VALUE, ...}, ...]': the "
                       "grid once per variant (combined with --set); a sweep writes its own to DIR/variants.yaml")
    sweep.add_argument("--out", type=Path, required=True,
                       help="output folder: runs/, results.csv, report.md, report.html, figures; finished runs "
                       "are kept")
    add_run_arguments(sweep)
    sweep.set_defaults(handler=_sweep)


def add_sensitivity(sub) -> None:
    """``rampgame sensitivity``: Morris elementary effects of the inputs the paper does not give."""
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
    add_run_arguments(study, mode="direct")
    study.set_defaults(handler=_sensitivity)


def add_report(sub) -> None:
    """``rampgame report``: report.md, report.html and plots again from DIR/results.csv."""
    report = sub.add_parser("report", help="rebuild report.md, report.html and plots from DIR/results.csv")
    report.add_argument("dir", type=Path, help="a sweep's output folder (with results.csv)")
    report.set_defaults(handler=_report)


def add_analyze(sub) -> None:
    """``rampgame analyze``: metrics or figures from a recorded bag alone."""
    analyze = sub.add_parser("analyze", help="per-class metrics recomputed from a recorded bag alone, or its figures")
    analyze.add_argument("bag", type=Path, help="a rosbag2 folder recorded with rampgame run --bag")
    analyze.add_argument("--merge", metavar="VEHICLE_ID", help="plot this ramp vehicle's merge: both vehicles' "
                         "speeds, their gap and roles over time (to --plot, default BAG/../merge_ID.png)")
    analyze.add_argument("--plot", type=Path, help="where --merge writes its PNG")
    analyze.add_argument("--time-space", type=Path, metavar="PNG", help="write the run's time-space diagram "
                         "with the merge events marked")
    analyze.set_defaults(handler=_analyze)


def add_view(sub) -> None:
    """``rampgame view``: a run replayed in one self-contained HTML page."""
    view = sub.add_parser("view", help="one HTML page replaying a run (no network needed; docs/live_view.md)")
    view.add_argument("source", type=Path, help="a run folder (with its view.npz) or a bag recorded with rampgame "
                      "run --bag")
    view.add_argument("--out", type=Path, help="the page to write (default RUN_DIR/view.html, or BAG.html beside "
                      "the bag)")
    view.add_argument("--network", type=Path, help="a bag's SUMO network, where the one it names is not on this "
                      "machine")
    view.set_defaults(handler=_view)


def add_safety(sub) -> None:
    """``rampgame safety``: one safety table over campaign sweeps."""
    safety = sub.add_parser("safety", help="one safety table over the campaign sweeps in DIR (scripts/stress.sh)")
    safety.add_argument("dir", type=Path, help="folder of campaign sweeps (scripts/stress.sh output)")
    safety.set_defaults(handler=_safety)


def add_compare(sub) -> None:
    """``rampgame compare``: a sweep's strategies against one of them and against no CAVs on chosen seeds."""
    compare = sub.add_parser("compare", help="a sweep's strategies against a reference strategy and no CAVs on "
                             "chosen seeds, paired on the same traffic (a markdown table)")
    compare.add_argument("dir", type=Path, help="a sweep's output folder (with results.csv)")
    compare.add_argument("--seeds", type=ints, required=True, help="comma-separated seeds to compare on")
    compare.add_argument("--reference", default="game_theory", help="the strategy the others are paired against "
                         "(default game_theory)")
    compare.set_defaults(handler=_compare)
