"""US EPA MOVES operating-mode fuel as MOVESTAR computes it: one pure model for the run metrics and the game's eco
term."""

from rampgame_fuel.movestar import FUEL_PER_CO2, METERS_PER_MILE, MPS_TO_MPH, PASSENGER_CAR, FuelModel, data_dir

__all__ = ["FUEL_PER_CO2", "METERS_PER_MILE", "MPS_TO_MPH", "PASSENGER_CAR", "FuelModel", "data_dir"]
