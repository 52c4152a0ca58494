"""Every parameter of the game-theory merging strategy, typed and validated in one place.

Defaults are the paper's (Table 3: desired speed 20 m/s, acceleration range -5..3 m/s^2,
desired time gap 1 s, low-speed minimum gap 5 m; t_h = 3 s from the 3-second rule) and,
where the paper is silent, the choices documented in docs/algorithm.md.
"""

from __future__ import annotations

import dataclasses
import math
from collections import namedtuple
from collections.abc import Mapping
from dataclasses import dataclass, fields
from pathlib import Path
from typing import Any

from rampgame_wire.config import build, load_section

D2E_MODES = ("predicted", "current")
COMPETITOR_MODELS = ("constant_speed", "complementary")
NUMERIC_TYPES = {"float": float, "int": int, "bool": bool}  # the fields a compiled kernel reads


@dataclass(frozen=True)
class StrategyConfig:
    """Parameters of :class:`~rampgame_cav.strategy.game_theory.GameTheoryStrategy` (SI units)."""

    # vehicle limits and targets (Table 3)
    desired_speed: float = 20.0          # m/s
    accel_min: float = -5.0              # m/s^2
    accel_max: float = 3.0               # m/s^2
    time_gap: float = 1.0                # s, desired time gap t_g of Eq. 1
    min_gap: float = 5.0                 # m, low-speed minimum gap (bumper to bumper)
    # consensus car following (Eq. 1) and free-road speed tracking
    consensus_k: float = 0.5             # 1/s^2, k_ij (a_ij = 1 for a followed vehicle)
    consensus_gamma: float = 2.5         # s, gamma_i
    speed_gain: float = 0.5              # 1/s, free-road tracking of desired_speed
    # perception
    track_coast_steps: int = 25          # a missed radar track is kept this many steps, extrapolated
    # conflict prediction (Eq. 2)
    conflict_horizon: float = 2.0        # s, projection horizon (the paper's literal value: one step)
    safe_distance: float = 5.0           # m, D_safe at standstill
    safe_distance_time_gap: float = 1.0  # s, D_safe grows by this times the ego speed
    conflict_include_lengths: bool = True  # D_safe measured bumper to bumper (False: front to front)
    # costs (Eq. 3-8)
    headway_threshold: float = 3.0       # s, t_h of Eq. 4-5 (3-second rule)
    cost_horizon: float = 1.0            # s, the Delta t over which an action's outcome is predicted
    speed_floor: float = 1.0             # m/s, lower bound of speeds used as divisors
    d2e_mode: str = "predicted"          # Eq. 5 on the predicted ("predicted") or present state ("current")
    legacy_competitor_model: str = "complementary"  # a legacy competitor's assumed reply (Table 1; algorithm.md #7)
    eco_weight: float = 0.0              # w_eco of the eco term in Eq. 7-8 (0: the paper's game; algorithm.md #20)
    mobility_weight: float = 1.0         # weight of Mobility in Eq. 7-8 (1: the paper's sum of unit weights)
    # lane changes (conflict avoidance and merging)
    lane_change_min_gap: float = 5.0     # m, minimum gap to the target lane's leader and follower
    lane_change_time_gap: float = 0.5    # s, the gap must also exceed this times the follower's speed
    lane_change_min_ttc: float = 4.0     # s, minimum TTC to the target lane's leader and follower
    lane_change_confirm_steps: int = 5   # the gap must test safe this many steps in a row (radar misses)
    lane_change_cooldown_steps: int = 50  # no new lane change this many steps after the last one
    # end of the merging zone
    zone_end_margin: float = 2.0         # m, a ramp vehicle that cannot merge stops this far before the end
    comfortable_decel: float = 3.0       # m/s^2, braking for the end of the zone starts at this level
    zone_end_liveness: bool = True       # no signal to a vehicle the ego yields to; a committing ego's follower
    #                                      falls in behind it pulling away, not behind a standstill (algorithm.md #21)
    zone_end_standoff: bool = True       # moves strategy: a stand-off at the end of the zone is decided by the
    #                                      game, not the policy's move (algorithm.md #22)
    zone_end_takeover: bool = True       # moves strategy: a ramp CAV halted near the end of the zone makes the
    #                                      game's decisions from then on until it merges (algorithm.md #23)
    # V2V (player identification and the cooperative game)
    identification_timeout_steps: int = 5  # silence for this many steps after an invitation: legacy
    cooperative_info_max_age_steps: int = 10  # shared costs older than this are not used

    def __post_init__(self) -> None:
        for f in fields(self):
            value = getattr(self, f.name)
            if f.type == "float" and (isinstance(value, bool) or not isinstance(value, (int, float))
                                      or not math.isfinite(value)):
                raise ValueError(f"strategy.{f.name} must be a finite number, got {value!r}")
            if f.type == "int" and (isinstance(value, bool) or not isinstance(value, int)):
                raise ValueError(f"strategy.{f.name} must be an integer, got {value!r}")
            if f.type == "bool" and not isinstance(value, bool):
                raise ValueError(f"strategy.{f.name} must be true or false, got {value!r}")
        positive = ("desired_speed", "accel_max", "consensus_k", "speed_gain", "conflict_horizon",
                    "headway_threshold", "cost_horizon", "speed_floor", "comfortable_decel")
        for name in positive:
            if getattr(self, name) <= 0:
                raise ValueError(f"strategy.{name} must be > 0, got {getattr(self, name)}")
        non_negative = ("time_gap", "min_gap", "consensus_gamma", "safe_distance", "safe_distance_time_gap",
                        "lane_change_min_gap", "lane_change_time_gap", "lane_change_min_ttc", "zone_end_margin",
                        "eco_weight", "mobility_weight")
        for name in non_negative:
            if getattr(self, name) < 0:
                raise ValueError(f"strategy.{name} must be >= 0, got {getattr(self, name)}")
        if self.accel_min >= 0:
            raise ValueError(f"strategy.accel_min must be < 0, got {self.accel_min}")
        if self.comfortable_decel > -self.accel_min:
            raise ValueError(f"strategy.comfortable_decel must be <= -accel_min ({-self.accel_min}), "
                             f"got {self.comfortable_decel}")
        if self.d2e_mode not in D2E_MODES:
            raise ValueError(f"strategy.d2e_mode must be one of {D2E_MODES}, got {self.d2e_mode!r}")
        if self.legacy_competitor_model not in COMPETITOR_MODELS:
            raise ValueError(f"strategy.legacy_competitor_model must be one of {COMPETITOR_MODELS}, "
                             f"got {self.legacy_competitor_model!r}")
        if self.identification_timeout_steps < 1:
            raise ValueError(f"strategy.identification_timeout_steps must be >= 1, "
                             f"got {self.identification_timeout_steps}")
        if self.lane_change_confirm_steps < 1:
            raise ValueError(f"strategy.lane_change_confirm_steps must be >= 1, got {self.lane_change_confirm_steps}")
        if self.lane_change_cooldown_steps < 0:
            raise ValueError(f"strategy.lane_change_cooldown_steps must be >= 0, "
                             f"got {self.lane_change_cooldown_steps}")
        if self.track_coast_steps < 0:
            raise ValueError(f"strategy.track_coast_steps must be >= 0, got {self.track_coast_steps}")
        if self.cooperative_info_max_age_steps < 1:
            raise ValueError(f"strategy.cooperative_info_max_age_steps must be >= 1, "
                             f"got {self.cooperative_info_max_age_steps}")

    @classmethod
    def from_mapping(cls, values: Mapping[str, Any]) -> "StrategyConfig":
        """Build from a mapping of parameter names; an unknown name or a mistyped value is a ``ValueError``."""
        return build(cls, dict(values), "strategy")

    @classmethod
    def from_yaml(cls, path: Path | str) -> "StrategyConfig":
        """Load from a YAML file: a plain mapping, or a ROS 2 parameter file whose
        ``/**: ros__parameters:`` holds ``strategy:`` (nested or as ``strategy.*`` names)."""
        return cls.from_mapping(load_section(path, "strategy"))

    def replace(self, **changes: Any) -> "StrategyConfig":
        """A copy with some parameters changed (validated again)."""
        return dataclasses.replace(self, **changes)

    def kernel_params(self) -> tuple:
        """The numeric and boolean parameters as a named tuple (:data:`KernelParams`, floats as floats): what the
        compiled kernels take for ``config``; the equations read it by the same attribute names."""
        return KernelParams(*(NUMERIC_TYPES[f.type](getattr(self, f.name)) for f in fields(self)
                              if f.type in NUMERIC_TYPES))

    def as_dict(self) -> dict[str, Any]:
        """Parameter name -> value, e.g. for a ROS parameter file or a results record."""
        return dataclasses.asdict(self)


KernelParams = namedtuple("KernelParams", [f.name for f in fields(StrategyConfig) if f.type in NUMERIC_TYPES])
