# Radar noise three times the default (range 0.2 -> 0.6 m, range rate 0.1 -> 0.3 m/s).
radar:
  range_noise_std: 0.6
  range_rate_noise_std: 0.3
