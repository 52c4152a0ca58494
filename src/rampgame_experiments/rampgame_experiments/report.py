"""report.md from results.csv: Tables 4-5 beside the paper's, safety (each run linked to its view page), the
figures (:mod:`rampgame_experiments.report_figures`), and with several strategies in one sweep, the strategies
side by side; with several parameter variants, the variants side by side. report.html beside it is the same
report as one page."""

from __future__ import annotations

import math
import os
from pathlib import Path

from rampgame_experiments.cells import (COMPARED, cell_runs, cell_values, mean_ci, of_strategy, paired_differences,
                                        strategies_of)
from rampgame_experiments.fidelity import (MIN_SEEDS, change, fidelity_cell_lines, fidelity_figures,
                                           fidelity_table)
from rampgame_experiments.live_view import VIEW_PAGE, view_page_of
from rampgame_experiments.overrides import describe, load_variants
from rampgame_experiments.paper import LEVELS, PAPER_FUEL, PAPER_SPEED, PENETRATIONS
from rampgame_experiments.report_figures import lines_vs_penetration, speed_fuel_bars, strategy_bars, time_space
from rampgame_experiments.report_page import write_report_page
from rampgame_run.results import VARIANTS_FILE, WALL_TIME_FILE, read_csv, read_wall_time
from sumo_bridge.view_record import VIEW_FILE


def _fmt(mean: float, ci: float, digits: int = 2) -> str:
    if math.isnan(mean):
        return "n/a"
    return f"{mean:.{digits}f}" + (f" ± {ci:.{digits}f}" if ci else "")


def _number(value, spec: str, missing: str = "n/a") -> str:
    """``value`` formatted, or ``missing`` where results.csv holds no number (a metric that was never finite)."""
    return format(value, spec) if isinstance(value, float) else missing


def _table(rows: list[dict], quantity: str, paper: dict, unit: str, better: str, demands: list[float]) -> list[str]:
    """One of Tables 4/5: ours (paper) per cell, and improvement/reduction vs our 0 % baseline."""
    title = "Speed" if quantity == "avg_speed_mps" else "Fuel"
    change = "Improvement (%)" if better == "higher" else "Reduction (%)"
    lines = []
    for cls in ("ramp", "mainline"):
        values = cell_values(rows, f"{cls}_{quantity}")
        lines += [f"| {cls.capitalize()} | | Baseline | 30% | 70% | 100% |", "|---|---|---|---|---|---|"]
        for demand in demands:
            p_values = paper.get((demand, cls))
            ours = [mean_ci(values.get((demand, pen), [])) for pen in PENETRATIONS]
            base = ours[0][0]
            cells = []
            for k, (m, ci) in enumerate(ours):
                paper_txt = f" ({p_values[k]:g})" if p_values else ""
                cells.append(_fmt(m, ci) + paper_txt)
            changes = []
            for k, (m, _) in enumerate(ours):
                ours_change = (m - base) / base * 100 if better == "higher" else (base - m) / base * 100
                if p_values:
                    pb = p_values[0]
                    paper_change = ((p_values[k] - pb) if better == "higher" else (pb - p_values[k])) / pb * 100
                    changes.append(f"{ours_change:.1f} ({paper_change:.1f})" if math.isfinite(ours_change) else "n/a")
                else:
                    changes.append(f"{ours_change:.1f}" if math.isfinite(ours_change) else "n/a")
            level = LEVELS.get(demand, f"{demand:g} veh/h")
            lines.append(f"| {level} | {title} ({unit}) | " + " | ".join(cells) + " |")
            lines.append(f"| | {change} | " + " | ".join(changes) + " |")
        lines.append("")
    return lines


def write_report(out: Path) -> Path:
    """report.md, report.html and the PNG figures of a sweep folder (and each run's view page, where missing)."""
    all_rows = read_csv(out / "results.csv")
    variants = _variants(out)
    strategies = strategies_of(all_rows)
    first_variant = [r for r in all_rows if r["variant"] == 0]
    rows = of_strategy(first_variant, strategies[0]) if strategies else first_variant  # Tables 4-5
    demands = sorted({r["demand"] for r in all_rows}, reverse=True)
    seeds = sorted({int(r["seed"]) for r in all_rows})
    failed = [r for r in all_rows if r["status"] != "ok"]
    lines = ["# rampgame: the paper's experiment", "",
             f"Strategies: {', '.join(strategies) or 'n/a'}" + (f" (Tables 4-5 and the figures: {strategies[0]}; "
                                                                "all of them side by side at the end)"
                                                                if len(strategies) > 1 else "") + ".",
             f"Runs: {len(all_rows)} ({len(failed)} failed); seeds {seeds}; mode "
             f"{sorted({r['mode'] for r in all_rows if r['status'] == 'ok'})}.",
             _wall_time_line(out, all_rows), "",
             f"SUMO's drivers yield to CAVs that signal a merge (bridge.humans_yield_to_cavs): "
             f"{sorted({str(r.get('humans_yield_to_cavs', 'n/a')) for r in all_rows if r['status'] == 'ok'})}.", "",
             f"Parameters overridden (variant 0, Tables 4-5): {describe(variants[0])}." if variants else "",
             "" if len(variants) < 2 else f"Variants: {len(variants)} (side by side at the end).", "",
             "Each cell: ours (the paper's value in brackets); with several seeds, mean ± 95 % CI. "
             "Changes are against our own 0 % baseline (the paper's against its own).", "",
             "## Table 4: average speed (VMT / VHT)", ""]
    lines += _table(rows, "avg_speed_mps", PAPER_SPEED, "m/s", "higher", demands)
    lines += ["## Table 5: fuel, MOVES operating modes as MOVESTAR computes them (docs/scenario.md, \"Fuel\")", ""]
    lines += _table(rows, "fuel_g_per_mile", PAPER_FUEL, "g/mile", "lower", demands)
    lines += ["## Fuel, SUMO HBEFA4 (PC_petrol_Euro-4), for comparison", ""]
    lines += _table(rows, "fuel_g_per_mile_hbefa", {}, "g/mile", "lower", demands)
    lines += ["## Safety and health of the runs", "",
              "| strategy | demand | CAVs | seed | collisions (CAV) | teleports | emergency brakes | min TTC s | "
              "merged (in zone) | longest zone-end wait s (CAV) | uncommanded lane changes | fallback steps | "
              "rejected | sim s | wall s | view |",
              "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in all_rows:
        label = (r["strategy"] or "-") + (f" (v{int(r['variant'])})" if len(variants) > 1 else "")
        if r["status"] != "ok":
            lines.append(f"| {label} | {r['demand']:g} | {r['penetration']:g} | {int(r['seed'])} | "
                         f"{r['status']}: see {r['run_dir']}/run.log | | | | | | | | | | | |")
            continue
        lines.append(f"| {label} | {r['demand']:g} | {r['penetration']:g} | {int(r['seed'])} | "
                     f"{int(r['collisions'])} "
                     f"({int(r['cav_collisions'])}) | {int(r['teleports'])} | {int(r['emergency_brakes'])} | "
                     f"{_number(r['min_ttc_s'], '.2f', 'none closing')} | "
                     f"{int(r['merged'])} ({int(r['merged_within_zone'])}) | "
                     f"{r['max_zone_end_wait_s']:.1f} ({r['cav_max_zone_end_wait_s']:.1f}) | "
                     f"{int(r['uncommanded_lane_changes'])} | "
                     f"{int(r['fallback_steps'])} | {int(r['rejected_commands'])} | {r['sim_time_s']:.0f} | "
                     f"{r['wall_time_s']:.0f} | {_view_link(r, out)} |")
    lines += ["", "## Figures", "", "![speed](fig4_speed.png)", "", "![fuel](fig5_fuel.png)", "",
              "![lines](vs_penetration.png)", "", "![time-space](time_space.png)", ""]
    speed_fuel_bars(rows, demands, "avg_speed_mps", PAPER_SPEED, "average speed (m/s)", out / "fig4_speed.png")
    speed_fuel_bars(rows, demands, "fuel_g_per_mile", PAPER_FUEL, "fuel (g/mile, MOVESTAR)", out / "fig5_fuel.png")
    lines_vs_penetration(rows, demands, out / "vs_penetration.png")
    time_space(rows, demands, out / "time_space.png")
    if len(seeds) >= MIN_SEEDS:
        lines += ["## The paper's single runs among the platform's (docs/fidelity.md)", "",
                  "The paper ran one simulation per cell: its value against the spread of the platform's single "
                  "runs (improvements and reductions against the same seed's baseline run).", ""]
        lines += fidelity_table(rows)
        lines += ["", "Cell by cell, the paper's numbers within the 2.5-97.5 % range of the platform's single runs:",
                  ""] + fidelity_cell_lines(rows)
        lines += [""] + [f"![{path.stem}]({path.name})" for path in fidelity_figures(rows, out)] + [""]
    if len(strategies) > 1:
        lines += _comparison(first_variant, strategies, demands)
        strategy_bars(first_variant, strategies, demands, out / "strategies.png")
    if len(variants) > 1:
        lines += _variant_table(all_rows, variants, demands)
    report = out / "report.md"
    report.write_text("\n".join(lines) + "\n")
    write_report_page(out, report)
    return report


def _view_link(row: dict, out: Path) -> str:
    """A markdown link from the report to the run's view page, made (or made again) if its view.npz is newer;
    empty for a run that kept no view record (a committed sweep keeps only metrics.json)."""
    run_dir = Path(row["run_dir"])
    record, page = run_dir / VIEW_FILE, run_dir / VIEW_PAGE
    if not record.is_file():
        return ""
    if not page.is_file() or page.stat().st_mtime < record.stat().st_mtime:
        view_page_of(run_dir)
    return f"[view]({Path(os.path.relpath(page, out)).as_posix()})"


def _variants(out: Path) -> list[dict]:
    """The sweep's variants (VARIANTS_FILE, written when it overrides parameters; [] when it does not)."""
    path = out / VARIANTS_FILE
    return load_variants(path) if path.exists() else []


VARIANT_COLUMNS = (("ramp_avg_speed_mps", 2), ("ramp_avg_speed_with_entry_wait_mps", 2), ("ramp_entry_wait_s", 1),
                   ("mainline_avg_speed_mps", 2), ("mainline_avg_speed_with_entry_wait_mps", 2),
                   ("mainline_entry_wait_s", 1), ("ramp_fuel_g_per_mile", 1), ("mainline_fuel_g_per_mile", 1))


def _variant_table(rows: list[dict], variants: list[dict], demands: list[float]) -> list[str]:
    """Every variant's overrides and, per cell, its speeds (the paper's measure and with the entry wait counted) and
    fuel (the first strategy; mean ± 95 % CI), the ramp gains against the variant's own baseline (means), its
    collisions and its longest CAV zone-end wait over the runs."""
    lines = ["", "## Variants", "", "Ramp gains against the same variant's 0 % row (means over its runs), in the "
             "paper's measure and with each vehicle's entry wait counted in its time; collisions summed and the "
             "longest CAV zone-end wait over the cell's runs.", "",
             "| variant | demand | CAVs | runs | ramp speed m/s | ramp, entry wait counted | ramp entry wait s | "
             "mainline speed m/s | mainline, entry wait counted | mainline entry wait s | ramp fuel g/mile | "
             "mainline fuel g/mile | ramp gain % | ramp gain %, wait counted | collisions | CAV zone-end wait s | "
             "parameters |", "|" + "---|" * 17]
    first = strategies_of(rows)[:1] or [""]
    for index, variant in enumerate(variants):
        for demand in demands:
            baseline = [r for r in cell_runs(rows, demand, 0.0, "") if r["variant"] == index]
            for penetration in sorted({r["penetration"] for r in rows}):
                runs = [r for r in cell_runs(rows, demand, penetration, first[0] if penetration > 0 else "")
                        if r["variant"] == index]
                if not runs:
                    continue
                cells = [_fmt(*mean_ci([r[c] for r in runs]), digits) for c, digits in VARIANT_COLUMNS]
                gains = [_gain(runs, baseline, column) if penetration > 0 else "–"
                         for column in ("ramp_avg_speed_mps", "ramp_avg_speed_with_entry_wait_mps")]
                collisions = int(sum(r["collisions"] for r in runs))
                wait = _number(max(r["cav_max_zone_end_wait_s"] for r in runs), ".1f") if penetration > 0 else "–"
                lines.append(f"| {index} | {demand:g} | {penetration:.0%} | {len(runs)} | {' | '.join(cells)} | "
                             f"{' | '.join(gains)} | {collisions} | {wait} | "
                             f"{describe(variant)} |")
    return lines + [""]


def _gain(runs: list[dict], baseline: list[dict], column: str) -> str:
    """The runs' mean of ``column`` against the baseline's, in % (n/a without a baseline)."""
    if not baseline:
        return "n/a"
    mean = sum(r[column] for r in runs) / len(runs)
    return f"{change(mean, sum(r[column] for r in baseline) / len(baseline), 'higher'):+.1f}"


def _comparison(rows: list[dict], strategies: list[str], demands: list[float]) -> list[str]:
    """The strategies side by side per cell: speeds and fuel (mean ± 95 % CI over seeds), the lowest TTC, the
    share of merges within the zone and the collisions over all seeds."""
    lines = ["## Strategies side by side", "",
             "Same traffic, seeds and metrics for each strategy; the 0 % row (no CAVs) is their common baseline. "
             "Mean ± 95 % CI over seeds; min TTC and collisions over all seeds.", ""]
    header = "| demand | CAVs | strategy | " + " | ".join(label for _, label, _ in COMPARED) + \
        " | min TTC s | merged within zone % | collisions |"
    for demand in demands:
        lines += [header, "|" + "---|" * (len(COMPARED) + 6)]
        for penetration in PENETRATIONS:
            for strategy in strategies if penetration > 0 else [""]:
                cell = cell_runs(rows, demand, penetration, strategy)
                if not cell:
                    continue
                stats = [_fmt(*mean_ci([r[column] for r in cell]), digits) for column, _, digits in COMPARED]
                merged = sum(r["merged"] for r in cell)
                within = 100 * sum(r["merged_within_zone"] for r in cell) / merged if merged else math.nan
                lines.append(f"| {demand:g} | {penetration:.0%} | {strategy or '(none)'} | " + " | ".join(stats) +
                             f" | {min(r['min_ttc_s'] for r in cell):.2f} | {within:.1f} | "
                             f"{int(sum(r['collisions'] for r in cell))} |")
        lines.append("")
    lines += _paired(rows, strategies, demands)
    return lines + ["![strategies](strategies.png)", ""]


def _paired(rows: list[dict], strategies: list[str], demands: list[float]) -> list[str]:
    """Each strategy against the first one, paired by seed: mean ± 95 % CI, bold where the CI excludes zero."""
    reference = strategies[0]
    lines = [f"### Paired differences against {reference}", "",
             "Same seed, same traffic: each value is the mean over seeds of (strategy − "
             f"{reference}) ± its 95 % CI; **bold** where the CI excludes zero.", "",
             "| demand | CAVs | strategy | seeds | " + " | ".join(label for _, label, _ in COMPARED) + " |",
             "|" + "---|" * (len(COMPARED) + 4)]
    for demand in demands:
        for penetration in PENETRATIONS[1:]:
            for strategy in strategies[1:]:
                cells = [paired_differences(rows, demand, penetration, strategy, reference, column)
                         for column, _, _ in COMPARED]
                if not cells[0]:
                    continue
                stats = []
                for values, (_, _, digits) in zip(cells, COMPARED):
                    mean, ci = mean_ci(values)
                    text = f"{mean:+.{digits}f} ± {ci:.{digits}f}"
                    stats.append(f"**{text}**" if len(values) > 1 and abs(mean) > ci else text)
                lines.append(f"| {demand:g} | {penetration:.0%} | {strategy} | {len(cells[0])} | "
                             + " | ".join(stats) + " |")
    return lines + [""]


def _wall_time_line(out: Path, rows: list[dict]) -> str:
    """The sweep's wall time as its last running invocation measured it, with how many of the runs that ran, and
    the runs' own wall times summed (a sweep resumed over several sessions: no one invocation timed them all)."""
    wall = read_wall_time(out / WALL_TIME_FILE)
    if wall is None:
        return ""
    seconds, ran = wall
    own = sum(r["wall_time_s"] for r in rows if r["status"] == "ok" and isinstance(r["wall_time_s"], float))
    if ran is None:
        return f"Sweep wall time: {seconds:.1f} s."
    return (f"Sweep wall time: {seconds:.1f} s for the {ran} run(s) its last invocation ran, of {len(rows)}; "
            f"the runs' own wall times sum to {own:.0f} s.")
