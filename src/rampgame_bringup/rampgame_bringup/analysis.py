"""Metrics recomputed from a recorded bag alone (``rampgame analyze BAG``)."""

from __future__ import annotations

from pathlib import Path

from rampgame_bringup.bag import read_messages
from rampgame_wire.conversions import StatePairs
from rampgame_wire.protocol import TOPIC_CAV_STATES, TOPIC_LEGACY_STATES, TOPIC_SCENARIO
from sumo_bridge.metrics import MetricsCollector
from rampgame_moves import MovesModel


def metrics_from_bag(bag: Path) -> dict:
    """Per-class speed, MOVES fuel, stops, merges and TTC from /legacy_states + /cav_states of a bag."""
    bag = Path(bag)
    if not (bag / "metadata.yaml").is_file():
        raise ValueError(f"{bag} is not a readable rosbag2 folder (no metadata.yaml)")
    collector = None
    pairs = StatePairs()
    for topic, _, msg in read_messages(bag, [TOPIC_SCENARIO, TOPIC_LEGACY_STATES, TOPIC_CAV_STATES]):
        if topic == TOPIC_SCENARIO:
            collector = MetricsCollector(msg.step_length, msg.merge_zone_length)
            continue
        pair = pairs.add(topic, msg)
        if pair is not None and collector is not None:
            legacy, cavs = pair
            collector.observe(msg.step, [*legacy.id, *cavs.id], [*legacy.origin, *cavs.origin],
                              [*legacy.lane, *cavs.lane], [*legacy.s, *cavs.s], [*legacy.speed, *cavs.speed],
                              [False] * len(legacy.id) + [True] * len(cavs.id))
    if collector is None:
        raise ValueError(f"{bag} has no /scenario message: not a rampgame bag")
    return collector.result(MovesModel.load())
