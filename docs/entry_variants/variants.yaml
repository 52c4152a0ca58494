variants:
- {}
- demand.adaptive_depart_speed: true
- network.geometry.ramp_length: 1750.0
  network.geometry.mainline_upstream_length: 1780.0
