"""Module 4, the cost functions of the game (paper, Eq. 3-8, and the optional eco term).

Every action (lead or follow) is evaluated on the state predicted ``cost_horizon`` seconds
ahead with constant accelerations (:func:`predicted`): the ego with the action's
acceleration, the competitor with the acceleration it is assumed to have in the
complementary role. The equation functions take those predicted values as plain floats.
The eco term (the paper's future work, docs/algorithm.md) prices an action's fuel over the same
horizon with the MOVES rates the run metrics use (:func:`predicted_fuel`, :func:`eco`).
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np
from rampgame_fuel import FuelModel

from rampgame_cav.strategy.config import StrategyConfig

ECO_SAMPLES = 5  # instants of the horizon at which the fuel rate is taken (trapezoid rule)


def predicted(s: float, speed: float, acceleration: float, horizon: float) -> tuple[float, float]:
    """Position and speed after ``horizon`` s at constant acceleration, stopping at zero speed."""
    if acceleration < 0 and speed + acceleration * horizon < 0:
        return s - 0.5 * speed * speed / acceleration, 0.0
    return s + (speed + 0.5 * acceleration * horizon) * horizon, speed + acceleration * horizon


def ttc_predict(gap: float, follower_speed: float, preceding_speed: float) -> float:
    """Eq. 3: gap over closing speed if the follower is faster, else +inf."""
    closing = follower_speed - preceding_speed
    return gap / closing if closing > 0 else math.inf


def risk_1(config: StrategyConfig, preceding_s: float, preceding_speed: float, preceding_length: float,
           follower_s: float, follower_speed: float) -> float:
    """Eq. 4 on predicted states: the pair's safety risk, in [0, 2].

    Gap and headway are the follower's (the competitor's when the ego leads, the ego's when it
    follows: the paper's two situations). The TTC branch applies while the follower is
    closing in; otherwise only the headway branch. A negative predicted gap (the order the
    action asks for is not yet established) makes each term exceed 1.
    """
    t_h = config.headway_threshold
    gap = preceding_s - preceding_length - follower_s
    headway_term = 1.0 - math.tanh(gap / max(follower_speed, config.speed_floor) / t_h)
    if follower_speed > preceding_speed:
        ttc_term = 1.0 - math.tanh(ttc_predict(gap, follower_speed, preceding_speed) / t_h)
        return (ttc_term + headway_term) / 2.0
    return headway_term / 2.0


def risk_d2e(config: StrategyConfig, s: float, speed: float, zone_end_s: float) -> float:
    """Eq. 5: ``(1 - tanh(h_ending / t_h)) / 2`` with ``h_ending = D_end / v_ramp``, in [0, 0.5].

    The caller passes the predicted state (``d2e_mode = "predicted"``: Eq. 8 lists the
    acceleration and Delta t among the ramp cost's arguments) or the present one
    (``"current"``, which adds the same value to both actions' costs).
    """
    h_ending = max(0.0, zone_end_s - s) / max(speed, config.speed_floor)
    return (1.0 - math.tanh(h_ending / config.headway_threshold)) / 2.0


def mobility(config: StrategyConfig, speed_now: float, speed_after: float) -> float:
    """Eq. 6: ``(1 - tanh(dv_e / v_e)) / 2`` in [0, 1], dv_e the speed change the action causes
    over the horizon; v_e is held at no less than ``speed_floor``."""
    return (1.0 - math.tanh((speed_after - speed_now) / max(speed_now, config.speed_floor))) / 2.0


@lru_cache(maxsize=1)
def passenger_car() -> FuelModel:
    """The MOVES passenger car (source type 21), the vehicle the run metrics price every trip as."""
    return FuelModel.load()


def predicted_fuel(model: FuelModel, speed: float, acceleration: float, horizon: float) -> float:
    """Fuel (g) over ``horizon`` s from ``speed`` at constant ``acceleration`` (standing still once stopped):
    the trapezoid rule on the MOVES rate at ECO_SAMPLES evenly spaced instants."""
    t = np.linspace(0.0, horizon, ECO_SAMPLES)
    v = speed + acceleration * t
    moving = v > 0.0
    rate = model.fuel_rate(np.where(moving, v, 0.0), np.where(moving, acceleration, 0.0))
    return float(np.trapezoid(rate, t))


def eco(fuel_action: float, fuel_steady: float) -> float:
    """The eco term: ``(1 + tanh((F_a - F_0) / F_0)) / 2`` in [0, 1], ``F_a`` the action's predicted fuel and
    ``F_0`` (> 0: MOVES idles too) that of holding the present speed over the same horizon; 0.5 for an
    action that burns as much as steady driving, as Eq. 6 is for one that keeps the speed."""
    return (1.0 + math.tanh((fuel_action - fuel_steady) / fuel_steady)) / 2.0


def cost_mainline(risk: float, mobility_term: float, weighted_eco: float = 0.0) -> float:
    """Eq. 7: ``Cost^ML = risk_1 + Mobility`` (+ ``w_eco * Eco``, 0 in the paper's game); ``mobility_term`` comes
    weighted (``mobility_weight``, 1 in the paper's game)."""
    return risk + mobility_term + weighted_eco


def cost_ramp(risk: float, d2e: float, mobility_term: float, weighted_eco: float = 0.0) -> float:
    """Eq. 8: ``Cost^Ramp = (risk_1 + risk_d2e) / 2 + Mobility`` (+ ``w_eco * Eco``, 0 in the paper's game);
    ``mobility_term`` comes weighted as in :func:`cost_mainline`."""
    return (risk + d2e) / 2.0 + mobility_term + weighted_eco
