# V2V invitations, one entry per (sender, recipient) pair, as parallel arrays. Each agent host
# publishes its CAVs' invitations of one step on /v2v/invitations. An invitation asks a
# radar-detected vehicle to play the merging game; a CAV answers with GameResponses, a legacy
# vehicle never answers. It carries the sender's state and its costs for the pair's game so
# that a cooperative game (paper, Eq. 10) can be solved on both sides.

std_msgs/Header header          # stamp = simulation time of the sending step
uint64 step                     # step id at which the invitations were sent

string[] sender                 # sending CAV's vehicle id
string[] recipient              # addressed vehicle id (a radar track id)
float64[] s                     # m, sender's front bumper in the merge frame
float64[] speed                 # m/s, sender's speed
float64[] acceleration          # m/s^2, sender's current acceleration
float64[] length                # m, sender's length
uint8[] origin                  # sender's VehicleStates.ORIGIN_*
int8[] lane                     # sender's logical lane (VehicleStates.lane)
float64[] cost_lead             # sender's cost of being the leader against the recipient (Eq. 7/8), NaN if unknown
float64[] cost_follow           # sender's cost of being the follower against the recipient, NaN if unknown
