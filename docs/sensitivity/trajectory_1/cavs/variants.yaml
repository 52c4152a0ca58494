variants:
- demand.ramp_share: 0.5
  demand.drivers.lc_cooperative:
  - 0.3
  - 0.8
  demand.drivers.lc_assertive:
  - 0.733333
  - 0.733333
  demand.drivers.lc_speed_gain:
  - 1.0
  - 1.0
  demand.drivers.sigma:
  - 0.4
  - 0.8
  demand.drivers.speed_factor:
  - 0.85
  - 1.05
  network.geometry.downstream_length: 450.0
  radar.range_noise_std: 0.6
  v2v.delay_steps: 2
  v2v.loss: 0.066667
  strategy.comfortable_decel: 2.666667
  strategy.lane_change_min_ttc: 6.0
  strategy.lane_change_time_gap: 1.0
  strategy.cost_horizon: 2.0
  strategy.mobility_weight: 1.5
  vehicles.length: 5.0
- demand.ramp_share: 0.5
  demand.drivers.lc_cooperative:
  - 0.3
  - 0.8
  demand.drivers.lc_assertive:
  - 0.733333
  - 0.733333
  demand.drivers.lc_speed_gain:
  - 1.0
  - 1.0
  demand.drivers.sigma:
  - 0.6
  - 1.0
  demand.drivers.speed_factor:
  - 0.85
  - 1.05
  network.geometry.downstream_length: 450.0
  radar.range_noise_std: 0.6
  v2v.delay_steps: 2
  v2v.loss: 0.066667
  strategy.comfortable_decel: 2.666667
  strategy.lane_change_min_ttc: 6.0
  strategy.lane_change_time_gap: 1.0
  strategy.cost_horizon: 2.0
  strategy.mobility_weight: 1.5
  vehicles.length: 5.0
- demand.ramp_share: 0.5
  demand.drivers.lc_cooperative:
  - 0.3
  - 0.8
  demand.drivers.lc_assertive:
  - 0.733333
  - 0.733333
  demand.drivers.lc_speed_gain:
  - 1.0
  - 1.0
  demand.drivers.sigma:
  - 0.6
  - 1.0
  demand.drivers.speed_factor:
  - 0.85
  - 1.05
  network.geometry.downstream_length: 150.0
  radar.range_noise_std: 0.6
  v2v.delay_steps: 2
  v2v.loss: 0.066667
  strategy.comfortable_decel: 2.666667
  strategy.lane_change_min_ttc: 6.0
  strategy.lane_change_time_gap: 1.0
  strategy.cost_horizon: 2.0
  strategy.mobility_weight: 1.5
  vehicles.length: 5.0
- demand.ramp_share: 0.5
  demand.drivers.lc_cooperative:
  - 0.3
  - 0.8
  demand.drivers.lc_assertive:
  - 0.733333
  - 0.733333
  demand.drivers.lc_speed_gain:
  - 1.0
  - 1.0
  demand.drivers.sigma:
  - 0.6
  - 1.0
  demand.drivers.speed_factor:
  - 0.85
  - 1.05
  network.geometry.downstream_length: 150.0
  radar.range_noise_std: 0.2
  v2v.delay_steps: 2
  v2v.loss: 0.066667
  strategy.comfortable_decel: 2.666667
  strategy.lane_change_min_ttc: 6.0
  strategy.lane_change_time_gap: 1.0
  strategy.cost_horizon: 2.0
  strategy.mobility_weight: 1.5
  vehicles.length: 5.0
- demand.ramp_share: 0.5
  demand.drivers.lc_cooperative:
  - 0.3
  - 0.8
  demand.drivers.lc_assertive:
  - 0.733333
  - 0.733333
  demand.drivers.lc_speed_gain:
  - 1.0
  - 1.0
  demand.drivers.sigma:
  - 0.6
  - 1.0
  demand.drivers.speed_factor:
  - 0.85
  - 1.05
  network.geometry.downstream_length: 150.0
  radar.range_noise_std: 0.2
  v2v.delay_steps: 5
  v2v.loss: 0.066667
  strategy.comfortable_decel: 2.666667
  strategy.lane_change_min_ttc: 6.0
  strategy.lane_change_time_gap: 1.0
  strategy.cost_horizon: 2.0
  strategy.mobility_weight: 1.5
  vehicles.length: 5.0
- demand.ramp_share: 0.5
  demand.drivers.lc_cooperative:
  - 0.3
  - 0.8
  demand.drivers.lc_assertive:
  - 0.733333
  - 0.733333
  demand.drivers.lc_speed_gain:
  - 1.0
  - 1.0
  demand.drivers.sigma:
  - 0.6
  - 1.0
  demand.drivers.speed_factor:
  - 0.85
  - 1.05
  network.geometry.downstream_length: 150.0
  radar.range_noise_std: 0.2
  v2v.delay_steps: 5
  v2v.loss: 0.066667
  strategy.comfortable_decel: 2.666667
  strategy.lane_change_min_ttc: 6.0
  strategy.lane_change_time_gap: 1.0
  strategy.cost_horizon: 2.0
  strategy.mobility_weight: 1.5
  vehicles.length: 5.000067
- demand.ramp_share: 0.5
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
  - 0.6
  - 1.0
  demand.drivers.speed_factor:
  - 0.85
  - 1.05
  network.geometry.downstream_length: 150.0
  radar.range_noise_std: 0.2
  v2v.delay_steps: 5
  v2v.loss: 0.066667
  strategy.comfortable_decel: 2.666667
  strategy.lane_change_min_ttc: 6.0
  strategy.lane_change_time_gap: 1.0
  strategy.cost_horizon: 2.0
  strategy.mobility_weight: 1.5
  vehicles.length: 5.000067
- demand.ramp_share: 0.5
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
  - 0.6
  - 1.0
  demand.drivers.speed_factor:
  - 0.916667
  - 1.116667
  network.geometry.downstream_length: 150.0
  radar.range_noise_std: 0.2
  v2v.delay_steps: 5
  v2v.loss: 0.066667
  strategy.comfortable_decel: 2.666667
  strategy.lane_change_min_ttc: 6.0
  strategy.lane_change_time_gap: 1.0
  strategy.cost_horizon: 2.0
  strategy.mobility_weight: 1.5
  vehicles.length: 5.000067
- demand.ramp_share: 0.4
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
  - 0.6
  - 1.0
  demand.drivers.speed_factor:
  - 0.916667
  - 1.116667
  network.geometry.downstream_length: 150.0
  radar.range_noise_std: 0.2
  v2v.delay_steps: 5
  v2v.loss: 0.066667
  strategy.comfortable_decel: 2.666667
  strategy.lane_change_min_ttc: 6.0
  strategy.lane_change_time_gap: 1.0
  strategy.cost_horizon: 2.0
  strategy.mobility_weight: 1.5
  vehicles.length: 5.000067
- demand.ramp_share: 0.4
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
  - 0.6
  - 1.0
  demand.drivers.speed_factor:
  - 0.916667
  - 1.116667
  network.geometry.downstream_length: 150.0
  radar.range_noise_std: 0.2
  v2v.delay_steps: 5
  v2v.loss: 0.066667
  strategy.comfortable_decel: 2.666667
  strategy.lane_change_min_ttc: 6.0
  strategy.lane_change_time_gap: 1.0
  strategy.cost_horizon: 2.0
  strategy.mobility_weight: 1.5
  vehicles.length: 5.000067
- demand.ramp_share: 0.4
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
  - 0.6
  - 1.0
  demand.drivers.speed_factor:
  - 0.916667
  - 1.116667
  network.geometry.downstream_length: 150.0
  radar.range_noise_std: 0.2
  v2v.delay_steps: 5
  v2v.loss: 0.066667
  strategy.comfortable_decel: 2.666667
  strategy.lane_change_min_ttc: 3.333333
  strategy.lane_change_time_gap: 1.0
  strategy.cost_horizon: 2.0
  strategy.mobility_weight: 1.5
  vehicles.length: 5.000067
- demand.ramp_share: 0.4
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
  - 0.6
  - 1.0
  demand.drivers.speed_factor:
  - 0.916667
  - 1.116667
  network.geometry.downstream_length: 150.0
  radar.range_noise_std: 0.2
  v2v.delay_steps: 5
  v2v.loss: 0.066667
  strategy.comfortable_decel: 2.666667
  strategy.lane_change_min_ttc: 3.333333
  strategy.lane_change_time_gap: 0.533333
  strategy.cost_horizon: 2.0
  strategy.mobility_weight: 1.5
  vehicles.length: 5.000067
- demand.ramp_share: 0.4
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
  - 0.6
  - 1.0
  demand.drivers.speed_factor:
  - 0.916667
  - 1.116667
  network.geometry.downstream_length: 150.0
  radar.range_noise_std: 0.2
  v2v.delay_steps: 5
  v2v.loss: 0.066667
  strategy.comfortable_decel: 4.0
  strategy.lane_change_min_ttc: 3.333333
  strategy.lane_change_time_gap: 0.533333
  strategy.cost_horizon: 2.0
  strategy.mobility_weight: 1.5
  vehicles.length: 5.000067
- demand.ramp_share: 0.4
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
  - 0.6
  - 1.0
  demand.drivers.speed_factor:
  - 0.916667
  - 1.116667
  network.geometry.downstream_length: 150.0
  radar.range_noise_std: 0.2
  v2v.delay_steps: 5
  v2v.loss: 0.2
  strategy.comfortable_decel: 4.0
  strategy.lane_change_min_ttc: 3.333333
  strategy.lane_change_time_gap: 0.533333
  strategy.cost_horizon: 2.0
  strategy.mobility_weight: 1.5
  vehicles.length: 5.000067
- demand.ramp_share: 0.4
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
  - 0.6
  - 1.0
  demand.drivers.speed_factor:
  - 0.916667
  - 1.116667
  network.geometry.downstream_length: 150.0
  radar.range_noise_std: 0.2
  v2v.delay_steps: 5
  v2v.loss: 0.2
  strategy.comfortable_decel: 4.0
  strategy.lane_change_min_ttc: 3.333333
  strategy.lane_change_time_gap: 0.533333
  strategy.cost_horizon: 2.0
  strategy.mobility_weight: 1.5
  vehicles.length: 5.000067
- demand.ramp_share: 0.4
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
  - 0.6
  - 1.0
  demand.drivers.speed_factor:
  - 0.916667
  - 1.116667
  network.geometry.downstream_length: 150.0
  radar.range_noise_std: 0.2
  v2v.delay_steps: 5
  v2v.loss: 0.2
  strategy.comfortable_decel: 4.0
  strategy.lane_change_min_ttc: 3.333333
  strategy.lane_change_time_gap: 0.533333
  strategy.cost_horizon: 2.0
  strategy.mobility_weight: 0.5
  vehicles.length: 5.000067
- demand.ramp_share: 0.4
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
  - 0.6
  - 1.0
  demand.drivers.speed_factor:
  - 0.916667
  - 1.116667
  network.geometry.downstream_length: 150.0
  radar.range_noise_std: 0.2
  v2v.delay_steps: 5
  v2v.loss: 0.2
  strategy.comfortable_decel: 4.0
  strategy.lane_change_min_ttc: 3.333333
  strategy.lane_change_time_gap: 0.533333
  strategy.cost_horizon: 1.0
  strategy.mobility_weight: 0.5
  vehicles.length: 5.000067
