"""Plain records of the wire's entries, for code that must not hold messages (the bridge core, direct mode)."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(slots=True)
class Command:
    """One CAV's command for step ``step`` (one CavCommands.msg entry; a value: not frozen only because a
    frozen dataclass costs five times as much to build, and every CAV sends one every step)."""

    step: int
    vehicle_id: str
    acceleration: float         # m/s^2
    target_lane: int | None     # logical lane, or None
    role: int = 0               # Role, for the live view
    host: str = ""              # the agent host that sent it (CavCommands.host)
    signal_lane: int | None = None  # logical lane the CAV signals it wants (its blinker), or None
