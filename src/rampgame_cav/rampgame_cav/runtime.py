"""One CAV's agent, transport-free: what the fleet node and the direct runner both call.

An :class:`AgentRuntime` turns the vehicle's own inputs of one step (its state, its radar
slice, the V2V messages delivered to it) into a :class:`~rampgame_cav.strategy.Decision`
and the V2V messages it sends, stamped with its own state. Nothing here knows whether the
inputs came over DDS or from the simulator in-process, so the two modes compute the same
numbers from the same inputs.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from rampgame_cav.strategy import (Decision, Detection, EgoState, Geometry, MergingStrategy, Observation, Origin,
                                   V2VMessage)


@dataclass(slots=True)
class AgentStep:
    """What an agent produced at one step."""

    decision: Decision
    sent: list[V2VMessage]  # as they will be delivered (sender state of this step)


def detections_from_arrays(track_id: Sequence[str], lane: Sequence[int], distance: Sequence[float],
                           range_rate: Sequence[float], length: Sequence[float], first: int,
                           count: int) -> tuple[Detection, ...]:
    """The detections ``[first, first + count)`` of parallel radar arrays (RadarDetections layout)."""
    return tuple([Detection(track_id[i], int(lane[i]), float(distance[i]), float(range_rate[i]), float(length[i]))
                  for i in range(first, first + count)])


class AgentRuntime:
    """The decision loop of one CAV around a merging strategy."""

    def __init__(self, vehicle_id: str, strategy: MergingStrategy, geometry: Geometry) -> None:
        self.vehicle_id = vehicle_id
        self.strategy = strategy
        self.geometry = geometry

    def step(self, step: int, ego: EgoState, detections: tuple[Detection, ...],
             inbox: tuple[V2VMessage, ...]) -> AgentStep:
        """Decide step ``step`` and stamp the outgoing V2V with the ego's state."""
        decision = self.strategy.decide(Observation(step, ego, detections, inbox, self.geometry))
        sent = [V2VMessage(out.kind, ego.vehicle_id, out.recipient, step, ego.s, ego.speed, ego.acceleration,
                           ego.length, ego.origin, ego.lane, out.cost_lead, out.cost_follow)
                for out in decision.outgoing]
        return AgentStep(decision, sent)


def ego_state(vehicle_id: str, origin: int, lane: int, s: float, speed: float, acceleration: float,
              length: float) -> EgoState:
    """An EgoState from one row of VehicleStates arrays."""
    return EgoState(vehicle_id, Origin(origin), int(lane), float(s), float(speed), float(acceleration), float(length))
