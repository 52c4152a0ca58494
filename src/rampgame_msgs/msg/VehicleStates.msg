# Ground-truth states of a set of vehicles at one lockstep step, as parallel arrays
# (index i of every array describes the same vehicle). Published by sumo_bridge on
# /legacy_states (vehicles driven by SUMO) and /cav_states (each CAV's own odometry).
#
# Frames: "merge" is a one-dimensional frame along the travel direction whose origin is
# the merge point (where the on-ramp lane meets the mainline, start of the merging zone);
# s < 0 upstream, s > 0 downstream. x/y/heading are SUMO's network frame ("map").

std_msgs/Header header          # stamp = simulation time of this step; frame_id = "merge"
uint64 step                     # lockstep step id k (step 0 is the state after loading)

string[] id                     # SUMO vehicle id (also the radar track id and the V2V address)
uint8[] origin                  # ORIGIN_* below: where the vehicle entered the study section
int8[] lane                     # logical lane: LANE_RAMP, or 0..n-1 mainline lanes counted from the right
float64[] s                     # m, position of the vehicle's front bumper in the merge frame
float64[] speed                 # m/s, longitudinal speed (>= 0)
float64[] acceleration          # m/s^2, longitudinal acceleration during the last step
float64[] length                # m, vehicle length
float64[] x                     # m, front bumper, map frame
float64[] y                     # m, front bumper, map frame
float64[] heading               # rad, map frame, counter-clockwise from +x
bool[] controlled               # true while a CAV agent's command drives it; false when SUMO drives it

uint8 ORIGIN_MAINLINE = 0
uint8 ORIGIN_RAMP = 1
int8 LANE_RAMP = -1             # on-ramp or acceleration lane (the merging zone)
