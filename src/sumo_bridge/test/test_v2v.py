"""The V2V channel at its edges: range, delay, loss, who has a radio, counters and delivery order."""

from __future__ import annotations

import itertools

import pytest

from rampgame_wire.records import Delivery
from sumo_bridge.scenario import V2VChannelConfig
from sumo_bridge.v2v import V2VChannel, loss_draw

CAVS = {"a", "b", "c"}


def _channel(**config) -> V2VChannel:
    return V2VChannel(V2VChannelConfig(**config), seed=7)


def test_a_message_within_range_arrives_after_exactly_the_delay():
    channel = _channel(delay_steps=3)
    channel.submit(10, [("a", "b", 1)], {"a": (0.0, 0.0), "b": (10.0, 0.0)}, CAVS)
    assert [channel.due(step, CAVS) for step in (11, 12)] == [[], []]
    assert channel.due(13, CAVS) == [Delivery("b", "a", 1, 10)]
    assert channel.due(13, CAVS) == [] and channel.due(14, CAVS) == []  # delivered once
    assert (channel.sent, channel.lost, channel.out_of_range) == (1, 0, 0)


def test_the_range_is_the_map_distance_and_its_bound_is_inside():
    # 180 m and 240 m apart in x and y: 300 m exactly (3-4-5), the default range: delivered; a centimetre more: not
    channel = _channel()
    a = (100.0, 50.0)
    channel.submit(0, [("a", "b", 1)], {"a": a, "b": (280.0, 290.0)}, CAVS)
    channel.submit(0, [("a", "c", 1)], {"a": a, "c": (280.0, 290.01)}, CAVS)
    assert channel.due(1, CAVS) == [Delivery("b", "a", 1, 0)]
    assert (channel.sent, channel.lost, channel.out_of_range) == (2, 0, 1)
    # the messages after one out of range are still taken; each one out of range is counted
    channel.submit(1, [("a", "c", 1), ("b", "c", 2), ("a", "b", 2)], {"a": a, "b": (280.0, 290.0),
                                                                      "c": (-300.0, 50.0)}, CAVS)
    assert channel.due(2, CAVS) == [Delivery("b", "a", 2, 1)] and channel.out_of_range == 3
    short = _channel(range=100.0)
    short.submit(0, [("a", "b", 1)], {"a": (0.0, 0.0), "b": (0.0, 100.5)}, CAVS)
    assert short.due(1, CAVS) == [] and short.out_of_range == 1


def test_no_radio_no_message_and_nothing_counted():
    channel = _channel()
    # to a legacy vehicle, and from a sender no longer in the network (no position): neither sent nor lost; the
    # message after them still goes
    channel.submit(0, [("a", "legacy", 1), ("gone", "b", 1), ("a", "b", 1)],
                   {"a": (0.0, 0.0), "legacy": (1.0, 0.0), "b": (2.0, 0.0)}, CAVS)
    assert channel.due(1, CAVS | {"legacy"}) == [Delivery("b", "a", 1, 0)]
    assert (channel.sent, channel.lost, channel.out_of_range) == (1, 0, 0)


def test_a_recipient_that_left_before_the_delivery_gets_nothing():
    channel = _channel(delay_steps=2)
    channel.submit(0, [("a", "b", 1), ("a", "c", 1)], {"a": (0.0, 0.0), "b": (1.0, 0.0), "c": (2.0, 0.0)}, CAVS)
    assert channel.due(2, {"a", "c"}) == [Delivery("c", "a", 1, 0)]


def test_deliveries_come_sorted_by_recipient_sender_kind_and_step():
    channel = _channel(delay_steps=2)
    positions = {v: (float(i), 0.0) for i, v in enumerate("abc")}
    channel.submit(0, [("c", "b", 2), ("a", "c", 1), ("c", "b", 1), ("a", "b", 1)], positions, CAVS)
    channel.submit(1, [("b", "a", 1)], positions, CAVS)
    assert channel.due(2, CAVS) == [Delivery("b", "a", 1, 0), Delivery("b", "c", 1, 0), Delivery("b", "c", 2, 0),
                                    Delivery("c", "a", 1, 0)]
    assert channel.due(3, CAVS) == [Delivery("a", "b", 1, 1)]


def test_a_message_is_lost_exactly_when_its_draw_is_below_the_loss_rate():
    draw = loss_draw(7, "a", "b", 1, 5)
    assert 0.0 <= draw < 1.0
    assert draw == loss_draw(7, "a", "b", 1, 5) != loss_draw(8, "a", "b", 1, 5)  # fixed by identity and seed
    for loss, delivered in ((max(draw - 1e-9, 0.0), True), (min(draw + 1e-9, 0.999), False)):
        channel = _channel(loss=loss)
        channel.submit(5, [("a", "b", 1)], {"a": (0.0, 0.0), "b": (1.0, 0.0)}, CAVS)
        assert (channel.due(6, CAVS) != []) == delivered and channel.lost == (not delivered)


def test_the_loss_rate_holds_over_many_messages_whatever_their_order():
    messages = [(f"s{i}", f"r{j}", 1) for i, j in itertools.product(range(100), range(50))]  # 5000 pairs
    positions = {v: (0.0, 0.0) for m in messages for v in m[:2]}
    cavs = set(positions)
    channel, backwards = _channel(loss=0.2), _channel(loss=0.2)
    for step in range(4):
        channel.submit(step, messages, positions, cavs)
        backwards.submit(step, messages[::-1], positions, cavs)
    # 20 000 draws at p = 0.2: sd sqrt(0.2 * 0.8 / 20000) = 0.0028; within 4 sd
    assert channel.sent == 20_000 and channel.lost / channel.sent == pytest.approx(0.2, abs=0.0115)
    assert [channel.due(s, cavs) for s in range(1, 5)] == [backwards.due(s, cavs) for s in range(1, 5)]
    assert channel.lost == backwards.lost and channel.out_of_range == 0
