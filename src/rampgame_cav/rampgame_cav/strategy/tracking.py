"""Track memory: keep briefly missed radar targets, predicted at constant relative speed.

A radar misses a target now and then (detection probability below 1); deciding a lane change
on one frame with a missing neighbour is how a CAV changes lanes into a car. Each track not
returned this step but seen within ``track_coast_steps`` is re-inserted with its distance
extrapolated by its last range rate. Part of the ego's own perception: uses only its radar.
"""

from __future__ import annotations

from rampgame_cav.strategy.model import Detection


class TrackMemory:
    """The ego's recent radar tracks."""

    def __init__(self, coast_steps: int, step_length: float) -> None:
        self._coast = coast_steps
        self._dt = step_length
        self._last: dict[str, tuple[int, Detection]] = {}

    def update(self, step: int, detections: tuple[Detection, ...]) -> tuple[Detection, ...]:
        """This step's detections plus the coasted ones (in a fixed order: returned, then by id)."""
        for d in detections:
            self._last[d.track_id] = (step, d)
        if self._coast == 0:
            return detections
        seen = {d.track_id for d in detections}
        coasted = []
        for track_id in sorted(self._last):
            last_step, d = self._last[track_id]
            age = step - last_step
            if track_id in seen:
                continue
            if age > self._coast:
                del self._last[track_id]
                continue
            coasted.append(Detection(track_id, d.lane, d.distance + d.range_rate * age * self._dt, d.range_rate,
                                     d.length))
        return detections + tuple(coasted) if coasted else detections
