"""The report's figures (PNG, matplotlib): speed and fuel bars beside the paper's (Figs. 4-5), both against the
penetration, the time-space diagrams of the merge area, and the strategies side by side."""

from __future__ import annotations

import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from rampgame_experiments.cells import COMPARED, cell_runs, cell_values, mean_ci  # noqa: E402
from rampgame_experiments.paper import LEVELS, PAPER_FUEL, PAPER_SPEED, PENETRATIONS  # noqa: E402


def strategy_bars(rows: list[dict], strategies: list[str], demands: list[float], path: Path) -> None:
    """Ramp speed and ramp fuel per demand and penetration, one bar per strategy (95 % CI as error bars)."""
    fig, axes = plt.subplots(2, len(demands), figsize=(4.5 * len(demands), 7), squeeze=False)
    width = 0.8 / len(strategies)
    for col, demand in enumerate(demands):
        for row_i, (column, label, _) in enumerate(COMPARED[::2]):
            ax = axes[row_i][col]
            base, base_ci = mean_ci([r[column] for r in cell_runs(rows, demand, 0.0, "")])
            if not math.isnan(base):
                ax.axhspan(base - base_ci, base + base_ci, color="0.85")
                ax.axhline(base, color="0.4", linewidth=1, label="no CAVs")
            x = np.arange(len(PENETRATIONS) - 1)
            for k, strategy in enumerate(strategies):
                means, ci = zip(*(mean_ci([r[column] for r in cell_runs(rows, demand, p, strategy)])
                                  for p in PENETRATIONS[1:]))
                ax.bar(x + (k - (len(strategies) - 1) / 2) * width, means, width * 0.9, yerr=ci, capsize=3,
                       color=f"C{k}", label=strategy)
            ax.set_xticks(x, [f"{p:.0%}" for p in PENETRATIONS[1:]])
            ax.set_title(f"{LEVELS.get(demand, f'{demand:g} veh/h')}: {label}", fontsize=10)
            ax.grid(axis="y", alpha=0.3)
    axes[0][0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def speed_fuel_bars(rows, demands, quantity, paper, label, path: Path) -> None:
    """One quantity per class, demand and penetration: ours (95 % CI) and the paper's hatched."""
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.2), sharey=True)
    width = 0.2
    for ax, cls in zip(axes, ("ramp", "mainline")):
        values = cell_values(rows, f"{cls}_{quantity}")
        x = np.arange(len(demands))
        for k, pen in enumerate(PENETRATIONS):
            ours, ci = zip(*(mean_ci(values.get((d, pen), [])) for d in demands))
            theirs = [paper.get((d, cls), (math.nan,) * 4)[k] for d in demands]
            ax.bar(x + (k - 1.5) * width, ours, width * 0.9, yerr=ci, capsize=3, label=f"ours {pen:.0%}",
                   color=f"C{k}")
            ax.bar(x + (k - 1.5) * width, theirs, width * 0.9, fill=False, edgecolor="k", hatch="//",
                   label="paper" if k == 0 else None)
        ax.set_xticks(x, [LEVELS.get(d, f"{d:g}") + f"\n{d:g} veh/h" for d in demands])
        ax.set_title(f"{cls} vehicles")
        ax.set_ylabel(label)
        ax.grid(axis="y", alpha=0.3)
    axes[0].legend(fontsize=8, ncol=2)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def lines_vs_penetration(rows, demands, path: Path) -> None:
    """Speed and fuel of both classes against the penetration, one line per demand, the paper's dashed."""
    fig, axes = plt.subplots(2, 2, figsize=(11, 7), sharex=True)
    for col, cls in enumerate(("ramp", "mainline")):
        for row_i, (quantity, paper, label) in enumerate((("avg_speed_mps", PAPER_SPEED, "speed (m/s)"),
                                                          ("fuel_g_per_mile", PAPER_FUEL, "fuel (g/mile)"))):
            ax = axes[row_i][col]
            values = cell_values(rows, f"{cls}_{quantity}")
            for k, d in enumerate(demands):
                means, ci = zip(*(mean_ci(values.get((d, p), [])) for p in PENETRATIONS))
                ax.errorbar([p * 100 for p in PENETRATIONS], means, yerr=ci, fmt="-o", capsize=3, color=f"C{k}",
                            label=f"ours {d:g} veh/h")
                if (d, cls) in paper:
                    ax.plot([p * 100 for p in PENETRATIONS], paper[(d, cls)], "--", color=f"C{k}", alpha=0.6,
                            label=f"paper {d:g}")
            ax.set_title(f"{cls}: {label}")
            ax.set_xlabel("CAV penetration (%)")
            ax.grid(alpha=0.3)
    axes[0][0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def time_space(rows, demands, path: Path) -> None:
    """The first seed's time-space diagram of the merge area per cell (from each run's trajectories.npz)."""
    first_seed = min(int(r["seed"]) for r in rows)
    fig, axes = plt.subplots(len(demands), len(PENETRATIONS), figsize=(14, 3 * len(demands)), squeeze=False,
                             sharex=True, sharey=True)
    for i, d in enumerate(demands):
        for j, pen in enumerate(PENETRATIONS):
            ax = axes[i][j]
            ax.set_title(f"{d:g} veh/h, {pen:.0%} CAVs", fontsize=9)
            run = next((r for r in rows if r["demand"] == d and r["penetration"] == pen
                        and int(r["seed"]) == first_seed and r["status"] == "ok"), None)
            traj = Path(run["run_dir"]) / "trajectories.npz" if run else None
            if traj is None or not traj.exists():
                continue
            data = np.load(traj)
            near = (data["s"] > -250) & (data["s"] < 200) & (data["time"] < 900)
            ax.scatter(data["time"][near], data["s"][near], c=data["speed"][near], s=0.3, cmap="RdYlGn",
                       vmin=0, vmax=20, rasterized=True)
            ax.axhline(0, color="k", linewidth=0.5)
            ax.axhline(89, color="k", linewidth=0.5, linestyle=":")
    for ax in axes[-1]:
        ax.set_xlabel("time (s)")
    for row in axes:
        row[0].set_ylabel("s (m)")
    fig.suptitle("time-space diagrams of the merge area (first 900 s; colour: speed 0-20 m/s; "
                 "merge point and end of zone marked)")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
