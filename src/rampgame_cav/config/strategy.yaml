# Parameters of the game-theory merging strategy (rampgame_cav.strategy.StrategyConfig).
# Defaults: the paper's Table 3, and docs/algorithm.md for what the paper leaves open.
/**:
  ros__parameters:
    strategy:
      desired_speed: 20.0
      accel_min: -5.0
      accel_max: 3.0
      time_gap: 1.0
      min_gap: 5.0
      consensus_k: 0.5
      consensus_gamma: 2.5
      speed_gain: 0.5
      track_coast_steps: 25
      conflict_horizon: 2.0
      safe_distance: 5.0
      safe_distance_time_gap: 1.0
      conflict_include_lengths: true
      headway_threshold: 3.0
      cost_horizon: 1.0
      speed_floor: 1.0
      d2e_mode: "predicted"
      legacy_competitor_model: "complementary"
      eco_weight: 0.0
      mobility_weight: 1.0
      lane_change_min_gap: 5.0
      lane_change_time_gap: 0.5
      lane_change_min_ttc: 4.0
      lane_change_confirm_steps: 5
      lane_change_cooldown_steps: 50
      zone_end_margin: 2.0
      comfortable_decel: 3.0
      zone_end_liveness: true
      zone_end_standoff: true
      zone_end_takeover: true
      identification_timeout_steps: 5
      cooperative_info_max_age_steps: 10
