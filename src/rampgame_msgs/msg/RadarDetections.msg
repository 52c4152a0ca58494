# Simulated radar returns of every active CAV at one lockstep step, as parallel arrays.
# CAV c's returns are detections [first[c], first[c] + count[c]) of the detection arrays.
# Published by sumo_bridge on /radar; each agent reads only the slice of its own vehicle.
# Values are noisy measurements (see docs/scenario.md, radar model), not ground truth.

std_msgs/Header header          # stamp = simulation time of this step; frame_id = "merge"
uint64 step                     # lockstep step id k

string[] cav_id                 # the CAV that owns the sensor
uint32[] first                  # index of its first detection in the arrays below
uint32[] count                  # number of its detections

string[] track_id               # detected vehicle's id (the simulator's track id, V2V addressee)
uint8[] sensor                  # SENSOR_* below
int8[] lane                     # logical lane of the detected vehicle (see VehicleStates.lane)
float64[] distance              # m, signed longitudinal distance in the merge frame,
                                #   detected front bumper minus ego front bumper (> 0: ahead)
float64[] range_rate            # m/s, d(distance)/dt = detected speed minus ego speed
float64[] length                # m, detected vehicle's length (estimated by the sensor)

uint8 SENSOR_FRONT = 0
uint8 SENSOR_REAR = 1
