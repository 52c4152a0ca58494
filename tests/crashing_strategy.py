"""A user strategy that crashes at its first decision: a scenario that passes validation and fails at run time."""

from __future__ import annotations


class CrashingStrategy:
    """Raises in decide(), as a buggy user strategy would."""

    def __init__(self, config) -> None:
        self.config = config

    def decide(self, observation):
        raise RuntimeError("deliberate crash of a user strategy")
