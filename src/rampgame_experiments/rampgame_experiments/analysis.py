"""Metrics recomputed from a recorded bag alone (``rampgame analyze BAG``)."""

from __future__ import annotations

from pathlib import Path

from rampgame_observers.bag import read_messages
from rampgame_wire.conversions import StatePairs
from rampgame_wire.protocol import TOPIC_CAV_STATES, TOPIC_LEGACY_STATES, TOPIC_SCENARIO
from sumo_bridge.metrics import MetricsCollector
from rampgame_fuel import FuelModel


def metrics_from_bag(bag: Path) -> dict:
    """Per-class speed, MOVES fuel, stops, merges and TTC from /legacy_states + /cav_states of a bag."""
    bag = Path(bag)
    if not (bag / "metadata.yaml").is_file():
        raise ValueError(f"{bag} is not a readable rosbag2 folder (no metadata.yaml)")
    # the latched /scenario may have been recorded after the first steps' states (a bag is in arrival order)
    scenario = next((msg for _, _, msg in read_messages(bag, [TOPIC_SCENARIO])), None)
    if scenario is None:
        raise ValueError(f"{bag} has no /scenario message: not a rampgame bag")
    collector = MetricsCollector(scenario.step_length, scenario.merge_zone_length)
    pairs = StatePairs()
    for topic, _, msg in read_messages(bag, [TOPIC_LEGACY_STATES, TOPIC_CAV_STATES]):
        pair = pairs.add(topic, msg)
        if pair is not None:
            legacy, cavs = pair
            collector.observe(msg.step, [*legacy.id, *cavs.id], [*legacy.origin, *cavs.origin],
                              [*legacy.lane, *cavs.lane], [*legacy.s, *cavs.s], [*legacy.speed, *cavs.speed],
                              [*legacy.length, *cavs.length], [False] * len(legacy.id) + [True] * len(cavs.id))
    return collector.result(FuelModel.load())
