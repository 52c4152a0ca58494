"""``rampgame compare``'s table on hand-made rows: seeds chosen, pairs by seed, verdicts and the summary line."""

from __future__ import annotations

import pytest

from rampgame_experiments.comparison import against_baseline, comparison_table, of_seeds, verdict


def _row(strategy: str, seed: int, penetration: float, ramp: float, *, wait: float = 0.0, collisions: int = 0,
         teleports: int = 0, ttc: float = 2.0) -> dict:
    return {"status": "ok", "demand": 3400.0, "penetration": penetration, "strategy": strategy, "seed": float(seed),
            "ramp_avg_speed_mps": ramp, "mainline_avg_speed_mps": 18.0, "ramp_fuel_g_per_mile": 100.0,
            "collisions": float(collisions), "teleports": float(teleports), "cav_max_zone_end_wait_s": wait,
            "min_ttc_s": ttc}


ROWS = [_row("", 1, 0.0, 8.0), _row("", 2, 0.0, 9.0), _row("", 3, 0.0, 10.0), _row("", 7, 0.0, 5.0),
        _row("game_theory", 1, 0.3, 10.0), _row("game_theory", 2, 0.3, 11.0), _row("game_theory", 3, 0.3, 12.0),
        _row("game_theory", 7, 0.3, 9.0),
        _row("policy:p/moves.npz", 1, 0.3, 9.0, wait=12.5), _row("policy:p/moves.npz", 2, 0.3, 10.5, ttc=1.1),
        _row("policy:p/moves.npz", 3, 0.3, 11.5, teleports=2), _row("policy:p/moves.npz", 7, 0.3, 30.0, wait=99.0)]


def test_the_chosen_seeds_only_and_a_missing_seed_named():
    assert {int(r["seed"]) for r in of_seeds(ROWS, [1, 2, 3])} == {1, 2, 3}
    with pytest.raises(ValueError, match=r"seed\(s\) \[4\]"):
        of_seeds(ROWS, [1, 4])


def test_against_no_cavs_pairs_each_run_with_the_baseline_of_its_seed():
    assert against_baseline(ROWS, 3400.0, 0.3, "game_theory", "ramp_avg_speed_mps") == [2.0, 2.0, 2.0, 4.0]


@pytest.mark.parametrize("differences, said", [([], "–"), ([1.0, 1.2, 0.9], "better"), ([-1.0, -1.5, -1.5], "worse"),
                                               ([-1.0, 0.5, 0.2], "within")])
def test_the_verdict_is_where_the_paired_ci_lies(differences, said):
    assert verdict(differences) == said


def test_the_table_on_seeds_1_to_3_by_hand():
    lines = comparison_table(ROWS, [1, 2, 3], "game_theory")
    policy = next(line for line in lines if "| policy-moves |" in line)
    # vs game: -1, -0.5, -0.5: mean -2/3, sd 0.2887, t(2) = 4.303: CI 0.717 -> holds zero
    # vs no CAVs: +1, +1.5, +1.5; ramp 9, 10.5, 11.5: mean 10.33, sd 1.258, CI 3.13
    assert policy.startswith("| 3400 | 30% | policy-moves | 3 | 10.33 ± 3.13 | -0.67 ± 0.72 | +1.33 ± 0.72 |")
    assert policy.endswith("| 0 | 2 | 12.5 | 1.10 | within |")  # seed 7's 99 s wait is not among seeds 1-3
    assert lines[2].startswith("| 3400 | 30% | game_theory | 3 | 11.00 ± 2.48 | – | +2.00 ± 0.00 |")
    assert lines[-1] == ("- policy-moves, seeds 1–3: ramp speed within game_theory's paired CI or better in 1 "
                         "of 1 cells (0 better); above no CAVs in the mean in 1 of 1 (CI above zero in 1); "
                         "0 collisions; longest CAV zone-end wait 12.5 s.")


def test_a_reference_without_runs_is_refused():
    with pytest.raises(ValueError, match="reference 'fifo'"):
        comparison_table(ROWS, [1, 2], "fifo")
