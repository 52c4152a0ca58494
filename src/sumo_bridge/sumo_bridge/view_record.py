"""What the live view of a run needs, kept at 10 Hz of simulated time (``view.npz``, ``rampgame view``).

Each kept step: every vehicle's position in the merge frame (s, logical lane) and on the map (x, y of its front
bumper, heading), its speed, each CAV's role from the command applied at that step (a CAV without one is
driven by SUMO: ``rampgame_wire.enums.ROLE_FALLBACK``), and the games its command says it played (ego,
competitor, type). Per vehicle: its id, class (:data:`CLASS_LEGACY`, :data:`CLASS_CAV`, :data:`CLASS_HUMAN`)
and length. The road (:func:`sumo_bridge.frame.road_of`) is stored with them, so a page can be made from the
file alone. Direct mode and the bridge node feed :class:`ViewRecorder` the same StepData and applied commands,
so their files are equal; ``rampgame view BAG`` builds the same record from a bag's messages. Plain numpy (no
SUMO, no ROS).
"""

from __future__ import annotations

import json
import math
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from rampgame_wire.enums import ROLE_FALLBACK
from rampgame_wire.records import Command

VIEW_FILE = "view.npz"
VIEW_RATE_HZ = 10.0
CLASS_LEGACY, CLASS_CAV, CLASS_HUMAN = 0, 1, 2
ROW_COLUMNS = ("row_frame", "row_vehicle", "row_s", "row_lane", "row_x", "row_y", "row_heading", "row_speed",
               "row_role")
GAME_COLUMNS = ("game_frame", "game_ego", "game_competitor", "game_type")
FRAME_COLUMNS = ("frame_step", "frame_time")
VEHICLE_COLUMNS = ("vehicle_id", "vehicle_class", "vehicle_length")
# what a view needs no finer: positions in cm, headings in mrad, speeds in cm/s; the file keeps round(value * scale)
QUANTUM = {"row_s": 100, "row_x": 100, "row_y": 100, "row_heading": 1000, "row_speed": 100}


def view_every(step_length: float) -> int:
    """Steps between two kept steps (10 Hz of simulated time; every step if a step is longer than 0.1 s)."""
    return max(1, round(1.0 / (VIEW_RATE_HZ * step_length)))


class ViewRecorder:
    """Keeps every :func:`view_every`-th step of a run for the live view."""

    def __init__(self, step_length: float, road: dict, human_vehicle: str = "") -> None:
        self.every = view_every(step_length)
        self.step_length = step_length
        self.road = road
        self.human_vehicle = human_vehicle
        self._index: dict[str, int] = {}
        self._class: list[int] = []
        self._length: list[float] = []
        self._frames: list[tuple[int, float]] = []
        self._rows: dict[str, list[np.ndarray]] = {name: [] for name in ROW_COLUMNS}
        self._games: list[tuple[int, int, int, int]] = []

    def _vehicle(self, vehicle_id: str, vehicle_class: int, length: float) -> int:
        index = self._index.get(vehicle_id)
        if index is None:
            index = self._index[vehicle_id] = len(self._class)
            self._class.append(vehicle_class)
            self._length.append(length)
        return index

    def observe(self, data, applied: Sequence[Command]) -> None:
        """Keep step ``data.step`` (a StepData, or the same columns from a bag) if it is a kept step, with the
        commands applied at it."""
        if data.step % self.every:
            return
        frame = len(self._frames)
        self._frames.append((data.step, data.time))
        n = len(data.ids)
        classes = np.where(data.is_cav, CLASS_CAV, CLASS_LEGACY)
        vehicles = np.array([self._vehicle(v, CLASS_HUMAN if v == self.human_vehicle else int(c), float(length))
                             for v, c, length in zip(data.ids, classes, data.length)], dtype=np.int32)
        commanded = {c.vehicle_id: c for c in applied}
        role = np.zeros(n, dtype=np.uint8)
        for i in np.flatnonzero(data.is_cav):
            command = commanded.get(data.ids[i])
            role[i] = ROLE_FALLBACK if command is None else command.role
        columns = (np.full(n, frame, dtype=np.int32), vehicles, data.s, data.lane, data.x, data.y, data.heading,
                   data.speed, role)
        for name, values in zip(ROW_COLUMNS, columns):
            self._rows[name].append(np.asarray(values))
        for command in applied:
            for competitor, game_type in command.games:
                self._games.append((frame, self._index[command.vehicle_id], self._vehicle(competitor, CLASS_LEGACY,
                                                                                          math.nan), game_type))

    def arrays(self) -> dict[str, np.ndarray]:
        """The record as named columns (:data:`ROW_COLUMNS`, :data:`GAME_COLUMNS`, ...)."""
        dtypes = {"row_frame": np.int32, "row_vehicle": np.int32, "row_s": np.float64, "row_lane": np.int8,
                  "row_x": np.float64, "row_y": np.float64, "row_heading": np.float64, "row_speed": np.float64,
                  "row_role": np.uint8}
        out = {name: np.concatenate(self._rows[name]).astype(dtypes[name]) if self._rows[name]
               else np.zeros(0, dtypes[name]) for name in ROW_COLUMNS}
        games = np.array(self._games, dtype=np.int64).reshape(-1, 4)
        for k, (name, dtype) in enumerate(zip(GAME_COLUMNS, (np.int32, np.int32, np.int32, np.uint8))):
            out[name] = games[:, k].astype(dtype)
        frames = np.array(self._frames, dtype=np.float64).reshape(-1, 2)
        out["frame_step"] = frames[:, 0].astype(np.int64)
        out["frame_time"] = frames[:, 1]
        out["vehicle_id"] = np.array(list(self._index), dtype=np.str_)
        out["vehicle_class"] = np.array(self._class, dtype=np.uint8)
        out["vehicle_length"] = np.array(self._length, dtype=np.float64)
        out["step_length"] = np.float64(self.step_length)
        out["road"] = np.array(json.dumps(self.road))
        return out

    def write(self, path: Path) -> None:
        """Write the record to ``path`` (a compressed ``.npz``, the :data:`QUANTUM` columns as integers), whole
        or not at all."""
        view, tmp = self.arrays(), path.with_name(path.name + ".tmp.npz")
        np.savez_compressed(tmp, **{**view, **_integers(view)})
        tmp.replace(path)


def _integers(view: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    return {name: np.round(view[name] * scale).astype(np.int32) for name, scale in QUANTUM.items()}


def as_stored(view: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """A record's columns as :func:`read_view` returns them once written (the :data:`QUANTUM` columns rounded)."""
    return {**view, **{name: kept / QUANTUM[name] for name, kept in _integers(view).items()}}


def read_view(path: Path) -> dict[str, np.ndarray]:
    """A ``view.npz``'s columns; ValueError naming what is missing if it is not a whole view record."""
    if not path.is_file():
        raise ValueError(f"{path} does not exist: the run kept no view record (made by rampgame runs since the "
                         f"live view; run it again)")
    with np.load(path, allow_pickle=False) as npz:
        missing = [name for name in (*ROW_COLUMNS, *GAME_COLUMNS, *FRAME_COLUMNS, *VEHICLE_COLUMNS, "road",
                                     "step_length") if name not in npz.files]
        if missing:
            raise ValueError(f"{path} is not a view record: it has no {', '.join(missing)}")
        return {name: npz[name] / QUANTUM[name] if name in QUANTUM else npz[name] for name in npz.files}
