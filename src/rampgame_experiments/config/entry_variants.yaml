# Where the entry queue stands (docs/fidelity.md, "The entry wait"): `rampgame sweep --variants` with this file runs
# each cell three ways, side by side in one table of the report.
#   0: the default: fixed departure speeds (15 / 20 m/s); SUMO holds a vehicle back, off the network, until it can
#      enter at that speed, and the paper's VMT / VHT leaves that wait out (results.csv's *_with_entry_wait columns
#      count it in);
#   1: Table 3's "initial speed (adaptive to traffic)" as SUMO's departSpeed="max": the highest speed that is safe
#      behind the traffic ahead, up to the vehicle's desired speed; the queue enters the network;
#   2: the ramp and the mainline entry 1,500 m longer than the paper's 250 / 280 m, so that the queue forms on the
#      network, inside VHT (a 230 s wait at the congested ramp's 0.42 veh/s is about 100 vehicles, 750 m at SUMO's
#      jam spacing of 7.5 m); every vehicle's VMT and VHT then include 1,500 m more road.
variants:
  - {}
  - {demand.adaptive_depart_speed: true}
  - {network.geometry.ramp_length: 1750.0, network.geometry.mainline_upstream_length: 1780.0}
