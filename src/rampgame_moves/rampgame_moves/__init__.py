"""US EPA MOVES operating-mode fuel as MOVESTAR computes it: one model for the run metrics and the game's eco term."""

from rampgame_moves.model import FUEL_PER_CO2, METERS_PER_MILE, MPS_TO_MPH, PASSENGER_CAR, MovesModel, data_dir

__all__ = ["FUEL_PER_CO2", "METERS_PER_MILE", "MPS_TO_MPH", "PASSENGER_CAR", "MovesModel", "data_dir"]
