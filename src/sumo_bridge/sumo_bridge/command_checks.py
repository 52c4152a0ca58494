"""The bridge's checks of one CAV's command, without SUMO: whether it may be applied at this step, and the speed
it is applied as (clamped to the vehicle's acceleration range, held within its speed range for one step).
:class:`~sumo_bridge.scenario_run.ScenarioRun` applies what these say; the checks are pure so that each rejection
and each bound is tested on its own (``test/test_command_checks.py``)."""

from __future__ import annotations

import math

from rampgame_wire.records import Command

from sumo_bridge.demand import VehicleParameters


def rejection(command: Command, step: int, is_cav: bool, in_network: bool, holder: str | None) -> str | None:
    """Why ``command`` cannot be applied at ``step``, or None when it can: a stale step id, a vehicle that is no
    CAV of the scenario or not in the network, a non-finite acceleration, a CAV leased to another host."""
    if command.step != step:
        return f"stale step id {command.step} (current step {step})"
    if not is_cav:
        return f"{command.vehicle_id!r} is not a CAV of this scenario"
    if not in_network:
        return f"CAV {command.vehicle_id!r} is not in the network"
    if not math.isfinite(command.acceleration):
        return f"non-finite acceleration {command.acceleration}"
    if holder is not None and holder != command.host:
        return f"CAV {command.vehicle_id!r} is driven by host {holder!r}, not {command.host!r}"
    return None


def clamped(acceleration: float, vehicles: VehicleParameters) -> float:
    """The acceleration within the vehicle's range, -decel .. accel."""
    return min(vehicles.accel, max(-vehicles.decel, acceleration))


def held_speed(speed: float, acceleration: float, vehicles: VehicleParameters, step_length: float) -> float:
    """The speed to hold at the end of the next step: the clamped acceleration for one step from ``speed``, within
    0 .. max_speed (SUMO's speed mode 0 caps neither)."""
    return min(vehicles.max_speed, max(0.0, speed + clamped(acceleration, vehicles) * step_length))
