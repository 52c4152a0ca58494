"""Hypothesis fuzzing of the two input handlers that take other processes' messages:
the bridge's command handler (CavCommands bytes -> ScenarioRun.advance) and the fleet's V2V handler
(GameInvitations/GameResponses bytes -> V2VMailbox), as they read them: the CDR bytes of any message a
writer may send, decoded by rampgame_wire.cdr, and bytes that are no such message. Whatever arrives,
nothing raises but the decoder's ValueError, every bad entry is rejected and counted, and what is applied
stays within -5...3 m/s^2."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from rampgame_msgs.msg import CavCommands, GameInvitations, GameResponses, RadarDetections, StepInfo, VehicleStates
from rclpy.serialization import serialize_message

from rampgame_cav.lockstep import V2VMailbox
from rampgame_cav.strategy import V2VKind
from rampgame_wire.conversions import commands_from, decode, v2v_messages
from rampgame_wire.records import Command
from sumo_bridge.scenario_run import ScenarioRun
from sumo_bridge.scenario import ScenarioConfig

FUZZ = settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
any_float = st.floats(allow_nan=True, allow_infinity=True, width=64)
vehicle_ids = st.sampled_from(["main.1", "ramp.1", "main.2", "nobody", "", "main.1 ", "ramp.99999"])


@FUZZ
@given(ids=st.lists(vehicle_ids, max_size=6), accelerations=st.lists(any_float, max_size=6),
       lanes=st.lists(st.integers(-128, 127), max_size=6), roles=st.lists(st.integers(0, 255), max_size=6),
       senders=st.lists(vehicle_ids, max_size=4), recipients=st.lists(vehicle_ids, max_size=4),
       kinds=st.lists(st.integers(0, 255), max_size=4), step=st.integers(0, 2 ** 64 - 1))
def test_any_command_batch_parses_to_its_complete_entries(ids, accelerations, lanes, roles, senders, recipients,
                                                          kinds, step):
    msg = CavCommands(step=step, host="/h", vehicle_id=ids, acceleration=accelerations, target_lane=lanes,
                      role=roles, v2v_sender=senders, v2v_recipient=recipients, v2v_kind=kinds)
    commands, declared = commands_from(decode(CavCommands, serialize_message(msg)))
    assert len(commands) == min(len(ids), len(accelerations), len(lanes), len(roles))
    assert len(declared) == min(len(senders), len(recipients), len(kinds))
    for i, c in enumerate(commands):
        assert (c.step, c.vehicle_id, c.host) == (step, ids[i], "/h")
        assert c.acceleration == accelerations[i] or (math.isnan(c.acceleration) and math.isnan(accelerations[i]))
        assert c.target_lane == (None if lanes[i] == CavCommands.NO_LANE_CHANGE else lanes[i])


@pytest.fixture(scope="module")
def core(tmp_path_factory):
    scenario = ScenarioConfig().replace("demand", flow_veh_per_h=3600.0, duration=600.0, penetration=0.7,
                                        seed=2)
    core = ScenarioRun(scenario, tmp_path_factory.mktemp("fuzz"))
    while len(core.current.active_cavs) < 3:
        core.advance([Command(core.current.step, v, 0.0, None) for v in core.current.active_cavs])
    yield core
    core.close()


entry = st.tuples(st.integers(0, 9),                                     # which vehicle (mapped below)
                  st.sampled_from([0, 0, 0, -1, 1, 10 ** 6]),             # step offset from the current step
                  st.one_of(st.floats(-20, 20), any_float),               # acceleration
                  st.sampled_from([None, None, -1, 0, 1, 2, 7, 127]))     # target lane


@FUZZ
@given(entries=st.lists(entry, max_size=12))
def test_any_commands_are_applied_within_limits_or_rejected_and_counted(core, entries):
    data = core.current
    legacy = [v for v, cav in zip(data.ids, data.is_cav) if not cav]
    pool = [*data.active_cavs, *legacy[:2], "nobody"]
    commands = [Command(data.step + offset, pool[which % len(pool)], a, lane)
                for which, offset, a, lane in entries]
    # the oracle, written out independently of ScenarioRun.check
    valid: dict[str, Command] = {}
    bad = 0
    for c in commands:
        if (c.step != data.step or c.vehicle_id not in data.active_cavs or not math.isfinite(c.acceleration)
                or c.vehicle_id in valid):
            bad += 1
        else:
            valid[c.vehicle_id] = c
    before = (core.counters.rejected_commands, core.counters.fallback_steps)
    speeds = dict(zip(data.ids, data.speed))
    outcome = core.advance(commands)
    assert core.counters.rejected_commands - before[0] == bad == len(outcome.rejected)
    assert core.counters.fallback_steps - before[1] == len(data.active_cavs) - len(valid)
    after = core.current
    dt = core.scenario.bridge.step_length
    for vehicle_id, speed in zip(after.ids, after.speed):
        if vehicle_id in valid:
            a = (speed - speeds[vehicle_id]) / dt
            assert -5.0 - 1e-6 <= a <= 3.0 + 1e-6
            wanted = min(3.0, max(-5.0, valid[vehicle_id].acceleration))
            expected = min(core.scenario.vehicles.max_speed, max(0.0, speeds[vehicle_id] + wanted * dt))
            assert speed == pytest.approx(expected, abs=1e-6)
    assert np.isfinite(after.speed).all() and np.isfinite(after.s).all()


v2v_floats = st.one_of(st.floats(-1e6, 1e6), any_float)


@FUZZ
@given(kind=st.sampled_from([V2VKind.INVITATION, V2VKind.RESPONSE]), step=st.integers(0, 2 ** 63),
       rows=st.lists(st.tuples(vehicle_ids, vehicle_ids, v2v_floats, v2v_floats, v2v_floats, v2v_floats,
                               st.integers(0, 255), st.integers(-128, 127), v2v_floats, v2v_floats), max_size=8),
       cut=st.lists(st.integers(0, 8), min_size=10, max_size=10))
def test_any_v2v_batch_is_stored_or_dropped_and_counted(kind, step, rows, cut):
    msg = (GameInvitations if kind == V2VKind.INVITATION else GameResponses)(step=step)
    columns = ("sender", "recipient", "s", "speed", "acceleration", "length", "origin", "lane", "cost_lead",
               "cost_follow")
    for j, name in enumerate(columns):  # each array cut to its own length: ragged batches too
        setattr(msg, name, [row[j] for row in rows][:cut[j]])
    lengths = [len(getattr(msg, name)) for name in columns]
    complete = rows[:min(lengths)]
    mailbox = V2VMailbox()
    messages, ragged = v2v_messages(decode(type(msg), serialize_message(msg)), kind)
    mailbox.malformed += ragged
    for key, message in messages:
        mailbox.put(key, message) if message is not None else mailbox.drop(key)

    def broken(row) -> bool:
        _, _, s, speed, acceleration, length, origin, _, lead, follow = row
        costs_ok = all(math.isnan(c) or (math.isfinite(c) and c >= 0) for c in (lead, follow))
        return not (all(math.isfinite(v) for v in (s, speed, acceleration, length)) and origin in (0, 1) and costs_ok)

    assert mailbox.malformed == max(lengths) - len(complete) + sum(broken(r) for r in complete)
    # every complete entry is delivered or lost: collecting it is never waited for
    inbox = mailbox.collect([(row[1], row[0], int(kind), step) for row in complete])
    assert inbox is not None
    delivered = [m for messages in inbox.values() for m in messages]
    for row in complete:  # each one delivered, or lost as malformed (itself or an entry of the same key)
        pair = (row[1], row[0])
        assert any((m.recipient, m.sender) == pair for m in delivered) or \
            any(broken(r) for r in complete if (r[1], r[0]) == pair)
    assert all(math.isfinite(m.s) and math.isfinite(m.speed) for m in delivered)


READ_RAW = (CavCommands, GameInvitations, GameResponses, StepInfo, VehicleStates, RadarDetections)


@FUZZ
@given(message_type=st.sampled_from(READ_RAW), data=st.binary(max_size=200), cut=st.integers(0, 400))
def test_bytes_that_are_no_message_raise_only_the_decoders_error(message_type, data, cut):
    """A raw subscription hands over whatever a writer sent: random bytes, and a real message cut short."""
    whole = serialize_message(message_type(step=3))
    for sample in (b"\x00\x01\x00\x00" + data, whole[:cut % len(whole)]):
        try:
            decode(message_type, sample)
        except ValueError:
            pass
