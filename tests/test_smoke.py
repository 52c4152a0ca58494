"""The short all-legacy scenario of scripts/run.sh, checked against SUMO's own counts."""

from __future__ import annotations

from rampgame_run.smoke import run_smoke


def test_smoke_inserts_and_clears_every_vehicle(tmp_out):
    result = run_smoke(tmp_out, flow_veh_per_h=1400.0, duration=60.0, seed=3)
    assert result.demanded > 0
    assert result.inserted == result.demanded
    assert result.arrived == result.demanded
    assert result.collisions == 0
    # the last vehicle departs before 60 s and needs at least (280 + 89 + 300) m / 20 m/s
    assert result.sim_time > 60.0 - 10.0 + 669.0 / 20.0
