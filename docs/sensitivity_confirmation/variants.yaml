variants:
- demand.ramp_share: 0.45
  demand.drivers.lc_cooperative:
  - 0.4
  - 0.9
  demand.drivers.lc_assertive:
  - 0.733333
  - 0.733333
  demand.drivers.lc_speed_gain:
  - 1.0
  - 1.0
  demand.drivers.sigma:
  - 0.3
  - 0.7
  demand.drivers.speed_factor:
  - 0.883333
  - 1.083333
  network.geometry.downstream_length: 150.0
  radar.range_noise_std: 0.0
  v2v.delay_steps: 2
  v2v.loss: 0.133333
  strategy.comfortable_decel: 3.333333
  strategy.lane_change_min_ttc: 4.666667
  strategy.lane_change_time_gap: 0.766667
  strategy.cost_horizon: 1.5
  strategy.mobility_weight: 2.0
