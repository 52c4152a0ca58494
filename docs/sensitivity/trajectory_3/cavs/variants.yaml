variants:
- demand.ramp_share: 0.35
  demand.drivers.lc_cooperative:
  - 0.5
  - 1.0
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
  - 0.95
  - 1.15
  network.geometry.downstream_length: 450.0
  radar.range_noise_std: 0.6
  v2v.delay_steps: 4
  v2v.loss: 0.0
  strategy.comfortable_decel: 4.0
  strategy.lane_change_min_ttc: 6.0
  strategy.lane_change_time_gap: 0.3
  strategy.cost_horizon: 0.5
  strategy.mobility_weight: 2.0
  vehicles.length: 5.000033
- demand.ramp_share: 0.35
  demand.drivers.lc_cooperative:
  - 0.5
  - 1.0
  demand.drivers.lc_assertive:
  - 0.733333
  - 0.733333
  demand.drivers.lc_speed_gain:
  - 1.0
  - 1.0
  demand.drivers.sigma:
  - 0.5
  - 0.9
  demand.drivers.speed_factor:
  - 0.95
  - 1.15
  network.geometry.downstream_length: 450.0
  radar.range_noise_std: 0.6
  v2v.delay_steps: 4
  v2v.loss: 0.0
  strategy.comfortable_decel: 4.0
  strategy.lane_change_min_ttc: 6.0
  strategy.lane_change_time_gap: 0.3
  strategy.cost_horizon: 0.5
  strategy.mobility_weight: 2.0
  vehicles.length: 5.000033
- demand.ramp_share: 0.35
  demand.drivers.lc_cooperative:
  - 0.5
  - 1.0
  demand.drivers.lc_assertive:
  - 0.733333
  - 0.733333
  demand.drivers.lc_speed_gain:
  - 1.0
  - 1.0
  demand.drivers.sigma:
  - 0.5
  - 0.9
  demand.drivers.speed_factor:
  - 0.95
  - 1.15
  network.geometry.downstream_length: 450.0
  radar.range_noise_std: 0.6
  v2v.delay_steps: 4
  v2v.loss: 0.0
  strategy.comfortable_decel: 4.0
  strategy.lane_change_min_ttc: 6.0
  strategy.lane_change_time_gap: 0.3
  strategy.cost_horizon: 1.5
  strategy.mobility_weight: 2.0
  vehicles.length: 5.000033
- demand.ramp_share: 0.35
  demand.drivers.lc_cooperative:
  - 0.5
  - 1.0
  demand.drivers.lc_assertive:
  - 0.733333
  - 0.733333
  demand.drivers.lc_speed_gain:
  - 1.0
  - 1.0
  demand.drivers.sigma:
  - 0.5
  - 0.9
  demand.drivers.speed_factor:
  - 0.95
  - 1.15
  network.geometry.downstream_length: 450.0
  radar.range_noise_std: 0.6
  v2v.delay_steps: 4
  v2v.loss: 0.0
  strategy.comfortable_decel: 4.0
  strategy.lane_change_min_ttc: 6.0
  strategy.lane_change_time_gap: 0.3
  strategy.cost_horizon: 1.5
  strategy.mobility_weight: 2.0
  vehicles.length: 5.0001
- demand.ramp_share: 0.35
  demand.drivers.lc_cooperative:
  - 0.5
  - 1.0
  demand.drivers.lc_assertive:
  - 0.733333
  - 0.733333
  demand.drivers.lc_speed_gain:
  - 1.0
  - 1.0
  demand.drivers.sigma:
  - 0.5
  - 0.9
  demand.drivers.speed_factor:
  - 0.95
  - 1.15
  network.geometry.downstream_length: 450.0
  radar.range_noise_std: 0.2
  v2v.delay_steps: 4
  v2v.loss: 0.0
  strategy.comfortable_decel: 4.0
  strategy.lane_change_min_ttc: 6.0
  strategy.lane_change_time_gap: 0.3
  strategy.cost_horizon: 1.5
  strategy.mobility_weight: 2.0
  vehicles.length: 5.0001
- demand.ramp_share: 0.35
  demand.drivers.lc_cooperative:
  - 0.5
  - 1.0
  demand.drivers.lc_assertive:
  - 0.2
  - 0.2
  demand.drivers.lc_speed_gain:
  - 1.0
  - 1.0
  demand.drivers.sigma:
  - 0.5
  - 0.9
  demand.drivers.speed_factor:
  - 0.95
  - 1.15
  network.geometry.downstream_length: 450.0
  radar.range_noise_std: 0.2
  v2v.delay_steps: 4
  v2v.loss: 0.0
  strategy.comfortable_decel: 4.0
  strategy.lane_change_min_ttc: 6.0
  strategy.lane_change_time_gap: 0.3
  strategy.cost_horizon: 1.5
  strategy.mobility_weight: 2.0
  vehicles.length: 5.0001
- demand.ramp_share: 0.35
  demand.drivers.lc_cooperative:
  - 0.5
  - 1.0
  demand.drivers.lc_assertive:
  - 0.2
  - 0.2
  demand.drivers.lc_speed_gain:
  - 1.0
  - 1.0
  demand.drivers.sigma:
  - 0.5
  - 0.9
  demand.drivers.speed_factor:
  - 0.95
  - 1.15
  network.geometry.downstream_length: 450.0
  radar.range_noise_std: 0.2
  v2v.delay_steps: 4
  v2v.loss: 0.0
  strategy.comfortable_decel: 2.666667
  strategy.lane_change_min_ttc: 6.0
  strategy.lane_change_time_gap: 0.3
  strategy.cost_horizon: 1.5
  strategy.mobility_weight: 2.0
  vehicles.length: 5.0001
- demand.ramp_share: 0.35
  demand.drivers.lc_cooperative:
  - 0.5
  - 1.0
  demand.drivers.lc_assertive:
  - 0.2
  - 0.2
  demand.drivers.lc_speed_gain:
  - 1.0
  - 1.0
  demand.drivers.sigma:
  - 0.5
  - 0.9
  demand.drivers.speed_factor:
  - 0.95
  - 1.15
  network.geometry.downstream_length: 450.0
  radar.range_noise_std: 0.2
  v2v.delay_steps: 1
  v2v.loss: 0.0
  strategy.comfortable_decel: 2.666667
  strategy.lane_change_min_ttc: 6.0
  strategy.lane_change_time_gap: 0.3
  strategy.cost_horizon: 1.5
  strategy.mobility_weight: 2.0
  vehicles.length: 5.0001
- demand.ramp_share: 0.45
  demand.drivers.lc_cooperative:
  - 0.5
  - 1.0
  demand.drivers.lc_assertive:
  - 0.2
  - 0.2
  demand.drivers.lc_speed_gain:
  - 1.0
  - 1.0
  demand.drivers.sigma:
  - 0.5
  - 0.9
  demand.drivers.speed_factor:
  - 0.95
  - 1.15
  network.geometry.downstream_length: 450.0
  radar.range_noise_std: 0.2
  v2v.delay_steps: 1
  v2v.loss: 0.0
  strategy.comfortable_decel: 2.666667
  strategy.lane_change_min_ttc: 6.0
  strategy.lane_change_time_gap: 0.3
  strategy.cost_horizon: 1.5
  strategy.mobility_weight: 2.0
  vehicles.length: 5.0001
- demand.ramp_share: 0.45
  demand.drivers.lc_cooperative:
  - 0.5
  - 1.0
  demand.drivers.lc_assertive:
  - 0.2
  - 0.2
  demand.drivers.lc_speed_gain:
  - 1.0
  - 1.0
  demand.drivers.sigma:
  - 0.5
  - 0.9
  demand.drivers.speed_factor:
  - 0.95
  - 1.15
  network.geometry.downstream_length: 150.0
  radar.range_noise_std: 0.2
  v2v.delay_steps: 1
  v2v.loss: 0.0
  strategy.comfortable_decel: 2.666667
  strategy.lane_change_min_ttc: 6.0
  strategy.lane_change_time_gap: 0.3
  strategy.cost_horizon: 1.5
  strategy.mobility_weight: 2.0
  vehicles.length: 5.0001
- demand.ramp_share: 0.45
  demand.drivers.lc_cooperative:
  - 0.5
  - 1.0
  demand.drivers.lc_assertive:
  - 0.2
  - 0.2
  demand.drivers.lc_speed_gain:
  - 1.0
  - 1.0
  demand.drivers.sigma:
  - 0.5
  - 0.9
  demand.drivers.speed_factor:
  - 0.95
  - 1.15
  network.geometry.downstream_length: 150.0
  radar.range_noise_std: 0.2
  v2v.delay_steps: 1
  v2v.loss: 0.133333
  strategy.comfortable_decel: 2.666667
  strategy.lane_change_min_ttc: 6.0
  strategy.lane_change_time_gap: 0.3
  strategy.cost_horizon: 1.5
  strategy.mobility_weight: 2.0
  vehicles.length: 5.0001
- demand.ramp_share: 0.45
  demand.drivers.lc_cooperative:
  - 0.5
  - 1.0
  demand.drivers.lc_assertive:
  - 0.2
  - 0.2
  demand.drivers.lc_speed_gain:
  - 1.0
  - 1.0
  demand.drivers.sigma:
  - 0.5
  - 0.9
  demand.drivers.speed_factor:
  - 0.95
  - 1.15
  network.geometry.downstream_length: 150.0
  radar.range_noise_std: 0.2
  v2v.delay_steps: 1
  v2v.loss: 0.133333
  strategy.comfortable_decel: 2.666667
  strategy.lane_change_min_ttc: 6.0
  strategy.lane_change_time_gap: 0.3
  strategy.cost_horizon: 1.5
  strategy.mobility_weight: 1.0
  vehicles.length: 5.0001
- demand.ramp_share: 0.45
  demand.drivers.lc_cooperative:
  - 0.5
  - 1.0
  demand.drivers.lc_assertive:
  - 0.2
  - 0.2
  demand.drivers.lc_speed_gain:
  - 1.0
  - 1.0
  demand.drivers.sigma:
  - 0.5
  - 0.9
  demand.drivers.speed_factor:
  - 0.95
  - 1.15
  network.geometry.downstream_length: 150.0
  radar.range_noise_std: 0.2
  v2v.delay_steps: 1
  v2v.loss: 0.133333
  strategy.comfortable_decel: 2.666667
  strategy.lane_change_min_ttc: 6.0
  strategy.lane_change_time_gap: 0.766667
  strategy.cost_horizon: 1.5
  strategy.mobility_weight: 1.0
  vehicles.length: 5.0001
- demand.ramp_share: 0.45
  demand.drivers.lc_cooperative:
  - 0.5
  - 1.0
  demand.drivers.lc_assertive:
  - 0.2
  - 0.2
  demand.drivers.lc_speed_gain:
  - 2.0
  - 2.0
  demand.drivers.sigma:
  - 0.5
  - 0.9
  demand.drivers.speed_factor:
  - 0.95
  - 1.15
  network.geometry.downstream_length: 150.0
  radar.range_noise_std: 0.2
  v2v.delay_steps: 1
  v2v.loss: 0.133333
  strategy.comfortable_decel: 2.666667
  strategy.lane_change_min_ttc: 6.0
  strategy.lane_change_time_gap: 0.766667
  strategy.cost_horizon: 1.5
  strategy.mobility_weight: 1.0
  vehicles.length: 5.0001
- demand.ramp_share: 0.45
  demand.drivers.lc_cooperative:
  - 0.5
  - 1.0
  demand.drivers.lc_assertive:
  - 0.2
  - 0.2
  demand.drivers.lc_speed_gain:
  - 2.0
  - 2.0
  demand.drivers.sigma:
  - 0.5
  - 0.9
  demand.drivers.speed_factor:
  - 0.95
  - 1.15
  network.geometry.downstream_length: 150.0
  radar.range_noise_std: 0.2
  v2v.delay_steps: 1
  v2v.loss: 0.133333
  strategy.comfortable_decel: 2.666667
  strategy.lane_change_min_ttc: 3.333333
  strategy.lane_change_time_gap: 0.766667
  strategy.cost_horizon: 1.5
  strategy.mobility_weight: 1.0
  vehicles.length: 5.0001
- demand.ramp_share: 0.45
  demand.drivers.lc_cooperative:
  - 0.5
  - 1.0
  demand.drivers.lc_assertive:
  - 0.2
  - 0.2
  demand.drivers.lc_speed_gain:
  - 2.0
  - 2.0
  demand.drivers.sigma:
  - 0.5
  - 0.9
  demand.drivers.speed_factor:
  - 0.883333
  - 1.083333
  network.geometry.downstream_length: 150.0
  radar.range_noise_std: 0.2
  v2v.delay_steps: 1
  v2v.loss: 0.133333
  strategy.comfortable_decel: 2.666667
  strategy.lane_change_min_ttc: 3.333333
  strategy.lane_change_time_gap: 0.766667
  strategy.cost_horizon: 1.5
  strategy.mobility_weight: 1.0
  vehicles.length: 5.0001
- demand.ramp_share: 0.45
  demand.drivers.lc_cooperative:
  - 0.3
  - 0.8
  demand.drivers.lc_assertive:
  - 0.2
  - 0.2
  demand.drivers.lc_speed_gain:
  - 2.0
  - 2.0
  demand.drivers.sigma:
  - 0.5
  - 0.9
  demand.drivers.speed_factor:
  - 0.883333
  - 1.083333
  network.geometry.downstream_length: 150.0
  radar.range_noise_std: 0.2
  v2v.delay_steps: 1
  v2v.loss: 0.133333
  strategy.comfortable_decel: 2.666667
  strategy.lane_change_min_ttc: 3.333333
  strategy.lane_change_time_gap: 0.766667
  strategy.cost_horizon: 1.5
  strategy.mobility_weight: 1.0
  vehicles.length: 5.0001
