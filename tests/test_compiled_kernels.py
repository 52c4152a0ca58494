"""The compiled per-step kernels against the same Python source interpreted (``.py_func``, what
``NUMBA_DISABLE_JIT=1`` runs): on every step of a congested run, the same outputs, bit for bit."""

from __future__ import annotations

import numpy as np
import pytest

from rampgame_cav.strategy import batch as batch_module
from rampgame_run.direct import DirectAgents, run_direct
from sumo_bridge import metrics as metrics_module
from sumo_bridge import radar as radar_module
from sumo_bridge.metrics import MetricsCollector
from sumo_bridge.scenario import ScenarioConfig
from sumo_bridge.scenario_run import ScenarioRun

KERNELS = ((batch_module, "update_tracks"), (batch_module, "follow_and_screen"),
           (radar_module, "true_targets"), (radar_module, "detected_returns"),
           (metrics_module, "observe_vehicles"), (metrics_module, "step_ttc"))


def _same_bits(compiled: object, interpreted: object) -> bool:
    if isinstance(compiled, tuple):
        return len(compiled) == len(interpreted) and all(map(_same_bits, compiled, interpreted))
    a, b = np.asarray(compiled), np.asarray(interpreted)
    return a.shape == b.shape and a.dtype == b.dtype and a.tobytes() == b.tobytes()


def _comparing(kernel, calls: list[str], differing: list[str], name: str):
    def call(*args):
        copies = tuple(a.copy() if isinstance(a, np.ndarray) else a for a in args)
        compiled = kernel(*args)
        calls.append(name)
        interpreted = kernel.py_func(*copies)
        # the outputs, and the arrays a kernel updates in place
        if not (_same_bits(compiled, interpreted) and all(_same_bits(a, b) for a, b in zip(args, copies)
                                                          if isinstance(a, np.ndarray))):
            differing.append(name)
        return compiled
    return call


@pytest.mark.parametrize("penetration", [0.3, 0.7])
def test_every_kernel_call_of_a_congested_run_equals_its_interpreted_source(penetration, tmp_path, monkeypatch):
    calls: list[str] = []
    differing: list[str] = []
    for module, name in KERNELS:
        kernel = getattr(module, name)
        assert hasattr(kernel, "py_func"), f"{name} is not compiled (NUMBA_DISABLE_JIT set?)"
        monkeypatch.setattr(module, name, _comparing(kernel, calls, differing, name))
    scenario = ScenarioConfig().replace("demand", flow_veh_per_h=3400.0, duration=40.0, penetration=penetration,
                                        seed=3)
    core = ScenarioRun(scenario, tmp_path)
    collector = MetricsCollector(scenario.bridge.step_length, core.frame.merge_zone_length)
    run_direct(core, DirectAgents(core), collector.observe_data)
    core.close()
    assert differing == []
    for _, name in KERNELS:  # every kernel ran on most of the run's steps
        assert calls.count(name) > 1500, name


def test_the_bootstraps_kernel_step_loads_every_kernel():
    from rampgame_run.compiled import load_every_kernel

    assert load_every_kernel() >= 0.0
    for module, name in KERNELS:  # each has a compiled signature: a run finds it in the disk cache
        assert getattr(module, name).signatures, name
