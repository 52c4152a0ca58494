# Harder layout: a 45 m merging zone (half the paper's 89 m). Use with rampgame --config.
network:
  geometry:
    merge_zone_length: 45.0
