"""The outside strategy a user copies (examples/my_strategy.py), run as a user runs it: by import path through
``rampgame run --strategy``, judged by the platform's metrics like any other."""

from __future__ import annotations

import json
from pathlib import Path

from rampgame_bringup.cli import main

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def test_the_example_strategy_runs_by_import_path_and_merges_its_ramp_cavs(tmp_path, monkeypatch):
    monkeypatch.syspath_prepend(str(EXAMPLES))
    out = tmp_path / "run"
    code = main(["run", "--mode", "direct", "--strategy", "my_strategy:IdmMerger", "--demand", "1400",
                 "--penetration", "1.0", "--seed", "2", "--duration", "90", "--out", str(out)])
    assert code == 0
    metrics = json.loads((out / "metrics.json").read_text())
    assert metrics["strategy"] == "my_strategy:IdmMerger"
    assert metrics["ramp"]["vehicles"] > 5 and metrics["merge"]["merged"] == metrics["ramp"]["vehicles"]
    assert metrics["merge"]["within_zone"] == metrics["merge"]["merged"]  # every ramp CAV merged in the zone
    assert metrics["collisions"] == 0 and metrics["safety"]["min_ttc_s"] > 0.0
