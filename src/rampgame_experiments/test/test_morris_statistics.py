"""The Morris study's statistics on a function known by hand: mu*, its Student-t CI and the placebo's floor."""

from __future__ import annotations

import math

import numpy as np
import pytest

from rampgame_experiments.sensitivity import RESPONSES, Factor, analyse, design, placebo_floor

FACTORS = [Factor("a", 0.0, 1.0, "squared"), Factor("b", 0.0, 1.0, "linear"),
           Factor("p", 0.0, 1.0, "no effect", placebo=True)]


def _elementary_effects(points: np.ndarray, y: np.ndarray) -> np.ndarray:
    """|EE| per factor and trajectory by hand: consecutive points of a trajectory differ in one factor."""
    size = len(FACTORS) + 1
    effects = np.zeros((len(FACTORS), len(points) // size))
    for t in range(len(points) // size):
        for k in range(t * size, t * size + size - 1):
            step = points[k + 1] - points[k]
            i = int(np.flatnonzero(step)[0])
            effects[i, t] = abs((y[k + 1] - y[k]) / step[i])
    return effects


def test_mu_star_and_its_t_interval_over_four_trajectories():
    points = design(FACTORS, trajectories=4, levels=4, seed=3)
    y = points[:, 0] ** 2 + 0.5 * points[:, 1]  # dy/da = 2a + delta varies, dy/db = 0.5 everywhere, p nothing
    responses = np.repeat(y[:, None], len(RESPONSES), axis=1)
    effects = {e["factor"]: e for e in analyse(FACTORS, points, responses, levels=4, seed=3)["ramp_gain_30_pct"]}
    by_hand = _elementary_effects(points, y)
    t3 = 3.182446305284263  # Student's t, 97.5 %, 3 degrees of freedom
    for i, factor in enumerate(FACTORS):
        assert effects[factor.key]["mu_star"] == pytest.approx(by_hand[i].mean())
        assert effects[factor.key]["mu_star_ci"] == pytest.approx(t3 * by_hand[i].std(ddof=1) / math.sqrt(4))
    assert effects["b"]["mu_star"] == pytest.approx(0.5) and effects["b"]["mu_star_ci"] == pytest.approx(0.0)
    assert effects["a"]["mu_star_ci"] > 0.0 and effects["p"]["mu_star"] == 0.0


def test_the_floor_is_the_top_of_the_placebos_interval():
    effects = [{"factor": "a", "mu_star": 3.0, "mu_star_ci": 1.0}, {"factor": "p", "mu_star": 0.4, "mu_star_ci": 0.3}]
    assert placebo_floor(FACTORS, effects) == pytest.approx(0.7)
    assert placebo_floor(FACTORS[:2], effects) is None
