"""The sensitivity study: factors, design, analysis by hand, and a small study end to end through the sweep."""

from __future__ import annotations

import csv
import json
import subprocess

import numpy as np
import pytest

from rampgame_bringup.cli import main
from rampgame_experiments.commands import default_factors_file
from rampgame_experiments.sensitivity import (RESPONSES, Factor, analyse, baseline_part, design, load_factors,
                                              variants_of)


def test_a_factor_maps_a_point_to_its_parameter_value():
    assert Factor("v2v.delay_steps", 1, 5, "", integer=True).value(2.6) == 3
    assert Factor("demand.drivers.sigma", 0.5, 0.8, "", width=0.4).value(0.6) == [0.4, 0.8]
    # plain Python numbers, whatever numpy type the design gives (the variants are written as YAML)
    ranged = Factor("demand.drivers.sigma", 0.5, 0.8, "", width=0.4).value(np.float64(0.6))
    assert all(type(x) is float for x in ranged) and type(Factor("x", 0, 1, "").value(np.float64(0.5))) is float
    assert type(Factor("v2v.delay_steps", 1, 5, "", integer=True).value(np.float64(2.6))) is int
    assert Factor("demand.drivers.lc_assertive", 0.2, 1.0, "", width=0.0).value(0.5) == [0.5, 0.5]
    assert Factor("v2v.loss", 0.0, 0.2, "").value(0.1) == 0.1


def test_the_shipped_factors_are_valid_parameters_over_their_whole_ranges(tmp_path):
    from rampgame_experiments.overrides import apply
    from rampgame_run.run_config import RunConfig

    factors = load_factors(default_factors_file())
    assert len(factors) >= 12 and all(f.why for f in factors)
    base = RunConfig.cell(3400.0, 0.3, 1, tmp_path)
    for end in ("low", "high"):
        apply(base, {f.key: f.value(getattr(f, end)) for f in factors})
    keys = {f.key for f in factors}
    # what Table 3 gives stays fixed
    assert not keys & {"strategy.desired_speed", "strategy.min_gap", "strategy.time_gap", "strategy.accel_min",
                       "strategy.accel_max", "network.geometry.merge_zone_length", "bridge.step_length",
                       "demand.ramp_depart_speed", "demand.mainline_depart_speed"}


def test_bad_factor_files_are_refused(tmp_path):
    path = tmp_path / "factors.yaml"
    for text, message in (("factors: [{key: a, low: 1, high: 2, why: x}]\n", "two or more"),
                          ("factors: [{key: a, low: 2, high: 1, why: x}, {key: b, low: 1, high: 2, why: y}]\n",
                           "must be below"),
                          ("factors: [{key: a, low: 1, high: 2}, {key: b, low: 1, high: 2, why: y}]\n", "each factor"),
                          ("factors: [{key: a, low: 1, high: 2, why: x}, {key: a, low: 1, high: 2, why: y}]\n",
                           "twice"),
                          ("factors: [{key: a, low: 1, high: 2, why: x, placebo: true}, "
                           "{key: b, low: 1, high: 2, why: y, placebo: true}]\n", "more than one factor")):
        path.write_text(text)
        with pytest.raises(ValueError, match=message):
            load_factors(path)


def test_the_design_moves_one_factor_at_a_time_and_a_baseline_ignores_the_cav_side():
    factors = [Factor("demand.ramp_share", 0.35, 0.5, ""), Factor("strategy.cost_horizon", 0.5, 2.0, ""),
               Factor("v2v.loss", 0.0, 0.2, "")]
    points = design(factors, trajectories=3, levels=4, seed=7)
    assert points.shape == (12, 3)
    for t in range(3):
        steps = np.diff(points[4 * t:4 * t + 4], axis=0)
        assert ((steps != 0).sum(axis=1) == 1).all()  # Morris: one factor per step
    assert (design(factors, 3, 4, 7) == points).all()  # seeded
    variant = variants_of(factors, points[:1])[0]
    assert set(variant) == {f.key for f in factors}
    assert baseline_part(variant) == {"demand.ramp_share": variant["demand.ramp_share"]}


def test_morris_effects_of_a_known_model():
    # y = 6 x1 - 2 x2 (+ 0 x3) over [0, 1]^3: every elementary effect of x1 is 6, of x2 -2, of x3 0
    factors = [Factor(f"x{i}", 0.0, 1.0, "") for i in (1, 2, 3)]
    points = design(factors, trajectories=6, levels=4, seed=3)
    y = 6 * points[:, 0] - 2 * points[:, 1]
    effects = analyse(factors, points, np.column_stack([y] * len(RESPONSES)), levels=4, seed=3)
    first = {e["factor"]: e for e in effects["ramp_gain_30_pct"]}
    assert first["x1"]["mu_star"] == pytest.approx(6.0) and first["x1"]["mu"] == pytest.approx(6.0)
    assert first["x2"]["mu_star"] == pytest.approx(2.0) and first["x2"]["mu"] == pytest.approx(-2.0)
    assert first["x3"]["mu_star"] == pytest.approx(0.0) and first["x1"]["sigma"] == pytest.approx(0.0, abs=1e-9)


@pytest.mark.slow
def test_a_small_study_runs_through_the_sweep(tmp_path):
    factors = tmp_path / "factors.yaml"
    factors.write_text("factors:\n"
                       "  - {key: strategy.comfortable_decel, low: 2.0, high: 4.0, why: a CAV-side input}\n"
                       "  - {key: demand.ramp_share, low: 0.3, high: 0.5, why: a human-side input}\n")
    out = tmp_path / "study"
    assert main(["sensitivity", "--factors", str(factors), "--trajectories", "2", "--demand", "1400",
                 "--duration", "20", "--jobs", "2", "--out", str(out)]) == 0
    rows = list(csv.DictReader(open(out / "design.csv")))
    assert len(rows) == 6 and {r["trajectory"] for r in rows} == {"0", "1"}
    # trajectory t ran on seed 1 + t; a run without CAVs only where the human-side input changed (2 of 3 points)
    for t in (0, 1):
        baselines = list(csv.DictReader(open(out / f"trajectory_{t}" / "no_cavs" / "results.csv")))
        assert len(baselines) == 2 and {r["seed"] for r in baselines} == {str(1 + t)}
        assert len(list(csv.DictReader(open(out / f"trajectory_{t}" / "cavs" / "results.csv")))) == 9
    effects = json.loads((out / "effects.json").read_text())
    assert set(effects) == {"baseline_ramp_speed_mps", "ramp_gain_30_pct", "ramp_gain_70_pct",
                            "mainline_gain_30_pct", "mainline_gain_70_pct", "ramp_fuel_reduction_100_pct",
                            "baseline_ramp_fuel_g_per_mile", "ramp_fuel_100_g_per_mile"}
    # the fuel levels are the runs' own: the reduction is made of them
    for row in rows:
        fuel0, fuel100 = float(row["baseline_ramp_fuel_g_per_mile"]), float(row["ramp_fuel_100_g_per_mile"])
        assert 30.0 < fuel0 < 400.0 and 30.0 < fuel100 < 400.0
        assert float(row["ramp_fuel_reduction_100_pct"]) == pytest.approx(100.0 * (1.0 - fuel100 / fuel0), abs=1e-3)
    # the baseline cannot depend on a CAV-side input
    baseline = {e["factor"]: e for e in effects["baseline_ramp_speed_mps"]}
    assert baseline["strategy.comfortable_decel"]["mu_star"] == 0.0
    assert (out / "tornado.png").stat().st_size > 10_000
    assert "| `demand.ramp_share` |" in (out / "sensitivity.md").read_text()


@pytest.mark.slow
def test_a_clone_of_a_committed_study_resumes_without_running_a_finished_point(tmp_path):
    """What the folder's .gitignore keeps (each run's metrics.json, the tables) is enough to go on: a fresh clone
    of the committed folder runs nothing again and gives the same design.csv."""
    factors = tmp_path / "factors.yaml"
    factors.write_text("factors:\n"
                       "  - {key: strategy.comfortable_decel, low: 2.0, high: 4.0, why: a CAV-side input}\n"
                       "  - {key: vehicles.length, low: 5.0, high: 5.0001, why: a placebo, placebo: true}\n")
    study = tmp_path / "study"
    command = ["sensitivity", "--factors", str(factors), "--trajectories", "2", "--demand", "1400",
               "--duration", "10", "--jobs", "2", "--out"]
    assert main([*command, str(study)]) == 0
    git = ["git", "-c", "user.name=t", "-c", "user.email=t@t", "-c", "init.defaultBranch=main"]
    subprocess.run([*git, "init", "-q", str(study)], check=True)
    subprocess.run([*git, "-C", str(study), "add", "-A"], check=True)
    subprocess.run([*git, "-C", str(study), "commit", "-qm", "study"], check=True)
    committed = subprocess.run(["git", "-C", str(study), "ls-files"], check=True, capture_output=True,
                               text=True).stdout.split()
    assert not [f for f in committed if f.endswith((".npz", ".log", ".xml"))]  # no trajectories, logs, SUMO files
    # per trajectory: 3 points x 3 penetrations, and a run without CAVs per setting of the (human-side) placebo
    assert sum(f.endswith("/metrics.json") for f in committed) == 2 * (9 + 2)
    clone = tmp_path / "clone"
    subprocess.run(["git", "clone", "-q", str(study), str(clone)], check=True)
    assert main([*command, str(clone)]) == 0
    assert not list(clone.rglob("run.log"))  # no run started
    assert (clone / "design.csv").read_text() == (study / "design.csv").read_text()
    page = (clone / "sensitivity.md").read_text()
    assert "The placebo's mu* + CI (the floor)" in page and "| above the floor |" in page
