"""The paper's single runs among the platform's: spreads, percentiles and single-run changes, computed by hand."""

from __future__ import annotations

import math

import pytest

from rampgame_experiments.fidelity import (change, fidelity_cell_lines, fidelity_figures, fidelity_rows,
                                           fidelity_table, paper_percentile, spread, t_975)
from rampgame_experiments.paper import PAPER_SPEED


def test_student_t_quantiles_of_the_tables():
    assert t_975(3) == pytest.approx(3.182, abs=5e-4)
    assert t_975(19) == pytest.approx(2.093, abs=5e-4)  # 20 seeds: not the normal's 1.96


def test_the_percentile_counts_the_runs_below_and_half_the_ties():
    assert paper_percentile([1.0, 2.0, 3.0, 4.0], 3.5) == 75.0
    assert paper_percentile([1.0, 2.0, 3.0, 4.0], 3.0) == 62.5
    assert paper_percentile([1.0, 2.0, 3.0, 4.0], 9.0) == 100.0
    assert paper_percentile([1.0, 2.0, 3.0, 4.0], 0.0) == 0.0


def test_a_spread_by_hand():
    # 1..5: mean 3, sd sqrt(2.5) = 1.5811; t(4) = 2.7764: CI 2.7764 * 1.5811 / sqrt(5) = 1.9632,
    # PI 2.7764 * 1.5811 * sqrt(1.2) = 4.8089; 2.5 % at rank 0.1 -> 1.1, 97.5 % at rank 3.9 -> 4.9
    s = spread([3.0, 1.0, 5.0, 2.0, 4.0], 6.0)
    assert (s.n, s.mean) == (5, 3.0)
    assert s.sd == pytest.approx(math.sqrt(2.5))
    assert s.ci == pytest.approx(1.9632, abs=1e-4)
    assert s.pi == pytest.approx(4.8089, abs=1e-4)
    assert (s.low, s.high) == (pytest.approx(1.1), pytest.approx(4.9))
    assert s.percentile == 100.0 and not s.paper_inside
    assert spread([3.0, 1.0, 5.0, 2.0, 4.0], 4.9).paper_inside


def test_one_run_has_no_spread():
    with pytest.raises(ValueError, match="two runs or more"):
        spread([1.0], 1.0)


def test_changes_are_improvements_of_speed_and_reductions_of_fuel():
    assert change(12.0, 10.0, "higher") == pytest.approx(20.0)
    assert change(80.0, 100.0, "lower") == pytest.approx(20.0)


def _row(seed: int, penetration: float, ramp_speed: float, status: str = "ok") -> dict:
    return {"status": status, "demand": 3400.0, "penetration": penetration, "seed": float(seed),
            "ramp_avg_speed_mps": ramp_speed, "mainline_avg_speed_mps": math.nan,
            "ramp_fuel_g_per_mile": math.nan, "mainline_fuel_g_per_mile": math.nan}


# congested ramp speed: baselines 8, 10, 12 (seeds 1-3, and a failed seed 4); 30 % CAVs: 10, 11, 15 (+25, +10, +25 %)
ROWS = [_row(1, 0.0, 8.0), _row(2, 0.0, 10.0), _row(3, 0.0, 12.0), _row(4, 0.0, 99.0, "failed"),
        _row(1, 0.3, 10.0), _row(2, 0.3, 11.0), _row(3, 0.3, 15.0), _row(4, 0.3, 20.0)]


def test_each_run_is_paired_with_its_own_seeds_baseline():
    entries = {(e["penetration"], e["measure"]): e["spread"] for e in fidelity_rows(ROWS)}
    assert set(entries) == {(0.0, "value"), (0.3, "value"), (0.3, "change")}  # no NaN column, no 70 % runs
    assert entries[0.0, "value"].n == 3 and entries[0.0, "value"].mean == 10.0  # the failed run left out
    assert entries[0.3, "value"].n == 4  # seed 4 has a value but no baseline: no change
    changes = entries[0.3, "change"]
    assert changes.n == 3 and changes.mean == pytest.approx(20.0)
    # the paper's congested ramp: 9.07 -> 13.61, +50.06 %: above all three single-run gains
    assert changes.paper == pytest.approx((13.61 - 9.07) / 9.07 * 100)
    assert changes.percentile == 100.0
    assert entries[0.0, "value"].paper == PAPER_SPEED[3400.0, "ramp"][0]
    assert entries[0.0, "value"].percentile == pytest.approx(100 / 3)  # 9.07: above 8 only


def test_the_table_and_the_figures(tmp_path):
    lines = fidelity_table(ROWS)
    assert len(lines) == 2 + 3
    gain = next(line for line in lines if "improvement %" in line)
    assert "| Congested | 30% |" in gain and "| 50.06 (outside) | 100 |" in gain
    paths = fidelity_figures(ROWS, tmp_path)
    assert [p.name for p in paths] == ["fidelity_speed.png", "fidelity_fuel.png"]
    assert all(p.stat().st_size > 10_000 for p in paths)


def test_a_line_per_cell_names_the_numbers_outside():
    # baseline 8, 10, 12 against the paper's 9.07: inside [8.1, 11.9]; 30 % CAVs 10, 11, 15, 20 against 13.61: inside
    # [10.075, 19.625]; the gains +25, +10, +25 % against the paper's +50.06 %: outside, above all three
    assert fidelity_cell_lines(ROWS) == [
        "- **Congested, 0%**: 1 of 1 inside",
        "- **Congested, 30%**: 1 of 2 inside; outside: ramp speed improvement (percentile 100)",
        "- **All cells**: 2 of 3 of the paper's numbers inside the range of single runs"]
