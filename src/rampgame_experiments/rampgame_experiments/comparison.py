"""Strategies against a reference strategy and against no CAVs on chosen seeds of one sweep, paired on the same
traffic, with the safety columns a learned merger is judged by (``rampgame compare``; docs/learning.md)."""

from __future__ import annotations

from collections.abc import Sequence

from rampgame_cav.strategy.registry import strategy_folder
from rampgame_experiments.cells import cell_runs, mean_ci, paired_differences, seed_differences, strategies_of

HEADER = ("| demand | CAVs | strategy | seeds | ramp m/s | vs {ref} (paired) | vs no CAVs (paired) | mainline m/s | "
          "vs {ref} | ramp fuel g/mile | collisions | teleports | longest CAV zone-end wait s | min TTC s | "
          "ramp vs {ref} |")


def of_seeds(rows: list[dict], seeds: Sequence[int]) -> list[dict]:
    """The rows of the given seeds; a seed no row has is an error, named."""
    present, wanted = {int(r["seed"]) for r in rows}, set(seeds)
    missing = sorted(wanted - present)
    if missing:
        raise ValueError(f"no run of seed(s) {missing} in the sweep (its seeds: {sorted(present)})")
    return [r for r in rows if int(r["seed"]) in wanted]


def against_baseline(rows: list[dict], demand: float, penetration: float, strategy: str, column: str) -> list[float]:
    """``column`` of ``strategy``'s runs minus that of the run without CAVs on the same seed, seed by seed."""
    return seed_differences(cell_runs(rows, demand, penetration, strategy), cell_runs(rows, demand, 0.0, ""), column)


def verdict(differences: list[float]) -> str:
    """``better`` where the paired CI of (strategy − reference) lies above zero, ``within`` where it holds zero,
    ``worse`` where it lies below; ``–`` without a pair."""
    if not differences:
        return "–"
    mean, ci = mean_ci(differences)
    return "better" if mean - ci > 0 else "worse" if mean + ci < 0 else "within"


def _paired_text(differences: list[float], digits: int = 2) -> str:
    if not differences:
        return "–"
    mean, ci = mean_ci(differences)
    return f"{mean:+.{digits}f} ± {ci:.{digits}f}"


def _mean_text(runs: list[dict], column: str, digits: int) -> str:
    mean, ci = mean_ci([r[column] for r in runs])
    return f"{mean:.{digits}f} ± {ci:.{digits}f}"


def comparison_table(rows: list[dict], seeds: Sequence[int], reference: str) -> list[str]:
    """Markdown lines: per demand, penetration and strategy (the reference first) the ramp and mainline speeds and
    the ramp fuel (mean ± 95 % CI over ``seeds``), the ramp and mainline speeds paired against ``reference`` and the
    ramp speed against no CAVs, collisions and teleports summed, the longest CAV zone-end wait and the lowest TTC
    over the runs, and the ramp's verdict against the reference; then one summary line per strategy."""
    chosen = of_seeds(rows, seeds)
    strategies = strategies_of(chosen)
    if reference not in strategies:
        raise ValueError(f"reference {reference!r} has no run among seeds {list(seeds)} (strategies: {strategies})")
    ordered = [reference] + [s for s in strategies if s != reference]
    ref = strategy_folder(reference)
    lines = [HEADER.format(ref=ref), "|" + "---|" * 15]
    tally = {s: {"cells": 0, "within": 0, "better": 0, "above_none": 0, "ci_above_none": 0, "collisions": 0,
                 "wait": 0.0} for s in ordered[1:]}
    demands = sorted({r["demand"] for r in chosen})
    penetrations = sorted({r["penetration"] for r in chosen if r["penetration"] > 0})
    for demand in demands:
        for penetration in penetrations:
            for strategy in ordered:
                runs = cell_runs(chosen, demand, penetration, strategy)
                if not runs:
                    continue
                versus = paired_differences(chosen, demand, penetration, strategy, reference, "ramp_avg_speed_mps")
                mainline = paired_differences(chosen, demand, penetration, strategy, reference,
                                              "mainline_avg_speed_mps")
                gain = against_baseline(chosen, demand, penetration, strategy, "ramp_avg_speed_mps")
                is_reference = strategy == reference
                said = "–" if is_reference else verdict(versus)
                against = ("–", "–") if is_reference else (_paired_text(versus), _paired_text(mainline))
                wait = max(r["cav_max_zone_end_wait_s"] for r in runs)
                collisions = int(sum(r["collisions"] for r in runs))
                lines.append(
                    f"| {demand:g} | {penetration:.0%} | {strategy_folder(strategy)} | {len(runs)} | "
                    f"{_mean_text(runs, 'ramp_avg_speed_mps', 2)} | {against[0]} | "
                    f"{_paired_text(gain)} | {_mean_text(runs, 'mainline_avg_speed_mps', 2)} | "
                    f"{against[1]} | {_mean_text(runs, 'ramp_fuel_g_per_mile', 1)} | "
                    f"{collisions} | {int(sum(r['teleports'] for r in runs))} | {wait:.1f} | "
                    f"{min(r['min_ttc_s'] for r in runs):.2f} | {said} |")
                if is_reference:
                    continue
                count = tally[strategy]
                count["cells"] += 1
                count["within"] += said in ("within", "better")
                count["better"] += said == "better"
                if gain:
                    mean, ci = mean_ci(gain)
                    count["above_none"] += mean > 0
                    count["ci_above_none"] += mean - ci > 0
                count["collisions"] += collisions
                count["wait"] = max(count["wait"], wait)
    lines.append("")
    for strategy, count in tally.items():
        lines.append(f"- {strategy_folder(strategy)}, seeds {_seed_span(seeds)}: ramp speed within {ref}'s paired CI "
                     f"or better in {count['within']} of {count['cells']} cells ({count['better']} better); above no "
                     f"CAVs in the mean in {count['above_none']} of {count['cells']} (CI above zero in "
                     f"{count['ci_above_none']}); {count['collisions']} collisions; longest CAV zone-end wait "
                     f"{count['wait']:.1f} s.")
    return lines


def _seed_span(seeds: Sequence[int]) -> str:
    ordered = sorted(seeds)
    contiguous = ordered == list(range(ordered[0], ordered[-1] + 1))
    return f"{ordered[0]}–{ordered[-1]}" if contiguous and len(ordered) > 2 else ", ".join(map(str, ordered))
