"""One run of the experiment as values (:class:`RunConfig`), checked before anything is written, and the
scenario of one cell of the grid (:func:`cell_scenario`)."""

from __future__ import annotations

import dataclasses
import os
from dataclasses import dataclass
from pathlib import Path

from rampgame_cav.strategy import StrategyConfig, strategy_factory
from sumo_bridge.demand import check_servable, departures, with_human_driver
from sumo_bridge.frame import build_frame
from sumo_bridge.scenario import ScenarioConfig

MODES = ("ros", "direct")
GRAPHS = ("processes", "composed")  # ros mode: one process per node (ros2 run), or all nodes in one process


@dataclass(frozen=True)
class RunConfig:
    """One run of the experiment as values: its scenario, its strategy and how to run them.

    Built once from the command line (files loaded, options applied) and passed as is from the
    CLI to the runner, the sweep (one per cell, :meth:`for_cell`) and ``drive``; the ROS graph
    gets it as its parameter file (:func:`~rampgame_run.ros_mode.ros_parameter_file`)."""

    scenario: ScenarioConfig
    out: Path
    strategy: StrategyConfig = dataclasses.field(default_factory=StrategyConfig)
    strategy_name: str = "game_theory"
    mode: str = "ros"
    graph: str = "processes"
    fleets: int = 1
    bag: Path | None = None
    domain_id: int | None = None
    markers: bool = False       # ros mode: publish /game_markers (and record them in the bag)
    dashboard: bool = False     # ros mode: the live dashboard line on the terminal

    @classmethod
    def cell(cls, demand: float, penetration: float, seed: int, out: Path, duration: float = 1800.0,
             scenario: ScenarioConfig | None = None, **options) -> "RunConfig":
        """A run of one cell of the grid: ``scenario`` (default: the calibrated one) with this demand, CAV
        share, seed and demand window."""
        return cls(cell_scenario(demand, penetration, seed, duration, scenario), out, **options)

    def for_cell(self, demand: float, penetration: float, seed: int, out: Path) -> "RunConfig":
        """The same run at another cell of the grid, into ``out``."""
        scenario = cell_scenario(demand, penetration, seed, self.scenario.demand.duration, self.scenario)
        return dataclasses.replace(self, scenario=scenario, out=out)

    def validate(self) -> None:
        """Check every input before anything is written; ``ValueError`` names the offending one."""
        source = self.scenario.network
        lanes = build_frame(Path(source.net_file), source.routes()).mainline_lanes if source.net_file \
            else source.geometry.mainline_lanes
        check_servable(self.scenario.demand, self.scenario.vehicles, lanes)
        with_human_driver(departures(self.scenario.demand, lanes), self.scenario.bridge.human_vehicle)
        strategy_factory(self.strategy_name)
        self._check_strategy_within_the_vehicle()
        if self.mode not in MODES:
            raise ValueError(f"mode must be one of {MODES}, got {self.mode!r}")
        if (self.markers or self.dashboard) and self.mode != "ros":
            raise ValueError("--markers and --dashboard show the DDS graph: they need --mode ros")
        if self.graph not in GRAPHS:
            raise ValueError(f"graph must be one of {GRAPHS}, got {self.graph!r}")
        if self.graph != "processes" and self.mode != "ros":
            raise ValueError("--graph composed arranges the DDS graph: it needs --mode ros")
        if self.fleets < 1:
            raise ValueError(f"fleets must be >= 1, got {self.fleets}")
        if self.bag is not None:
            if self.mode != "ros":
                raise ValueError("--bag records the DDS graph: it needs --mode ros")
            if self.bag.exists():
                raise ValueError(f"--bag {self.bag} exists already: a bag is never overwritten")
            if not self.bag.parent.is_dir() or not os.access(self.bag.parent, os.W_OK):
                raise ValueError(f"--bag {self.bag}: its folder {self.bag.parent} is missing or not writable")

    def _check_strategy_within_the_vehicle(self) -> None:
        """The strategy's limits are the CAV's own: beyond the scenario's vehicle, the bridge would clamp its
        commands (and count them) instead of the strategy planning with what the vehicle can do."""
        s, v = self.strategy, self.scenario.vehicles
        for name, value, limit, vehicle_name in (("accel_max", s.accel_max, v.accel, "vehicles.accel"),
                                                 ("accel_min", -s.accel_min, v.decel, "vehicles.decel"),
                                                 ("desired_speed", s.desired_speed, v.max_speed, "vehicles.max_speed")):
            if value > limit:
                raise ValueError(f"strategy.{name} ({getattr(s, name)}) is beyond the vehicle's {vehicle_name} "
                                 f"({limit}): the bridge would clamp every such command")


def cell_scenario(demand: float, penetration: float, seed: int, duration: float = 1800.0,
                  scenario: ScenarioConfig | None = None) -> ScenarioConfig:
    """The scenario of one cell of the grid: ``scenario`` (default: the calibrated one) with this demand (veh/h),
    CAV share, seed and demand window (s)."""
    return (scenario or ScenarioConfig()).replace("demand", flow_veh_per_h=float(demand),
                                                  penetration=float(penetration), seed=int(seed),
                                                  duration=float(duration))
