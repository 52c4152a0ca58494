# A person's driving input for the one human-driven vehicle, on /driver_input (from the teleop
# node). The bridge holds the acceleration until the next input and performs a lane change once.
# To the CAVs this vehicle is a legacy vehicle: it has no radio and never answers invitations.

std_msgs/Header header          # stamp = wall time of the key press
string vehicle_id               # the human-driven vehicle (scenario.bridge.human_vehicle)
float64 acceleration            # m/s^2, held; the bridge clamps it to [-decel, accel]
int8 lane_change                # LANE_* below: a one-off request

int8 LANE_KEEP = 0
int8 LANE_LEFT = 1              # towards the higher logical lane (from the acceleration lane onto the mainline)
int8 LANE_RIGHT = -1
