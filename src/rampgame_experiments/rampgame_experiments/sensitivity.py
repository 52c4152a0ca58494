"""What decides the size of the gains: Morris elementary effects over the inputs the paper does not give.

The design (SALib's Morris sampler) is a set of trajectories through the factors' ranges; each point of a
trajectory is a variant of the parameters (:mod:`rampgame_experiments.overrides`) and runs as a sweep of the
congested row: the runs with CAVs at every point, the run without CAVs once per distinct setting of the
inputs it depends on (a CAV-side factor leaves it as it is). Trajectory ``t`` runs on seed ``seed + t``: the
points of one trajectory share their traffic (common random numbers), the trajectories sample the seeds.
Responses per point: the baseline ramp speed, the ramp and mainline gains at 30 and 70 % CAVs (%, paired on
the point's own baseline), the ramp fuel reduction at 100 % (%) and the two fuel levels behind it (the baseline's
and the 100 % run's ramp fuel, g/mile). SALib's Morris analysis gives each
factor's mean absolute elementary effect ``mu*`` (the response's change over the factor's whole range) with a
bootstrap 95 % CI, its signed mean ``mu`` and spread ``sigma``; a placebo factor (a change no physics can see)
measures what the traffic's own chaos does.
"""

from __future__ import annotations

import dataclasses
import json
import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from rampgame_experiments.fidelity import t_975
from rampgame_experiments.overrides import apply, read_keyed_file
from rampgame_run.run_config import RunConfig
from rampgame_experiments.sweep import SweepSpec, run_sweep

CAV_SIDE = ("strategy.", "radar.", "v2v.")  # inputs a run without CAVs does not depend on
PENETRATIONS = (0.3, 0.7, 1.0)
RESPONSES = {
    "baseline_ramp_speed_mps": "baseline ramp speed (m/s)",
    "ramp_gain_30_pct": "ramp speed gain at 30 % (%)",
    "ramp_gain_70_pct": "ramp speed gain at 70 % (%)",
    "mainline_gain_30_pct": "mainline speed gain at 30 % (%)",
    "mainline_gain_70_pct": "mainline speed gain at 70 % (%)",
    "ramp_fuel_reduction_100_pct": "ramp fuel reduction at 100 % (%)",
    "baseline_ramp_fuel_g_per_mile": "baseline ramp fuel (g/mile)",
    "ramp_fuel_100_g_per_mile": "ramp fuel at 100 % (g/mile)",
}
# What a copy of a study folder needs to resume it (each run's metrics.json: a run whose metrics.json exists is not
# run again) and to read it: the folder's .gitignore keeps exactly these, so the folder can be committed as it grows
# and a clone of it goes on where it stopped; trajectories, SUMO's outputs and logs stay out.
KEPT_FILES = ("metrics.json", "results.csv", "variants.yaml", "design.csv", "effects.json", "tornado.png",
              "sensitivity.md", ".gitignore")


@dataclass(frozen=True)
class Factor:
    """One input and its plausible range; ``width``: for a driver range, its width around the value (the centre);
    ``placebo``: a change no physics can see, whose effect is the floor under every other (the traffic's chaos)."""

    key: str
    low: float
    high: float
    why: str
    width: float | None = None
    integer: bool = False
    placebo: bool = False

    def value(self, x: float) -> Any:
        """The parameter value of a point ``x`` in [low, high]."""
        if self.integer:
            return int(round(x))
        if self.width is not None:
            return [round(float(x) - self.width / 2, 6), round(float(x) + self.width / 2, 6)]
        return round(float(x), 6)


def load_factors(path: Path) -> list[Factor]:
    """The factors of a YAML file ``factors: [{key, low, high, why, width?, integer?}, ...]``."""
    entries = read_keyed_file(path, "factors")
    if not isinstance(entries, list) or len(entries) < 2:
        raise ValueError(f"factors file {path} must hold 'factors:', a list of two or more factors")
    known = {f.name for f in dataclasses.fields(Factor)}
    factors = []
    for entry in entries:
        if not isinstance(entry, dict) or not {"key", "low", "high", "why"} <= set(entry) or set(entry) - known:
            raise ValueError(f"factors file {path}: each factor has key, low, high, why (and optionally width, "
                             f"integer, placebo), got {entry!r}")
        factor = Factor(**entry)
        if not factor.low < factor.high:
            raise ValueError(f"factor {factor.key}: low ({factor.low}) must be below high ({factor.high})")
        factors.append(factor)
    if len({f.key for f in factors}) < len(factors):
        raise ValueError(f"factors file {path} names a key twice")
    if sum(f.placebo for f in factors) > 1:
        raise ValueError(f"factors file {path} marks more than one factor as the placebo")
    return factors


def design(factors: Sequence[Factor], trajectories: int, levels: int, seed: int) -> np.ndarray:
    """The Morris design: ``trajectories * (len(factors) + 1)`` points, one factor moved between neighbours."""
    from SALib.sample import morris

    return morris.sample(_problem(factors), trajectories, num_levels=levels, seed=seed)


def _problem(factors: Sequence[Factor]) -> dict:
    return {"num_vars": len(factors), "names": [f.key for f in factors],
            "bounds": [[f.low, f.high] for f in factors]}


def variants_of(factors: Sequence[Factor], points: np.ndarray) -> list[dict[str, Any]]:
    """Each design point as a variant (key -> parameter value)."""
    return [{f.key: f.value(x) for f, x in zip(factors, point)} for point in points]


def baseline_part(variant: dict[str, Any]) -> dict[str, Any]:
    """What of a variant a run without CAVs depends on."""
    return {k: v for k, v in variant.items() if not k.startswith(CAV_SIDE)}


@dataclass(frozen=True)
class StudySpec:
    """A Morris study of the congested row."""

    base: RunConfig
    factors: tuple[Factor, ...]
    out: Path
    trajectories: int = 4
    levels: int = 4
    seed: int = 1
    demand: float = 3400.0
    jobs: int = 2
    cluster: str | None = None

    def validate(self) -> None:
        """Every point of the design is a valid run (before anything runs)."""
        if self.trajectories < 2:
            raise ValueError(f"--trajectories must be >= 2 (the CIs need several), got {self.trajectories}")
        if self.levels < 2 or self.levels % 2:
            raise ValueError(f"--levels must be an even number >= 2, got {self.levels}")
        for variant in variants_of(self.factors, design(self.factors, self.trajectories, self.levels, self.seed)):
            for penetration in (0.0, *PENETRATIONS):
                apply(self.base, variant).for_cell(self.demand, penetration, self.seed, self.out).validate()


def run_study(spec: StudySpec) -> Path:
    """Run the design (through the sweep), analyse it, write ``sensitivity.md`` and the figure; returns the page."""
    points = design(spec.factors, spec.trajectories, spec.levels, spec.seed)
    spec.out.mkdir(parents=True, exist_ok=True)
    (spec.out / ".gitignore").write_text(gitignore())
    per_trajectory = len(spec.factors) + 1
    variants = variants_of(spec.factors, points)
    bases = {spec.base.strategy_name: spec.base}
    responses = []
    for t in range(spec.trajectories):
        seed, folder = spec.seed + t, spec.out / f"trajectory_{t}"
        mine = variants[t * per_trajectory:(t + 1) * per_trajectory]
        baselines = list({json.dumps(baseline_part(v), sort_keys=True): baseline_part(v) for v in mine}.values())
        common = dict(demands=(spec.demand,), seeds=(seed,), jobs=spec.jobs, cluster=spec.cluster)
        without = run_sweep(SweepSpec(bases, penetrations=(0.0,), out=folder / "no_cavs", variants=tuple(baselines),
                                      **common))
        with_cavs = run_sweep(SweepSpec(bases, penetrations=PENETRATIONS, out=folder / "cavs",
                                        variants=tuple(mine), **common))
        responses += [_responses(without, with_cavs, baselines.index(baseline_part(v)), i)
                      for i, v in enumerate(mine)]
    return write_study(spec, points, np.array(responses))


def gitignore() -> str:
    """A study folder's .gitignore: everything but :data:`KEPT_FILES` (folders are entered)."""
    return "\n".join(["# what a clone of this study needs to resume it (rampgame sensitivity): each run's "
                      "metrics.json, the tables, the page", "*", "!*/", *(f"!{name}" for name in KEPT_FILES)]) + "\n"


def _responses(without: list[dict], with_cavs: list[dict], baseline: int, variant: int) -> list[float]:
    base = next(r for r in without if r["variant"] == baseline)
    cells = {r["penetration"]: r for r in with_cavs if r["variant"] == variant}
    if base["status"] != "ok" or any(cells[p]["status"] != "ok" for p in PENETRATIONS):
        raise RuntimeError(f"a run of design point {variant} failed: see {base.get('run_dir')} and its neighbours")

    def gain(cls: str, p: float) -> float:
        return 100.0 * (cells[p][f"{cls}_avg_speed_mps"] / base[f"{cls}_avg_speed_mps"] - 1.0)

    fuel0, fuel100 = base["ramp_fuel_g_per_mile"], cells[1.0]["ramp_fuel_g_per_mile"]
    return [base["ramp_avg_speed_mps"], gain("ramp", 0.3), gain("ramp", 0.7), gain("mainline", 0.3),
            gain("mainline", 0.7), 100.0 * (1.0 - fuel100 / fuel0), fuel0, fuel100]


def analyse(factors: Sequence[Factor], points: np.ndarray, responses: np.ndarray, levels: int,
            seed: int) -> dict[str, list[dict[str, float]]]:
    """Per response, per factor: mu*, its 95 % CI half width, mu and sigma (SALib's Morris analysis).

    The CI is Student's t over the trajectories' absolute elementary effects (``r - 1`` degrees of freedom: 3 for
    four trajectories), what so few draws support; SALib's bootstrap of the same effects (``mu_star_ci_bootstrap``,
    kept beside it) resamples four values and understates the spread."""
    from SALib.analyze import morris

    trajectory_size = len(factors) + 1
    out = {}
    for j, name in enumerate(RESPONSES):
        result = morris.analyze(_problem(factors), points, responses[:, j], num_resamples=1000, conf_level=0.95,
                                num_levels=levels, seed=seed)
        # SALib 1.6's own elementary effects (factors x trajectories), those its mu* averages
        effects = np.abs(morris._compute_elementary_effects(points, responses[:, j], trajectory_size,
                                                            morris._compute_delta(levels)))
        trajectories = effects.shape[1]
        half_width = t_975(trajectories - 1) * effects.std(axis=1, ddof=1) / math.sqrt(trajectories)
        if not np.allclose(effects.mean(axis=1), result["mu_star"], rtol=1e-9, atol=1e-12):
            raise RuntimeError("the elementary effects do not give SALib's mu*: SALib's layout changed")
        out[name] = [{"factor": f.key, "mu_star": float(result["mu_star"][i]), "mu_star_ci": float(half_width[i]),
                      "mu_star_ci_bootstrap": float(result["mu_star_conf"][i]), "mu": float(result["mu"][i]),
                      "sigma": float(result["sigma"][i])} for i, f in enumerate(factors)]
    return out


def write_study(spec: StudySpec, points: np.ndarray, responses: np.ndarray) -> Path:
    """``design.csv`` (every point and its responses), ``effects.json``, ``tornado.png`` and ``sensitivity.md``."""
    effects = analyse(spec.factors, points, responses, spec.levels, spec.seed)
    header = ["trajectory", *(f.key for f in spec.factors), *RESPONSES]
    per_trajectory = len(spec.factors) + 1
    rows = [[str(i // per_trajectory), *(f"{x:.6g}" for x in p), *(f"{y:.6g}" for y in r)]
            for i, (p, r) in enumerate(zip(points, responses))]
    (spec.out / "design.csv").write_text("\n".join(",".join(row) for row in [header, *rows]) + "\n")
    (spec.out / "effects.json").write_text(json.dumps(effects, indent=2) + "\n")
    floors = {name: placebo_floor(spec.factors, rows) for name, rows in effects.items()}
    _tornado(effects, spec.out / "tornado.png", floors)
    lines = ["# What decides the gains: Morris elementary effects", "",
             f"{spec.trajectories} trajectories of {per_trajectory} points ({len(points)} design points, "
             f"{spec.levels} levels), seeds {spec.seed}..{spec.seed + spec.trajectories - 1}, "
             f"{spec.demand:g} veh/h, {spec.base.scenario.demand.duration:g} s of demand, strategy "
             f"{spec.base.strategy_name}. mu*: the mean absolute change of the response over the factor's whole "
             f"range (95 % CI: Student's t, {spec.trajectories - 1} degrees of freedom, over the trajectories' "
             "absolute effects; SALib's bootstrap CI beside it), mu: its signed mean, sigma: its spread "
             "(interactions, nonlinearity). The floor: the top of the placebo's interval.", "",
             "| factor | range | why |", "|---|---|---|"]
    lines += [f"| `{f.key}` | {f.low:g} – {f.high:g}{' (range centre)' if f.width is not None else ''} | {f.why} |"
              for f in spec.factors]
    for name, label in RESPONSES.items():
        values = responses[:, list(RESPONSES).index(name)]
        floor = placebo_floor(spec.factors, effects[name])
        lines += ["", f"## {label}", "", f"Over the design: mean {np.mean(values):.2f}, "
                  f"min {np.min(values):.2f}, max {np.max(values):.2f}."
                  + (f" The placebo's mu* + CI (the floor): {floor:.2f}." if floor is not None else ""), "",
                  "| factor | mu* ± 95 % CI (t) | bootstrap CI | mu | sigma | above the floor |",
                  "|---|---|---|---|---|---|"]
        for e in sorted(effects[name], key=lambda e: -e["mu_star"]):
            above = "—" if floor is None else ("yes" if e["mu_star"] - e["mu_star_ci"] > floor else "no")
            lines.append(f"| `{e['factor']}` | {e['mu_star']:.2f} ± {e['mu_star_ci']:.2f} | "
                         f"± {e['mu_star_ci_bootstrap']:.2f} | {e['mu']:+.2f} | {e['sigma']:.2f} | {above} |")
    lines += ["", "![tornado](tornado.png)", ""]
    page = spec.out / "sensitivity.md"
    page.write_text("\n".join(lines))
    return page


def placebo_floor(factors: Sequence[Factor], effects: list[dict[str, float]]) -> float | None:
    """The top of the placebo's own interval (its mu* plus its CI) for one response (None without a placebo): an
    effect whose CI stays above it is one the traffic's own chaos does not explain."""
    placebo = next((f.key for f in factors if f.placebo), None)
    return next((e["mu_star"] + e["mu_star_ci"] for e in effects if e["factor"] == placebo), None)


def _tornado(effects: dict[str, list[dict[str, float]]], path: Path, floors: dict[str, float | None]) -> None:
    """One panel per response: each factor's mu* with its CI, sorted, signed by mu (red: raises, blue: lowers),
    and the top of the placebo's interval as a dashed line (the floor)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, math.ceil(len(effects) / 2), figsize=(18, 10))
    for ax, (name, rows) in zip(axes.flat, effects.items()):
        rows = sorted(rows, key=lambda e: e["mu_star"])
        y = np.arange(len(rows))
        ax.barh(y, [e["mu_star"] for e in rows], xerr=[e["mu_star_ci"] for e in rows],
                color=["tab:red" if e["mu"] >= 0 else "tab:blue" for e in rows], capsize=2)
        ax.set_yticks(y, [e["factor"].replace("demand.drivers.", "drivers.") for e in rows], fontsize=7)
        if floors.get(name) is not None:
            ax.axvline(floors[name], color="black", linestyle="--", linewidth=1, label="placebo (floor)")
            ax.legend(fontsize=7, loc="lower right")
        ax.set_title(RESPONSES[name], fontsize=10)
        ax.set_xlabel("mu* (red: raises it, blue: lowers it)")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
