"""The report's statistics on hand-made rows: paired differences between strategies."""

from __future__ import annotations

import pytest

from rampgame_experiments.cells import COMPARED
from rampgame_experiments.cells import paired_differences
from rampgame_experiments.report import _paired


def _row(strategy: str, seed: int, ramp_speed: float, status: str = "ok") -> dict:
    row = {"status": status, "demand": 3400.0, "penetration": 0.3, "strategy": strategy, "seed": float(seed)}
    row.update({column: 10.0 for column, _, _ in COMPARED})
    row["ramp_avg_speed_mps"] = ramp_speed
    return row


ROWS = [_row("game_theory", 1, 9.0), _row("game_theory", 2, 10.0), _row("game_theory", 3, 11.0),
        _row("fifo", 1, 10.0), _row("fifo", 2, 11.5), _row("fifo", 3, 12.5), _row("fifo", 4, 30.0),
        _row("game_theory_eco", 1, 9.0), _row("game_theory_eco", 2, 10.0), _row("game_theory_eco", 3, 14.0, "failed")]


def test_differences_pair_runs_by_seed_and_skip_unpaired_or_failed_runs():
    # seed 4 has no game_theory run; eco's seed 3 failed
    assert paired_differences(ROWS, 3400.0, 0.3, "fifo", "game_theory", "ramp_avg_speed_mps") == [1.0, 1.5, 1.5]
    assert paired_differences(ROWS, 3400.0, 0.3, "game_theory_eco", "game_theory", "ramp_avg_speed_mps") == [0, 0]


def test_the_table_bolds_only_a_ci_that_excludes_zero():
    lines = _paired(ROWS, ["game_theory", "fifo", "game_theory_eco"], [3400.0])
    fifo = next(line for line in lines if "| fifo |" in line)
    # mean 4/3, sd 0.2887, t(2) = 4.303: CI 4.303 * 0.2887 / sqrt(3) = 0.717
    assert "| 3 | **+1.33 ± 0.72** |" in fifo
    assert "| +0.0 ± 0.0 |" in fifo  # fuel identical: a zero difference is not bold
    eco = next(line for line in lines if "| game_theory_eco |" in line)
    assert "| 2 | +0.00 ± 0.00 |" in eco


@pytest.mark.parametrize("strategy", ["fifo", "game_theory_eco"])
def test_no_row_for_a_cell_nobody_ran(strategy):
    assert not paired_differences(ROWS, 2400.0, 0.3, strategy, "game_theory", "ramp_avg_speed_mps")
