"""Fuel the way the paper's group measures it: MOVESTAR (US EPA MOVES operating modes), for traces and for states.

Rates and road-load coefficients: MOVESTAR (Wang, Wu, Scora, arXiv:2008.04986), shipped as this
package's data (``rampgame_fuel/data``, read with ``importlib.resources``). Method, as MOVESTAR's
MATLAB v1.1 code computes it (``MOVESTAR.m``, ``Spd2Acc.m``, ``OMCal.m``, ``EmsRateCal.m``): a 1 Hz
speed trace, its acceleration by central difference with 0 at the first and the last second, scaled
tractive power, an operating mode per second (braking: this second at or below -2 mph/s, or each of
the two previous seconds below -1 mph/s), that mode's CO2 rate, fuel from the carbon balance of
gasoline, and g/mile over the distance of the 1 Hz samples (:meth:`FuelModel.fuel_grams`,
:meth:`FuelModel.fuel_g_per_mile`: the run metrics). A state of known speed and acceleration
(:meth:`FuelModel.fuel_rate`: the game's eco term) has no history, so only the instantaneous braking
rule applies to it.
"""

from __future__ import annotations

import csv
import math
from collections.abc import Iterable
from dataclasses import dataclass
from importlib.resources import files
from importlib.resources.abc import Traversable

import numpy as np

MPS_TO_MPH = 2.23693629    # OMCal.m's c1: m/s to mph and m/s^2 to mph/s (3600 / 1609.344 to 9e-10)
METERS_PER_MILE = 1609.34  # MOVESTAR.m's c1 (the international mile is 1609.344 m: 2.5 ppm)
FUEL_PER_CO2 = (12.0 / 44.0) / (12.0 / 13.78)  # g gasoline per g CO2 (carbon fractions)
PASSENGER_CAR = 21
BRAKING_MPHPS = -2.0        # mph/s: braking in this second (OMCal.m)
BRAKING_HISTORY_MPHPS = -1.0  # mph/s: braking after two previous seconds below it (OMCal.m)


def data_dir() -> Traversable:
    """The folder of the shipped MOVES tables (this package's data)."""
    return files("rampgame_fuel") / "data"


def movestar_acceleration(speed: np.ndarray) -> np.ndarray:
    """Acceleration (m/s^2) of each second of a 1 Hz speed trace as ``Spd2Acc.m``: the central difference
    (v[i+1] - v[i-1]) / 2, and 0 at the first and the last second."""
    accel = np.zeros(len(speed))
    accel[1:-1] = (speed[2:] - speed[:-2]) / 2.0
    return accel


@dataclass(frozen=True)
class FuelModel:
    """Operating-mode CO2 rates (g/h) and road-load coefficients of one source type."""

    co2_g_per_h: dict[int, float]
    a: float
    b: float
    c: float
    mass: float
    fixed_mass: float

    @classmethod
    def load(cls, source_type: int = PASSENGER_CAR, folder: Traversable | None = None) -> "FuelModel":
        """Read the shipped tables (passenger car by default)."""
        folder = folder or data_dir()
        rates_file = "opmode_rates_light_duty_vehicle.csv" if source_type == PASSENGER_CAR \
            else "opmode_rates_light_duty_truck.csv"
        with (folder / rates_file).open(newline="") as f:
            rates = {int(row["opmode"]): float(row["co2_g_per_h"]) for row in csv.DictReader(f)}
        with (folder / "road_load_coefficients.csv").open(newline="") as f:
            row = next(r for r in csv.DictReader(f) if int(r["Source TypeID"]) == source_type)
        return cls(rates, float(row["A"]), float(row["B"]), float(row["C"]), float(row["M"]), float(row["f"]))

    def vsp(self, speed: np.ndarray, accel: np.ndarray) -> np.ndarray:
        """Scaled tractive power (kW/tonne, zero grade) per second."""
        return (self.a * speed + self.b * speed ** 2 + self.c * speed ** 3 + self.mass * accel * speed) \
            / self.fixed_mass

    def operating_modes(self, speed: np.ndarray) -> np.ndarray:
        """MOVES operating mode of each second of a 1 Hz speed trace (m/s), as ``OMCal.m``."""
        accel = movestar_acceleration(speed)
        modes = self._modes(speed, accel)
        below = accel * MPS_TO_MPH < BRAKING_HISTORY_MPHPS
        modes[2:][below[:-2] & below[1:-1]] = 0
        return modes

    def _modes(self, speed: np.ndarray, accel: np.ndarray) -> np.ndarray:
        """Operating modes from speed (m/s) and acceleration (m/s^2) alone: every rule but braking history."""
        vsp = self.vsp(speed, accel)
        mph, mphps = speed * MPS_TO_MPH, accel * MPS_TO_MPH
        low = np.digitize(vsp, [0, 3, 6, 9, 12])                  # 11..16
        mid = np.digitize(vsp, [0, 3, 6, 9, 12, 18, 24, 30])      # 21..25, 27..30
        high = np.digitize(vsp, [6, 12, 18, 24, 30])              # 33, 35, 37..40
        modes = np.where(mph < 25, 11 + low, np.where(mph < 50, _MID_MODES[mid], _HIGH_MODES[high]))
        modes[mph < 1] = 1
        modes[mphps <= BRAKING_MPHPS] = 0
        return modes

    def fuel_rate(self, speed: np.ndarray, accel: np.ndarray) -> np.ndarray:
        """Fuel (g of gasoline per s) of states of known speed (m/s) and acceleration (m/s^2)."""
        modes = self._modes(np.asarray(speed), np.asarray(accel))
        return np.array([self.co2_g_per_h[m] for m in modes.tolist()]) / 3600.0 * FUEL_PER_CO2

    def co2_grams(self, speed: np.ndarray) -> float:
        """CO2 (g) of a 1 Hz speed trace."""
        if len(speed) == 0:
            return 0.0
        rates = np.array([self.co2_g_per_h[m] for m in self.operating_modes(np.asarray(speed))])
        return float(rates.sum() / 3600.0)

    def fuel_grams(self, speed: np.ndarray) -> float:
        """Fuel (g of gasoline) of a 1 Hz speed trace."""
        return self.co2_grams(speed) * FUEL_PER_CO2

    def fuel_g_per_mile(self, traces: Iterable[np.ndarray]) -> float:
        """Fuel per mile of a set of 1 Hz speed traces (m/s): their fuel over the distance of their samples
        (a sample's speed times one second), as ``MOVESTAR.m``'s emission factor; NaN for no distance."""
        grams, meters = [], []
        for trace in traces:
            trace = np.asarray(trace)
            grams.append(self.fuel_grams(trace))
            meters.append(math.fsum(trace))
        distance = math.fsum(meters)
        return math.fsum(grams) / (distance / METERS_PER_MILE) if distance > 0 else math.nan


_MID_MODES = np.array([21, 22, 23, 24, 25, 27, 28, 29, 30])
_HIGH_MODES = np.array([33, 35, 37, 38, 39, 40])
