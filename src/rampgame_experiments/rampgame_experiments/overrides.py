"""Parameter overrides of a sweep: ``--set KEY=VALUES`` and variant files, checked like every other input.

A key names one leaf of the run's configuration by its dotted path: ``strategy.<field>`` for the CAV
strategy (``StrategyConfig``), and ``<section>.<field>...`` or ``scenario.<section>.<field>...`` for the
scenario (``ScenarioConfig``: ``demand.ramp_share``, ``demand.drivers.lc_cooperative``, ``radar.range_noise_std``,
``v2v.loss``, ...). What the sweep sets per cell itself (demand, CAV share, seed, demand window) cannot be
overridden. A *variant* is one mapping of keys to values; a sweep runs its grid once per variant. Values are
converted and range-checked by the configuration's own types, so a bad key or value is a ``ValueError`` that
names it (the CLI's exit code 2) before any run starts.
"""

from __future__ import annotations

import dataclasses
import difflib
import itertools
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import yaml

from rampgame_cav.strategy import StrategyConfig
from rampgame_wire.config import flatten, unflatten
from sumo_bridge.scenario import ScenarioConfig

from rampgame_run.run_config import RunConfig

Variant = Mapping[str, Any]
PER_CELL = {"demand.flow_veh_per_h": "--demands", "demand.penetration": "--penetrations", "demand.seed": "--seeds",
            "demand.duration": "--duration"}
_SCENARIO_SECTIONS = {f.name for f in dataclasses.fields(ScenarioConfig)}


def canonical_key(key: str) -> str:
    """``key`` with its ``scenario.`` prefix dropped (``strategy.*`` and ``<section>.*`` stay as they are)."""
    key = key.strip()
    return key[len("scenario."):] if key.startswith("scenario.") else key


def parse_set(text: str) -> tuple[str, list[Any]]:
    """``KEY=V1,V2,...`` (each value a YAML scalar) or ``KEY=[V1, V2, ...]`` (a YAML list, for list-valued
    fields: ``demand.drivers.sigma=[[0.4,0.8],[0.5,0.9]]``) -> (key, values)."""
    key, sep, raw = text.partition("=")
    if not sep or not key.strip() or not raw.strip():
        raise ValueError(f"--set expects KEY=VALUE[,VALUE...], got {text!r}")
    try:
        values = yaml.safe_load(raw) if raw.lstrip().startswith("[") else \
            [yaml.safe_load(v) for v in raw.split(",")]
    except yaml.YAMLError as error:
        raise ValueError(f"--set {key}: cannot read the values {raw!r}: {error}") from error
    if not isinstance(values, list) or not values:
        raise ValueError(f"--set {key}: expected one or more values, got {raw!r}")
    return canonical_key(key), values


def grid_of(sets: Sequence[tuple[str, list[Any]]]) -> list[dict[str, Any]]:
    """Every combination of the ``--set`` values (one variant each; one empty variant without any)."""
    keys = [key for key, _ in sets]
    if len(set(keys)) < len(keys):
        raise ValueError(f"--set names a key twice: {', '.join(keys)}")
    return [dict(zip(keys, combination)) for combination in itertools.product(*(values for _, values in sets))]


def read_keyed_file(path: Path, key: str) -> Any:
    """What the YAML file ``path`` holds under its top-level ``key`` (None when it holds no mapping with it), for
    the experiments' list files (``variants:``, ``factors:``); ``ValueError`` naming the file when it cannot be
    read or parsed."""
    try:
        data = yaml.safe_load(Path(path).read_text())
    except OSError as error:
        raise ValueError(f"cannot read {key} file {path}: {error.strerror}") from error
    except yaml.YAMLError as error:
        raise ValueError(f"malformed {key} file {path}: {error}") from error
    return data.get(key) if isinstance(data, dict) else None


def load_variants(path: Path) -> list[dict[str, Any]]:
    """The variants of a YAML file ``variants: [{KEY: VALUE, ...}, ...]``."""
    variants = read_keyed_file(path, "variants")
    if not isinstance(variants, list) or not variants or not all(isinstance(v, dict) for v in variants):
        raise ValueError(f"variants file {path} must hold 'variants:', a non-empty list of KEY: VALUE mappings")
    return [{canonical_key(str(k)): v for k, v in variant.items()} for variant in variants]


def apply(config: RunConfig, variant: Variant) -> RunConfig:
    """``config`` with the variant's values; ``ValueError`` names an unknown key or a bad value."""
    scenario_changes, strategy_changes = {}, {}
    for key, value in variant.items():
        if key in PER_CELL:
            raise ValueError(f"{key} is set per cell by the sweep: use {PER_CELL[key]}")
        section, _, rest = key.partition(".")
        if section == "strategy":
            strategy_changes[rest] = value
        elif section in _SCENARIO_SECTIONS:
            scenario_changes[key] = value
        else:
            raise ValueError(f"unknown parameter {key!r}: a key starts with strategy. or a scenario section "
                             f"({', '.join(sorted(_SCENARIO_SECTIONS))})")
    scenario = _changed(config.scenario, scenario_changes, "scenario", ScenarioConfig.from_mapping)
    strategy = _changed(config.strategy, strategy_changes, "strategy", StrategyConfig.from_mapping)
    return dataclasses.replace(config, scenario=scenario, strategy=strategy)


def _changed(config, changes: dict[str, Any], where: str, build):
    if not changes:
        return config
    prefix = "strategy." if where == "strategy" else ""
    flat = flatten(config)
    for key in changes:
        if key not in flat:
            near = difflib.get_close_matches(key, list(flat), n=3)
            hint = f" (did you mean {' or '.join(prefix + k for k in near)}?)" if near else ""
            raise ValueError(f"unknown {where} parameter {prefix + key!r}{hint}")
    return build(unflatten({**flat, **changes}))


def describe(variant: Variant) -> str:
    """A variant in one line: ``key=value, ...`` (or "defaults")."""
    return ", ".join(f"{k}={v}" for k, v in variant.items()) or "defaults"
