"""A host's inputs of one step as plain rows: the CAVs' own states, their radar returns and the V2V delivered to
each, as the fleet node reads them off the wire and direct mode off the bridge's step; and the per-CAV records
(``EgoState``, ``Detection``) an outside strategy's ``Observation`` is made of."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from rampgame_cav.strategy.model import Detection, EgoState, V2VMessage
from rampgame_wire.enums import Origin


@dataclass(slots=True)
class CavRows:
    """The own states of the CAVs to decide, one entry per CAV (parallel arrays)."""

    vehicle_id: Sequence[str]
    origin: np.ndarray        # Origin values
    lane: np.ndarray          # logical lane
    s: np.ndarray             # m, front bumper in the merge frame
    speed: np.ndarray         # m/s
    acceleration: np.ndarray  # m/s^2
    length: np.ndarray        # m


@dataclass(slots=True)
class RadarRows:
    """Their radar returns: CAV i owns detections ``first[i] .. first[i] + count[i]`` of the flat arrays."""

    first: np.ndarray
    count: np.ndarray
    track_id: Sequence[str]
    lane: np.ndarray
    distance: np.ndarray      # m, noisy
    range_rate: np.ndarray    # m/s, noisy
    length: np.ndarray        # m


Inbox = Mapping[str, tuple[V2VMessage, ...]]


def ego_of(cavs: CavRows, i: int) -> EgoState:
    """CAV i's EgoState."""
    return EgoState(cavs.vehicle_id[i], Origin(int(cavs.origin[i])), int(cavs.lane[i]), float(cavs.s[i]),
                    float(cavs.speed[i]), float(cavs.acceleration[i]), float(cavs.length[i]))


def detections_of(radar: RadarRows, i: int) -> tuple[Detection, ...]:
    """CAV i's radar returns as Detections."""
    start = int(radar.first[i])
    return tuple([Detection(radar.track_id[j], int(radar.lane[j]), float(radar.distance[j]),
                            float(radar.range_rate[j]), float(radar.length[j]))
                  for j in range(start, start + int(radar.count[i]))])
