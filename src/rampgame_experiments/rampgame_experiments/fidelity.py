"""The paper's single runs inside the platform's distribution of single runs (docs/fidelity.md).

The paper reports one simulation per cell of Tables 4-5. What its value should be compared with is therefore the
platform's spread of single runs, not only their mean: for every number of the two tables (each class's speed and
fuel per cell, and each improvement or reduction against the baseline) this module gives, over a sweep's seeds,
the mean with its 95 % confidence interval, the standard deviation, the 2.5-97.5 % range of the runs, the 95 %
prediction interval of one more run, and the percentile of the paper's value among the runs. A single run's
improvement is taken against the baseline run of the same seed (the same demand draw), as one simulation per
cell would give it.
"""

from __future__ import annotations

import math
import statistics
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy import stats

from rampgame_experiments.paper import LEVELS, PAPER_FUEL, PAPER_SPEED, PENETRATIONS

MIN_SEEDS = 10  # the report shows the spread from this many seeds a cell on
TABLES = (("Table 4", "avg_speed_mps", "speed", "m/s", PAPER_SPEED, "higher"),
          ("Table 5", "fuel_g_per_mile", "fuel", "g/mile", PAPER_FUEL, "lower"))
CLASSES = ("ramp", "mainline")


@dataclass(frozen=True)
class Spread:
    """A cell's single runs against the paper's one value."""

    n: int
    mean: float
    ci: float          # half width of the mean's 95 % confidence interval (Student t, n - 1 df)
    sd: float
    low: float         # 2.5 % of the runs (linear interpolation between order statistics)
    high: float        # 97.5 %
    pi: float          # half width of the 95 % prediction interval of one more run: t * sd * sqrt(1 + 1/n)
    paper: float
    percentile: float  # of the paper's value among the runs: % below it, ties counted half

    @property
    def paper_inside(self) -> bool:
        """Whether the paper's value lies within the 2.5-97.5 % range of the single runs."""
        return self.low <= self.paper <= self.high


def t_975(df: int) -> float:
    """The 97.5 % quantile of Student's t with ``df`` degrees of freedom."""
    return float(stats.t.ppf(0.975, df))


def paper_percentile(values: list[float], paper: float) -> float:
    """The percentile of ``paper`` among ``values``: the share below it, ties counted half, in %."""
    below = sum(v < paper for v in values)
    ties = sum(v == paper for v in values)
    return 100.0 * (below + 0.5 * ties) / len(values)


def spread(values: list[float], paper: float) -> Spread:
    """The spread of ``values`` (two or more single runs) and where ``paper`` falls in it."""
    if len(values) < 2:
        raise ValueError(f"a spread needs two runs or more, got {len(values)}")
    n, mean, sd = len(values), statistics.fmean(values), statistics.stdev(values)
    t = t_975(n - 1)
    low, high = np.percentile(values, [2.5, 97.5])
    return Spread(n, mean, t * sd / math.sqrt(n), sd, float(low), float(high), t * sd * math.sqrt(1 + 1 / n),
                  paper, paper_percentile(values, paper))


def change(value: float, base: float, better: str) -> float:
    """The improvement (``better`` = "higher") or reduction ("lower") of ``value`` against ``base``, in %."""
    return ((value - base) if better == "higher" else (base - value)) / base * 100.0


def _per_seed(rows: list[dict], column: str, demand: float, penetration: float) -> dict[int, float]:
    return {int(r["seed"]): r[column] for r in rows
            if r["status"] == "ok" and r["demand"] == demand and r["penetration"] == penetration
            and isinstance(r[column], float) and math.isfinite(r[column])}


def _single_runs(rows: list[dict], quantity: str, paper: dict, better: str, cls: str, demand: float, k: int
                 ) -> tuple[list[float], list[float], float | None, float | None]:
    """A cell's single runs of one class and quantity: their values, their changes against the same seed's baseline
    run, and the paper's value and change (None where the paper has no such row)."""
    column, penetration = f"{cls}_{quantity}", PENETRATIONS[k]
    runs = _per_seed(rows, column, demand, penetration)
    base = _per_seed(rows, column, demand, 0.0)
    changes = [change(v, base[seed], better) for seed, v in runs.items() if seed in base] if penetration > 0 else []
    values = paper.get((demand, cls))
    if values is None:
        return list(runs.values()), changes, None, None
    return list(runs.values()), changes, values[k], change(values[k], values[0], better)


def fidelity_rows(rows: list[dict]) -> list[dict]:
    """Every number of Tables 4-5 the sweep's ``rows`` have two runs or more of: the table, class, demand,
    penetration, what is measured ("value" or "change", against the same seed's baseline) and its
    :class:`Spread`."""
    out = []
    demands = sorted({r["demand"] for r in rows}, reverse=True)
    for table, quantity, _, _, paper, better in TABLES:
        for cls in CLASSES:
            for demand in demands:
                for k, penetration in enumerate(PENETRATIONS):
                    values, changes, paper_value, paper_change = _single_runs(rows, quantity, paper, better, cls,
                                                                              demand, k)
                    if paper_value is None:
                        continue
                    entry = dict(table=table, cls=cls, demand=demand, penetration=penetration)
                    if len(values) >= 2:
                        out.append(dict(entry, measure="value", spread=spread(values, paper_value)))
                    if len(changes) >= 2:
                        out.append(dict(entry, measure="change", spread=spread(changes, paper_change)))
    return out


def fidelity_table(rows: list[dict]) -> list[str]:
    """The markdown table of :func:`fidelity_rows`, one line per number of the paper."""
    lines = ["| table | class | demand | CAVs | measure | runs | mean ± 95 % CI | SD | 2.5-97.5 % of runs | "
             "95 % PI of one run | paper | paper's percentile |", "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for e in fidelity_rows(rows):
        s: Spread = e["spread"]
        measure = "value" if e["measure"] == "value" else (
            "improvement %" if e["table"] == "Table 4" else "reduction %")
        flag = "" if s.paper_inside else " (outside)"
        lines.append(f"| {e['table']} | {e['cls']} | {LEVELS.get(e['demand'], e['demand'])} | "
                     f"{e['penetration']:.0%} | {measure} | {s.n} | {s.mean:.2f} ± {s.ci:.2f} | {s.sd:.2f} | "
                     f"{s.low:.2f} .. {s.high:.2f} | {s.mean - s.pi:.2f} .. {s.mean + s.pi:.2f} | {s.paper:.2f}"
                     f"{flag} | {s.percentile:.0f} |")
    return lines


def _name(entry: dict) -> str:
    """A number of the paper by what it measures: "ramp speed", "mainline fuel reduction", ..."""
    quantity = "speed" if entry["table"] == "Table 4" else "fuel"
    suffix = "" if entry["measure"] == "value" else (" improvement" if quantity == "speed" else " reduction")
    return f"{entry['cls']} {quantity}{suffix}"


def fidelity_cell_lines(rows: list[dict]) -> list[str]:
    """One line per cell (demand, CAV share): how many of the paper's numbers of that cell lie within the
    platform's 2.5-97.5 % range of single runs, and each one outside with the paper's percentile; then the
    count over all cells."""
    entries = fidelity_rows(rows)
    cells = sorted({(e["demand"], e["penetration"]) for e in entries}, key=lambda c: (-c[0], c[1]))
    lines = []
    for demand, penetration in cells:
        of_cell = [e for e in entries if (e["demand"], e["penetration"]) == (demand, penetration)]
        outside = [f"{_name(e)} (percentile {e['spread'].percentile:.0f})" for e in of_cell
                   if not e["spread"].paper_inside]
        inside = len(of_cell) - len(outside)
        lines.append(f"- **{LEVELS.get(demand, demand)}, {penetration:.0%}**: {inside} of {len(of_cell)} inside"
                     + (f"; outside: {', '.join(outside)}" if outside else ""))
    inside = sum(e["spread"].paper_inside for e in entries)
    lines.append(f"- **All cells**: {inside} of {len(entries)} of the paper's numbers inside the range of single runs")
    return lines


def fidelity_figures(rows: list[dict], out: Path) -> list[Path]:
    """One figure per table: each cell's single runs as points, their 2.5-97.5 % range as a bar, the paper's
    value as a cross; one row per class and measure (ramp, its improvement or reduction, mainline, its change),
    one column per demand. Returns the PNG paths."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    demands = sorted({r["demand"] for r in rows}, reverse=True)
    panels = [(cls, measure) for cls in CLASSES for measure in ("value", "change")]
    paths = []
    jitter = np.random.default_rng(0)  # the points' horizontal spread only: the figure is the same every time
    for table, quantity, name, unit, paper, better in TABLES:
        fig, axes = plt.subplots(len(panels), len(demands), figsize=(3.6 * len(demands), 3.0 * len(panels)),
                                 squeeze=False)
        for row_i, (cls, measure) in enumerate(panels):
            for col_i, demand in enumerate(demands):
                ax = axes[row_i][col_i]
                for k in range(len(PENETRATIONS)):
                    values, changes, paper_value, paper_change = _single_runs(rows, quantity, paper, better, cls,
                                                                              demand, k)
                    runs, mark = (values, paper_value) if measure == "value" else (changes, paper_change)
                    if runs:
                        ax.scatter(k + jitter.uniform(-0.15, 0.15, len(runs)), runs, s=9, color="tab:blue",
                                   alpha=0.6, label="platform, one run" if k == 1 else None)
                    if len(runs) >= 2:
                        low, high = np.percentile(runs, [2.5, 97.5])
                        ax.plot([k + 0.25, k + 0.25], [low, high], color="tab:blue", lw=2,
                                label="2.5-97.5 % of runs" if k == 1 else None)
                    if mark is not None and (measure == "value" or k > 0):
                        ax.scatter([k], [mark], marker="x", s=60, color="tab:red", zorder=3,
                                   label="paper (one run)" if k == 1 else None)
                ax.set_xticks(range(len(PENETRATIONS)), [f"{p:.0%}" for p in PENETRATIONS])
                what = "" if measure == "value" else (", improvement" if better == "higher" else ", reduction")
                ax.set_title(f"{LEVELS.get(demand, demand)}, {cls}{what}", fontsize=9)
                if col_i == 0:
                    ax.set_ylabel(f"{name} ({unit})" if measure == "value" else "% against the same seed's 0 %")
        axes[0][0].legend(fontsize=7)
        fig.suptitle(f"{table}: the paper's value among the platform's single runs")
        fig.tight_layout()
        path = out / f"fidelity_{name}.png"
        fig.savefig(path, dpi=110)
        plt.close(fig)
        paths.append(path)
    return paths
