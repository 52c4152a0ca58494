"""Module 6, longitudinal law: consensus car following (paper, Eq. 1) and speed tracking."""

from __future__ import annotations

import math

from numba.extending import register_jitable

from rampgame_cav.strategy.config import StrategyConfig


def consensus_acceleration(config: StrategyConfig, ego_s: float, ego_speed: float, target_s: float,
                           target_speed: float, target_length: float, delay: float = 0.0) -> float:
    """Eq. 1: acceleration that brings the ego to the desired gap behind a target.

    ``a = -a_ij k_ij [(r_i - r_j(t - tau) + l_j + v_i (t_g + tau)) + gamma_i (v_i - v_j(t - tau))]``
    with a_ij = 1. ``target_s`` and ``target_speed`` are the target's state ``delay`` = tau
    seconds ago (V2V) or now (radar, tau = 0). The desired bumper-to-bumper gap
    ``v_i (t_g + tau)`` is held at no less than ``min_gap`` at low speed (Table 3). The result
    is not clamped.
    """
    desired_gap = max(config.min_gap, ego_speed * (config.time_gap + delay))
    spacing_error = ego_s - target_s + target_length + desired_gap
    return -config.consensus_k * (spacing_error + config.consensus_gamma * (ego_speed - target_speed))


def speed_tracking_acceleration(config: StrategyConfig, speed: float) -> float:
    """Acceleration towards the desired speed on a free road (not clamped)."""
    return config.speed_gain * (config.desired_speed - speed)


def clamp_acceleration(config: StrategyConfig, acceleration: float) -> float:
    """Clamp to the configured range (Table 3: -5..3 m/s^2)."""
    return min(config.accel_max, max(config.accel_min, acceleration))


def stop_before_acceleration(config: StrategyConfig, speed: float, distance: float) -> float:
    """Braking that stops the ego ``zone_end_margin`` before a point ``distance`` ahead.

    Returns +inf (no constraint) while the constant deceleration needed is below
    ``comfortable_decel``; then the deceleration ``v^2 / (2 d)`` that stops in time.
    """
    room = distance - config.zone_end_margin
    if room <= 0.0:
        return config.accel_min
    needed = speed * speed / (2.0 * room)
    return -needed if needed >= config.comfortable_decel else math.inf


# compiled into the kernels that call them (numba) and registered by a call, not a decorator: mutmut mutates no
# decorated function, and these equations are what scripts/mutation.sh must reach (tests/test_mutation_reach.py)
register_jitable(consensus_acceleration)
register_jitable(speed_tracking_acceleration)
register_jitable(clamp_acceleration)
register_jitable(stop_before_acceleration)
