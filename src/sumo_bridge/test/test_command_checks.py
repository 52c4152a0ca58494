"""The bridge's checks of a command by hand: each reason to reject one, and the bounds of what is applied."""

from __future__ import annotations

import math

import pytest

from rampgame_wire.records import Command
from sumo_bridge.command_checks import clamped, held_speed, rejection
from sumo_bridge.demand import VehicleParameters

VEHICLES = VehicleParameters()  # accel 3, decel 5, max speed 20 (Table 3)


def _command(step: int = 7, acceleration: float = 1.0, host: str = "fleet") -> Command:
    return Command(step, "ramp.3", acceleration, None, host=host)


def test_a_valid_command_passes():
    assert rejection(_command(), 7, is_cav=True, in_network=True, holder=None) is None
    assert rejection(_command(), 7, is_cav=True, in_network=True, holder="fleet") is None  # its own lease


@pytest.mark.parametrize("command,step,is_cav,in_network,holder,reason", [
    (_command(step=6), 7, True, True, None, "stale step id 6 (current step 7)"),
    (_command(step=8), 7, True, True, None, "stale step id 8 (current step 7)"),
    (_command(), 7, False, True, None, "'ramp.3' is not a CAV of this scenario"),
    (_command(), 7, True, False, None, "CAV 'ramp.3' is not in the network"),
    (_command(acceleration=math.nan), 7, True, True, None, "non-finite acceleration nan"),
    (_command(acceleration=math.inf), 7, True, True, None, "non-finite acceleration inf"),
    (_command(acceleration=-math.inf), 7, True, True, None, "non-finite acceleration -inf"),
    (_command(host="fleet_b"), 7, True, True, "fleet_a", "CAV 'ramp.3' is driven by host 'fleet_a', not 'fleet_b'"),
])
def test_each_reason_to_reject_a_command(command, step, is_cav, in_network, holder, reason):
    assert rejection(command, step, is_cav, in_network, holder) == reason


def test_the_first_failed_check_is_the_reason():
    # a stale command for a vehicle that is not a CAV: the step is checked first
    assert rejection(_command(step=1, acceleration=math.nan), 7, False, False, "x").startswith("stale step id")
    assert rejection(_command(acceleration=math.nan), 7, False, False, None).endswith("is not a CAV of this scenario")
    assert rejection(_command(acceleration=math.nan), 7, True, False, None).endswith("is not in the network")
    assert rejection(_command(acceleration=math.nan, host="b"), 7, True, True, "a").startswith("non-finite")


def test_accelerations_are_clamped_to_the_vehicles_range():
    assert clamped(2.5, VEHICLES) == 2.5
    assert clamped(3.0, VEHICLES) == 3.0 and clamped(3.5, VEHICLES) == 3.0
    assert clamped(-5.0, VEHICLES) == -5.0 and clamped(-9.0, VEHICLES) == -5.0


def test_the_held_speed_is_one_step_of_the_clamped_acceleration_within_the_speed_range():
    dt = 0.02
    assert held_speed(10.0, 2.0, VEHICLES, dt) == 10.0 + 2.0 * dt
    assert held_speed(10.0, 7.0, VEHICLES, dt) == 10.0 + 3.0 * dt      # clamped to accel first
    assert held_speed(10.0, -8.0, VEHICLES, dt) == 10.0 - 5.0 * dt     # and to -decel
    assert held_speed(19.99, 3.0, VEHICLES, dt) == 20.0                # never above max_speed
    assert held_speed(0.05, -5.0, VEHICLES, dt) == 0.0                 # never below a standstill
    assert held_speed(20.0, 0.0, VEHICLES, dt) == 20.0
    assert held_speed(10.0, 1.0, VEHICLES, 0.5) == 10.5                # the step's length, not 0.02
