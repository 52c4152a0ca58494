"""One scenario's every parameter, typed and validated, loadable from YAML.

Sections (each a frozen dataclass that validates itself and names the offending field):
``network`` (generated geometry, or an existing net file with its routes), ``demand``,
``vehicles``, ``radar``, ``v2v`` and ``bridge``. Unknown keys are errors, so a typo never
silently falls back to a default.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from rampgame_wire.config import build, load_section

from sumo_bridge.demand import DemandSpec, VehicleParameters
from sumo_bridge.frame import Routes
from sumo_bridge.network import (MAINLINE_IN_EDGE, MAINLINE_OUT_EDGE, MERGE_EDGE, RAMP_EDGE, NetworkGeometry)
from sumo_bridge.radar import RadarConfig


UNIT_RANGES = {"demand.penetration", "demand.ramp_share", "v2v.loss", "radar.detection_probability"}  # in [0, 1]


@dataclass(frozen=True)
class NetworkSource:
    """The generated network (``net_file`` empty) or an existing ``.net.xml`` with its routes."""

    geometry: NetworkGeometry = field(default_factory=NetworkGeometry)
    net_file: str = ""
    ramp_edges: tuple[str, ...] = (RAMP_EDGE, MERGE_EDGE, MAINLINE_OUT_EDGE)
    mainline_edges: tuple[str, ...] = (MAINLINE_IN_EDGE, MERGE_EDGE, MAINLINE_OUT_EDGE)
    merge_edge: str = MERGE_EDGE

    def __post_init__(self) -> None:
        self.routes()  # validates the edge lists

    def routes(self) -> Routes:
        """The two routes through the section."""
        return Routes(tuple(self.ramp_edges), tuple(self.mainline_edges), self.merge_edge)


@dataclass(frozen=True)
class V2VChannelConfig:
    """The V2V channel: range (m), delay (steps, >= 1) and packet-loss probability."""

    range: float = 300.0
    delay_steps: int = 1
    loss: float = 0.0

    def __post_init__(self) -> None:
        if not math.isfinite(self.range) or self.range <= 0:
            raise ValueError(f"v2v.range must be > 0 m, got {self.range}")
        if self.delay_steps < 1:
            raise ValueError(f"v2v.delay_steps must be >= 1 (a message sent at step k is read at k+1 at the "
                             f"earliest), got {self.delay_steps}")
        if not 0.0 <= self.loss < 1.0:
            raise ValueError(f"v2v.loss must lie in [0, 1), got {self.loss}")


@dataclass(frozen=True)
class BridgeConfig:
    """How the bridge runs SUMO and waits for the agents."""

    step_length: float = 0.02          # s
    command_timeout: float = 10.0      # s of wall time before a missing CAV falls back to SUMO
    realtime: bool = False             # pace the simulation to the wall clock
    gui: bool = False                  # run sumo-gui through TraCI instead of libsumo
    end_time: float = 0.0              # s; 0: run until the demand is served and the network empty
    max_time: float = 7200.0           # s; hard stop even if vehicles remain (reported)
    human_vehicle: str = ""            # a vehicle of the demand that a person drives (/driver_input), or ""
    humans_yield_to_cavs: bool = True  # SUMO's drivers see a CAV's signalled merge as a human's (the paper)

    def __post_init__(self) -> None:
        if not 0.001 <= self.step_length <= 1.0:
            raise ValueError(f"bridge.step_length must lie in [0.001, 1] s, got {self.step_length}")
        if not math.isfinite(self.command_timeout) or self.command_timeout <= 0:
            raise ValueError(f"bridge.command_timeout must be > 0 s, got {self.command_timeout}")
        if self.end_time < 0 or not math.isfinite(self.end_time):
            raise ValueError(f"bridge.end_time must be >= 0 s, got {self.end_time}")
        if self.max_time <= 0 or not math.isfinite(self.max_time):
            raise ValueError(f"bridge.max_time must be > 0 s, got {self.max_time}")


@dataclass(frozen=True)
class ScenarioConfig:
    """Everything that defines one run, apart from the CAV strategy's own parameters."""

    network: NetworkSource = field(default_factory=NetworkSource)
    demand: DemandSpec = field(default_factory=DemandSpec)
    vehicles: VehicleParameters = field(default_factory=VehicleParameters)
    radar: RadarConfig = field(default_factory=RadarConfig)
    v2v: V2VChannelConfig = field(default_factory=V2VChannelConfig)
    bridge: BridgeConfig = field(default_factory=BridgeConfig)

    def __post_init__(self) -> None:
        bridge = self.bridge
        if self.demand.duration > bridge.max_time:
            raise ValueError(f"demand.duration ({self.demand.duration:g} s) is beyond bridge.max_time "
                             f"({bridge.max_time:g} s, the run's hard stop): its demand could never be served")
        if bridge.end_time > bridge.max_time:
            raise ValueError(f"bridge.end_time ({bridge.end_time:g} s) is beyond bridge.max_time "
                             f"({bridge.max_time:g} s, the run's hard stop): the run would stop before it")

    @classmethod
    def from_mapping(cls, data: dict[str, Any]) -> "ScenarioConfig":
        """Build from nested mappings; unknown keys and bad values raise ``ValueError``."""
        return build(cls, data, "scenario")

    @classmethod
    def from_yaml(cls, path: Path | str) -> "ScenarioConfig":
        """Load a scenario YAML file (plain mapping, or ``/**: ros__parameters: scenario:``)."""
        return cls.from_mapping(load_section(path, "scenario"))

    def replace(self, section: str, **changes: Any) -> "ScenarioConfig":
        """A copy with some fields of one section changed (validated again)."""
        return dataclasses.replace(self, **{section: dataclasses.replace(getattr(self, section), **changes)})

    def as_dict(self) -> dict[str, Any]:
        """Nested plain values (for results records)."""
        return dataclasses.asdict(self)
