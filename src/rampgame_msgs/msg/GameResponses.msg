# V2V responses to invitations, one entry per (sender, recipient) pair, as parallel arrays,
# on /v2v/responses. Answering at all is what classifies the sender as a CAV (paper, module 3).

std_msgs/Header header          # stamp = simulation time of the sending step
uint64 step                     # step id at which the responses were sent

string[] sender                 # responding CAV's vehicle id
string[] recipient              # the inviter's vehicle id
uint64[] invitation_step        # step id of the invitation being answered
float64[] s                     # m, sender's front bumper in the merge frame
float64[] speed                 # m/s
float64[] acceleration          # m/s^2
float64[] length                # m
uint8[] origin                  # sender's VehicleStates.ORIGIN_*
int8[] lane                     # sender's logical lane (VehicleStates.lane)
float64[] cost_lead             # sender's cost of leading the recipient, NaN if unknown
float64[] cost_follow           # sender's cost of following the recipient, NaN if unknown
