"""The one module that talks to SUMO (libsumo, or TraCI to sumo-gui with the same API).

Everything SUMO reports is read once per step through subscriptions and turned into
plain records (:class:`StepRecord`); the rest of the project never imports libsumo.
"""

from __future__ import annotations

import importlib.metadata
from dataclasses import dataclass
from pathlib import Path

import sumo



@dataclass(frozen=True)
class SumoOptions:
    """How to start SUMO."""

    net_file: Path
    route_file: Path
    step_length: float = 0.02
    seed: int = 1
    gui: bool = False
    end_time: float | None = None
    tripinfo_file: Path | None = None
    collision_action: str = "warn"


@dataclass(frozen=True)
class StepCounts:
    """What SUMO's simulation domain reported for the last step."""

    time: float
    departed: tuple[str, ...]
    arrived: tuple[str, ...]
    colliding: tuple[str, ...]
    teleported: tuple[str, ...]
    emergency_stopping: tuple[str, ...]
    min_expected: int


def _api(gui: bool):
    if gui:
        import traci
        return traci
    import libsumo
    return libsumo


def sumo_version() -> str:
    """Version of the eclipse-sumo wheel in use (pinned in requirements.lock)."""
    return importlib.metadata.version("eclipse-sumo")


class SumoSimulation:
    """A running SUMO simulation, stepped explicitly by its owner."""

    def __init__(self, options: SumoOptions) -> None:
        self.options = options
        self._api = _api(options.gui)
        tc = self._api.constants
        binary = Path(sumo.SUMO_HOME) / "bin" / ("sumo-gui" if options.gui else "sumo")
        args = [
            str(binary),
            "--net-file", str(options.net_file),
            "--route-files", str(options.route_file),
            "--step-length", repr(options.step_length),
            "--seed", str(options.seed),
            "--collision.action", options.collision_action,
            "--collision.check-junctions", "true",
            "--no-step-log", "true",
            "--no-warnings", "true",
            "--duration-log.disable", "true",
        ]
        if options.end_time is not None:
            args += ["--end", repr(options.end_time)]
        if options.tripinfo_file is not None:
            args += ["--tripinfo-output", str(options.tripinfo_file), "--device.emissions.probability", "1"]
        if options.gui:
            args += ["--start", "--quit-on-end"]
        self._api.start(args)
        self._sim_vars = (
            tc.VAR_TIME, tc.VAR_DEPARTED_VEHICLES_IDS, tc.VAR_ARRIVED_VEHICLES_IDS,
            tc.VAR_COLLIDING_VEHICLES_IDS, tc.VAR_TELEPORT_STARTING_VEHICLES_IDS,
            tc.VAR_EMERGENCYSTOPPING_VEHICLES_IDS, tc.VAR_MIN_EXPECTED_VEHICLES,
        )
        self._api.simulation.subscribe(self._sim_vars)
        self._closed = False

    def step(self) -> StepCounts:
        """Advance SUMO by one step and return what happened in it."""
        self._api.simulationStep()
        r = self._api.simulation.getSubscriptionResults()
        v = self._sim_vars
        return StepCounts(
            time=float(r[v[0]]),
            departed=tuple(r[v[1]]),
            arrived=tuple(r[v[2]]),
            colliding=tuple(r[v[3]]),
            teleported=tuple(r[v[4]]),
            emergency_stopping=tuple(r[v[5]]),
            min_expected=int(r[v[6]]),
        )

    def close(self) -> None:
        """End the simulation (writes SUMO's output files); safe to call twice."""
        if not self._closed:
            self._closed = True
            self._api.close()

    def __enter__(self) -> "SumoSimulation":
        return self

    def __exit__(self, *exc) -> None:
        self.close()
