"""Bad input to the command line: exit code 2, a message naming the field and its allowed range,
and nothing written (the output folder is not even created)."""

from __future__ import annotations

import re
import time
from pathlib import Path

import pytest

from rampgame_bringup.cli import main

RUN = ["run", "--mode", "direct", "--duration", "10"]
SWEEP = ["sweep", "--mode", "direct", "--duration", "10", "--demands", "1400", "--penetrations", "0,0.3"]


def _config(tmp_path: Path, text: str) -> str:
    path = tmp_path / "scenario.yaml"
    path.write_text(text)
    return str(path)


CASES = {
    "unknown key": (lambda d: [*RUN, "--demand", "1400", "--penetration", "0.5",
                               "--config", _config(d, "demand:\n  flow: 1400\n")],
                    r"unknown key\(s\) \['flow'\] in scenario.demand"),
    "negative demand": (lambda d: [*RUN, "--demand", "-5", "--penetration", "0.5"],
                        r"flow_veh_per_h must be .*got -5"),
    "demand beyond what the network serves": (
        lambda d: ["run", "--demand", "99999", "--penetration", "0.3", "--seed", "1"],
        r"demand.flow_veh_per_h \(99999 veh/h\) is beyond what this network can serve: at most 9600 veh/h"),
    "ramp share beyond its lane": (
        lambda d: [*RUN, "--demand", "9000", "--penetration", "0.3", "--config",
                   _config(d, "demand:\n  ramp_share: 0.8\n")],
        r"demand.ramp_share \(0.8\) x demand.flow_veh_per_h puts 7200 veh/h on the ramp's one lane: at most 4800"),
    "demand window beyond the hard stop": (
        lambda d: ["run", "--demand", "1400", "--penetration", "0.3", "--duration", "1e9"],
        r"demand.duration \(1e\+09 s\) is beyond bridge.max_time \(7200 s"),
    "end time beyond the hard stop": (
        lambda d: [*RUN, "--demand", "1400", "--penetration", "0.3", "--config",
                   _config(d, "bridge:\n  end_time: 9000\n")], r"bridge.end_time \(9000 s\) is beyond bridge.max_time"),
    "penetration above 1": (lambda d: [*RUN, "--demand", "1400", "--penetration", "1.5"],
                            r"penetration must lie in \[0, 1\], got 1.5"),
    "penetration below 0": (lambda d: ["sweep", "--mode", "direct", "--penetrations", "0,-0.1",
                                       "--duration", "10"], r"penetration must lie in \[0, 1\], got -0.1"),
    "merging zone longer than the road": (
        lambda d: [*RUN, "--demand", "1400", "--penetration", "0.5", "--config",
                   _config(d, "network:\n  geometry:\n    merge_zone_length: 700\n")],
        r"merge_zone_length \(700.0 m\) must be shorter than the mainline road .* = 580.0 m"),
    "missing network file": (
        lambda d: [*RUN, "--demand", "1400", "--penetration", "0.5", "--config",
                   _config(d, f"network:\n  net_file: {d / 'nope.net.xml'}\n")], r"network file .* does not exist"),
    "malformed network file": (
        lambda d: [*RUN, "--demand", "1400", "--penetration", "0.5", "--config",
                   _config(d, f"network:\n  net_file: {_write(d / 'bad.net.xml', '<net><edge id=')}\n")],
        r"cannot read network file"),
    "malformed scenario YAML": (lambda d: [*RUN, "--demand", "1400", "--penetration", "0.5",
                                           "--config", _config(d, "demand: [1, 2\n")], r"malformed scenario file"),
    "strategy beyond the vehicle": (
        lambda d: [*RUN, "--demand", "1400", "--penetration", "0.5", "--strategy-config",
                   _config(d, "accel_max: 4.0\n")],
        r"strategy.accel_max \(4.0\) is beyond the vehicle's vehicles.accel \(3.0\)"),
    "unknown strategy": (lambda d: [*RUN, "--demand", "1400", "--penetration", "0.5", "--strategy", "nope"],
                         r"unknown strategy 'nope'"),
    "bag folder missing": (lambda d: ["run", "--demand", "1400", "--penetration", "0.5", "--bag",
                                      str(d / "no" / "such" / "bag")], r"--bag .* is missing or not writable"),
    "bag exists": (lambda d: ["run", "--demand", "1400", "--penetration", "0.5", "--bag", str(d)],
                   r"exists already"),
    "bag in direct mode": (lambda d: [*RUN, "--demand", "1400", "--penetration", "0.5", "--bag",
                                      str(d / "bag")], r"needs --mode ros"),
    "human vehicle not in the demand": (
        lambda d: [*RUN, "--demand", "1400", "--penetration", "0.5", "--config",
                   _config(d, "bridge:\n  human_vehicle: nobody\n")],
        r"bridge.human_vehicle 'nobody' is not a vehicle of the demand \(e.g. main.1, "),
    "markers in direct mode": (lambda d: [*RUN, "--demand", "1400", "--penetration", "0.5", "--markers"],
                               r"need --mode ros"),
    "composed graph in direct mode": (lambda d: [*RUN, "--demand", "1400", "--penetration", "0.5", "--graph",
                                                 "composed"], r"--graph composed .* needs --mode ros"),
    "unreadable bag": (lambda d: ["analyze", str(_junk_bag(d))], r"not a readable rosbag2 folder"),
    "override of an unknown parameter": (
        lambda d: [*SWEEP, "--set", "demand.rampshare=0.4"],
        r"unknown scenario parameter 'demand.rampshare' \(did you mean demand.ramp_share"),
    "override out of range": (lambda d: [*SWEEP, "--set", "v2v.loss=0.2,1.5"], r"v2v.loss must lie in \[0, 1\)"),
    "override of what the sweep sets per cell": (lambda d: [*SWEEP, "--set", "demand.seed=4"],
                                                 r"demand.seed is set per cell by the sweep: use --seeds"),
    "override without a value": (lambda d: [*SWEEP, "--set", "strategy.min_gap="], r"--set expects KEY=VALUE"),
    "malformed variants file": (lambda d: [*SWEEP, "--variants", _config(d, "variants: {a: 1}\n")],
                                r"must hold 'variants:', a non-empty list"),
    "comparison of a folder without results": (lambda d: ["compare", str(d), "--seeds", "1"], r"has no results.csv"),
    "comparison on a seed the sweep lacks": (lambda d: ["compare", str(_results(d)), "--seeds", "1,4"],
                                             r"no run of seed\(s\) \[4\] in the sweep \(its seeds: \[1\]\)"),
    "comparison against a strategy the sweep lacks": (
        lambda d: ["compare", str(_results(d)), "--seeds", "1", "--reference", "fifo"],
        r"reference 'fifo' has no run among seeds \[1\]"),
}


def _results(folder: Path) -> Path:
    """A sweep folder whose results.csv holds one game-theory run of seed 1 and its no-CAV baseline."""
    _write(folder / "results.csv", "demand,penetration,seed,strategy,status,ramp_avg_speed_mps\n"
           "3400.0,0.0,1,,ok,10.0\n3400.0,0.3,1,game_theory,ok,11.0\n")
    return folder


def _junk_bag(folder: Path) -> Path:
    """A folder that looks like a bag (its metadata.yaml) but is none."""
    bag = folder / "bag"
    bag.mkdir()
    (bag / "metadata.yaml").write_text("rosbag2_bagfile_information: [not, a, bag]\n")
    return bag


def _write(path: Path, text: str) -> Path:
    path.write_text(text)
    return path


@pytest.mark.parametrize("case", sorted(CASES))
def test_bad_input_exits_2_names_the_field_and_writes_nothing(case, tmp_path, capsys):
    make_args, message = CASES[case]
    inputs = tmp_path / "inputs"
    inputs.mkdir()
    out = tmp_path / "out"
    args = make_args(inputs)
    if args[0] in ("run", "sweep"):
        args += ["--out", str(out)]
    start = time.monotonic()
    assert main(args) == 2
    assert time.monotonic() - start < 5.0  # refused before anything is drawn or started
    err = capsys.readouterr().err
    assert err.startswith("rampgame: ")
    assert re.search(message, err), err
    assert not out.exists()


def test_every_cli_option_says_what_it_takes():
    import argparse

    from rampgame_bringup.cli import build_parser

    parser = build_parser()
    subparsers = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    silent = [f"{name} {action.dest}" for name, sub in subparsers.choices.items() for action in sub._actions
              if not isinstance(action, argparse._HelpAction) and not action.help]
    assert not silent
