"""Parameter overrides of a sweep (--set, variant files): parsed, combined, applied and checked."""

from __future__ import annotations

from pathlib import Path

import pytest

from rampgame_experiments.overrides import apply, canonical_key, describe, grid_of, load_variants, parse_set
from rampgame_run.run_config import RunConfig


def test_values_are_yaml_scalars_or_a_yaml_list():
    assert parse_set("demand.ramp_share=0.35,0.45") == ("demand.ramp_share", [0.35, 0.45])
    assert parse_set("scenario.bridge.humans_yield_to_cavs=false") == ("bridge.humans_yield_to_cavs", [False])
    assert parse_set("demand.drivers.sigma=[[0.4, 0.8], [0.5, 0.9]]") == \
        ("demand.drivers.sigma", [[0.4, 0.8], [0.5, 0.9]])
    assert parse_set("strategy.d2e_mode=current") == ("strategy.d2e_mode", ["current"])
    for bad in ("demand.ramp_share", "=1", "v2v.loss=", "radar.range_noise_std=[1, 2"):
        with pytest.raises(ValueError):
            parse_set(bad)
    assert canonical_key(" scenario.v2v.loss ") == "v2v.loss"


def test_the_grid_of_several_keys_is_every_combination():
    grid = grid_of([("v2v.loss", [0.0, 0.2]), ("strategy.min_gap", [4.0, 5.0, 6.0])])
    assert len(grid) == 6 and grid[0] == {"v2v.loss": 0.0, "strategy.min_gap": 4.0}
    assert grid[-1] == {"v2v.loss": 0.2, "strategy.min_gap": 6.0}
    assert grid_of([]) == [{}]
    with pytest.raises(ValueError, match="twice"):
        grid_of([("v2v.loss", [0.1]), ("v2v.loss", [0.2])])


def test_a_variant_changes_exactly_its_keys_and_is_checked_by_the_configs_own_types(tmp_path):
    base = RunConfig.cell(3400.0, 0.3, 1, tmp_path)
    varied = apply(base, {"demand.ramp_share": 0.35, "demand.drivers.lc_cooperative": [0.4, 0.9],
                          "strategy.comfortable_decel": 2, "radar.range_noise_std": 0.6})
    assert varied.scenario.demand.ramp_share == 0.35
    assert varied.scenario.demand.drivers.lc_cooperative == (0.4, 0.9)
    assert varied.strategy.comfortable_decel == 2.0 and isinstance(varied.strategy.comfortable_decel, float)
    assert varied.scenario.radar.range_noise_std == 0.6
    assert varied.scenario.demand.flow_veh_per_h == 3400.0 and varied.strategy.min_gap == base.strategy.min_gap
    assert varied.scenario.v2v == base.scenario.v2v and apply(base, {}) == base
    for variant, message in (({"demand.drivers.lc_cooperative": [0.9, 0.4]}, "low <= high"),
                             ({"strategy.zone_end_liveness": 1}, "true or false"),
                             ({"network.geometry.mainline_lanes": 2.5}, "must be an integer"),
                             ({"demand.penetration": 0.5}, "use --penetrations"),
                             ({"strategy.comfortable": 2.0}, "did you mean strategy.comfortable_decel")):
        with pytest.raises(ValueError, match=message):
            apply(base, variant)


def test_a_variants_file(tmp_path):
    path = tmp_path / "variants.yaml"
    path.write_text("variants:\n  - {scenario.v2v.loss: 0.2}\n  - {strategy.min_gap: 4.0, v2v.delay_steps: 3}\n")
    assert load_variants(path) == [{"v2v.loss": 0.2}, {"strategy.min_gap": 4.0, "v2v.delay_steps": 3}]
    assert describe({"v2v.loss": 0.2, "strategy.min_gap": 4.0}) == "v2v.loss=0.2, strategy.min_gap=4.0"
    assert describe({}) == "defaults"
    for text in ("variants: []\n", "- a\n", "variants: [1, 2]\n", "variants: [\n"):
        path.write_text(text)
        with pytest.raises(ValueError):
            load_variants(path)
    with pytest.raises(ValueError, match="cannot read"):
        load_variants(tmp_path / "none.yaml")


def test_the_shipped_entry_variants_change_only_where_the_queue_stands(tmp_path):
    path = Path(__file__).resolve().parents[1] / "config" / "entry_variants.yaml"
    default, adaptive, long_entry = (apply(RunConfig.cell(3400.0, 0.3, 1, tmp_path), v) for v in load_variants(path))
    assert not default.scenario.demand.adaptive_depart_speed and adaptive.scenario.demand.adaptive_depart_speed
    assert adaptive.scenario.network == default.scenario.network
    geometry, paper = long_entry.scenario.network.geometry, default.scenario.network.geometry
    assert geometry.ramp_length - paper.ramp_length == geometry.mainline_upstream_length - \
        paper.mainline_upstream_length == 1500.0
    assert long_entry.scenario.demand == default.scenario.demand and long_entry.strategy == default.strategy
