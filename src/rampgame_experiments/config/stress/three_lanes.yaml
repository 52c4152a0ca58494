# Harder layout: three mainline lanes and a 60 m merging zone.
network:
  geometry:
    mainline_lanes: 3
    merge_zone_length: 60.0
