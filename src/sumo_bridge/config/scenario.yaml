# Every scenario parameter of the sumo_bridge node with its default (see docs/scenario.md).
# Pass with --ros-args --params-file; plain nested YAML of the same keys works for rampgame --config.
/**:
  ros__parameters:
    scenario.network.geometry.mainline_lanes: 2
    scenario.network.geometry.merge_zone_length: 89.0
    scenario.network.geometry.ramp_length: 250.0
    scenario.network.geometry.mainline_upstream_length: 280.0
    scenario.network.geometry.downstream_length: 300.0
    scenario.network.geometry.speed_limit: 20.0
    scenario.network.net_file: ''
    scenario.network.ramp_edges:
    - ramp_in
    - merge_zone
    - mainline_out
    scenario.network.mainline_edges:
    - mainline_in
    - merge_zone
    - mainline_out
    scenario.network.merge_edge: merge_zone
    scenario.demand.flow_veh_per_h: 3400.0
    scenario.demand.duration: 1800.0
    scenario.demand.ramp_share: 0.45
    scenario.demand.penetration: 0.0
    scenario.demand.seed: 1
    scenario.demand.ramp_depart_speed: 15.0
    scenario.demand.mainline_depart_speed: 20.0
    scenario.demand.adaptive_depart_speed: false
    scenario.demand.driver_types: 20
    scenario.demand.drivers.speed_factor:
    - 0.9
    - 1.1
    scenario.demand.drivers.sigma:
    - 0.5
    - 0.9
    scenario.demand.drivers.lc_cooperative:
    - 0.5
    - 1.0
    scenario.demand.drivers.lc_assertive:
    - 0.3
    - 0.3
    scenario.demand.drivers.lc_impatience:
    - 0.0
    - 0.0
    scenario.demand.drivers.lc_speed_gain:
    - 1.0
    - 1.0
    scenario.demand.drivers.lc_strategic:
    - 1.0
    - 1.0
    scenario.vehicles.accel: 3.0
    scenario.vehicles.decel: 5.0
    scenario.vehicles.emergency_decel: 9.0
    scenario.vehicles.tau: 1.0
    scenario.vehicles.min_gap: 5.0
    scenario.vehicles.max_speed: 20.0
    scenario.vehicles.length: 5.0
    scenario.vehicles.emission_class: HBEFA4/PC_petrol_Euro-4
    scenario.radar.front_range: 150.0
    scenario.radar.rear_range: 100.0
    scenario.radar.lanes_covered: 1
    scenario.radar.range_noise_std: 0.2
    scenario.radar.range_rate_noise_std: 0.1
    scenario.radar.detection_probability: 0.99
    scenario.v2v.range: 300.0
    scenario.v2v.delay_steps: 1
    scenario.v2v.loss: 0.0
    scenario.bridge.step_length: 0.02
    scenario.bridge.command_timeout: 10.0
    scenario.bridge.realtime: false
    scenario.bridge.gui: false
    scenario.bridge.end_time: 0.0
    scenario.bridge.max_time: 7200.0
    scenario.bridge.human_vehicle: ''
    scenario.bridge.humans_yield_to_cavs: true
