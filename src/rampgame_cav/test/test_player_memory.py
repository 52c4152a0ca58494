"""Module 3's memory at its edges: the legacy timeout, the newest message, the costs both sides shared, forgetting."""

from __future__ import annotations

import math

import pytest

from rampgame_cav.strategy import Origin, V2VKind, V2VMessage
from rampgame_cav.strategy.players import PlayerKind, PlayerRegistry

NAN = math.nan


def _message(sent_step: int, cost_lead: float = 0.4, cost_follow: float = 0.6, s: float = 10.0,
             sender: str = "cav", kind: V2VKind = V2VKind.INVITATION) -> V2VMessage:
    return V2VMessage(kind, sender, "ego", sent_step, s, 12.0, 0.5, 5.0, Origin.MAINLINE, 0, cost_lead, cost_follow)


def test_silence_for_the_timeout_after_the_first_invitation_is_legacy_one_step_less_is_not():
    registry = PlayerRegistry(timeout_steps=5, max_age_steps=10)
    assert registry.kind("x", 0) == PlayerKind.UNKNOWN  # never invited: no timeout runs
    for step in range(3, 8):  # invited at 3, 4, ..., 7: the first invitation starts the timeout, the others do not
        registry.record_sent("x", step, 0.0, 0.5, 0.5)
        assert registry.kind("x", step) == PlayerKind.UNKNOWN
    assert registry.kind("x", 7) == PlayerKind.UNKNOWN   # 7 - 3 = 4 < 5
    assert registry.kind("x", 8) == PlayerKind.LEGACY    # 8 - 3 = 5
    assert registry.kind("x", 30) == PlayerKind.LEGACY   # cached
    registry.receive(_message(31, sender="x"))           # a late message still proves a CAV (algorithm.md #11)
    assert registry.kind("x", 31) == PlayerKind.CAV


def test_any_message_before_the_timeout_makes_a_cav_for_good():
    registry = PlayerRegistry(timeout_steps=5, max_age_steps=10)
    registry.record_sent("cav", 0, 0.0, 0.5, 0.5)
    registry.receive(_message(2, NAN, NAN, kind=V2VKind.RESPONSE))  # a response carries no costs
    assert registry.kind("cav", 100) == PlayerKind.CAV


def test_the_latest_state_is_the_newest_sent_whatever_the_arrival_order():
    registry = PlayerRegistry(timeout_steps=5, max_age_steps=10)
    registry.receive(_message(7, s=17.0))
    registry.receive(_message(5, s=15.0))  # delayed: older than the one already held
    assert registry.latest["cav"].s == 17.0
    registry.receive(_message(8, s=18.0))
    assert registry.latest["cav"].s == 18.0
    registry.receive(_message(8, s=18.5))  # the same step again (a repeat): the last received
    assert registry.latest["cav"].s == 18.5


def test_the_shared_costs_are_those_of_the_newest_step_both_sides_sent_and_both_have():
    registry = PlayerRegistry(timeout_steps=5, max_age_steps=10)
    registry.record_sent("cav", 20, 3.0, 0.1, 0.2)
    registry.record_sent("cav", 21, 3.5, 0.3, 0.4)
    registry.record_sent("cav", 22, 4.0, 0.5, 0.6)
    registry.receive(_message(20, 0.7, 0.8, s=30.0))
    registry.receive(_message(22, NAN, NAN, s=32.0, kind=V2VKind.RESPONSE))  # no costs at 22
    registry.receive(_message(23, 0.9, 1.0, s=33.0))                          # the ego sent none at 23
    shared = registry.shared_costs("cav", 23)
    assert (shared.step, shared.ego_s, shared.ego_cost_lead, shared.ego_cost_follow) == (20, 3.0, 0.1, 0.2)
    assert (shared.competitor_s, shared.competitor_cost_lead, shared.competitor_cost_follow) == (30.0, 0.7, 0.8)
    assert registry.shared_costs("nobody", 23) is None


def test_the_ego_never_shares_a_cost_it_does_not_have():
    registry = PlayerRegistry(timeout_steps=5, max_age_steps=10)
    registry.record_sent("cav", 20, 3.0, NAN, 0.2)
    registry.receive(_message(20))
    assert registry.shared_costs("cav", 20) is None
    registry.record_sent("cav", 18, 2.0, 0.3, 0.2)  # an older step both sent in full is used instead
    registry.receive(_message(18))
    assert registry.shared_costs("cav", 20).step == 18


def test_a_silent_vehicle_is_legacy_whenever_it_is_first_asked_after_the_timeout():
    registry = PlayerRegistry(timeout_steps=5, max_age_steps=10)
    registry.record_sent("x", 3, 0.0, 0.5, 0.5)
    assert registry.kind("x", 12) == PlayerKind.LEGACY  # 9 steps of silence, never asked in between


def test_costs_as_old_as_the_age_limit_are_used_one_step_older_are_not():
    registry = PlayerRegistry(timeout_steps=5, max_age_steps=10)
    registry.record_sent("cav", 20, 3.0, 0.1, 0.2)
    registry.receive(_message(20))
    assert registry.shared_costs("cav", 30).step == 20  # 30 - 20 = 10
    assert registry.shared_costs("cav", 31) is None      # 11 > 10: Table 1 instead
    assert registry.shared_costs("cav", 19) is None      # nothing from the future


@pytest.mark.parametrize("kept_step, dropped", [(15, False), (10, False), (9, True)])
def test_forgetting_runs_every_age_limit_steps_and_drops_what_is_older_than_it(kept_step, dropped):
    registry = PlayerRegistry(timeout_steps=5, max_age_steps=10)
    registry.record_sent("cav", kept_step, 3.0, 0.1, 0.2)
    registry.receive(_message(kept_step))
    registry.forget_old(19)  # not a multiple of 10: nothing happens
    assert registry.shared_costs("cav", kept_step + 10) is not None
    registry.forget_old(20)  # drops steps < 20 - 10 = 10
    # looked up at step kept_step + 10 (within the age limit) it is there only if it was kept
    assert (registry.shared_costs("cav", kept_step + 10) is None) == dropped
    assert registry.latest["cav"].sent_step == kept_step  # the latest state is not a cost: never forgotten
