# The inputs the paper does not give, with the plausible range `rampgame sensitivity` varies each over
# (docs/fidelity.md, "What decides the gains"). What Table 3 gives stays fixed: initial speeds, distances to the
# merge point, the 5 m gap, 1 s headway, -5..3 m/s^2, 20 m/s, the 89 m zone, 0.02 s, 30 minutes.
# A factor sets `key` to a value in [low, high]; for a driver range (`width` given) the value is the range's
# centre: the drivers draw from [value - width/2, value + width/2]. `integer`: rounded to the nearest integer.
factors:
  - key: demand.ramp_share
    low: 0.35
    high: 0.50
    why: "the paper gives the total demand only; 0.35-0.45 were the calibration's candidates (0.45 chosen)"
  - key: demand.drivers.lc_cooperative
    low: 0.45
    high: 0.75
    width: 0.5
    why: "the calibration's range is 0.5-1.0 (centre 0.75, the highest a range this wide can have); SUMO's default is 1"
  - key: demand.drivers.lc_assertive
    low: 0.2
    high: 1.0
    width: 0.0
    why: "calibrated 0.3; SUMO's default 1"
  - key: demand.drivers.lc_speed_gain
    low: 0.5
    high: 2.0
    width: 0.0
    why: "left at SUMO's default 1; half to twice the eagerness to overtake"
  - key: demand.drivers.sigma
    low: 0.5
    high: 0.8
    width: 0.4
    why: "calibrated 0.5-0.9 (centre 0.7); SUMO's default 0.5"
  - key: demand.drivers.speed_factor
    low: 0.95
    high: 1.05
    width: 0.2
    why: "0.9-1.1 (centre 1); SUMO's default spread around 1 is 0.1"
  - key: network.geometry.downstream_length
    low: 150.0
    high: 600.0
    why: "the paper's network downstream of the zone is not given (300 m here)"
  - key: radar.range_noise_std
    low: 0.0
    high: 0.6
    why: "0.2 m here; 0 (ideal) to three times it (the degraded campaign)"
  - key: v2v.delay_steps
    low: 1
    high: 5
    integer: true
    why: "1 step (20 ms) here; DSRC/C-V2X latencies of 20-100 ms"
  - key: v2v.loss
    low: 0.0
    high: 0.2
    why: "none here; 20 % packet loss in the degraded campaign"
  - key: strategy.comfortable_decel
    low: 2.0
    high: 4.0
    why: "3 m/s^2 here; comfortable braking is 2-4 m/s^2 in the car-following literature, Table 3 only bounds it at 5"
  - key: strategy.lane_change_min_ttc
    low: 2.0
    high: 6.0
    why: "4 s here (docs/algorithm.md #14); the paper gives no gap-acceptance TTC"
  - key: strategy.lane_change_time_gap
    low: 0.3
    high: 1.0
    why: "0.5 s here (docs/algorithm.md #14)"
  - key: strategy.cost_horizon
    low: 0.5
    high: 2.0
    why: "1 s here, the horizon of Eq. 3-8's predictions (docs/algorithm.md #6); the paper says one step"
  - key: strategy.mobility_weight
    low: 0.5
    high: 2.0
    why: "the paper sums Eq. 7-8's terms with unit weights; half to twice the weight of mobility against safety"
  - key: vehicles.length
    low: 5.0
    high: 5.0001
    why: "a placebo (a tenth of a millimetre): what changing any input does to a run by the traffic's own chaos"
    placebo: true
