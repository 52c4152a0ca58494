# The lockstep tick, on /step: sumo_bridge publishes it after the states and radar of step k.
# An agent computes step k when it holds this message, its state, its radar slice and every
# V2V message listed here for it.

std_msgs/Header header          # stamp = simulation time of step k
uint64 step                     # step id k
float64 sim_time                # s, simulation time of step k
float64 step_length             # s, simulation step length (0.02 by default)

string[] active_cavs            # CAVs whose command for step k the bridge waits for
string[] entered                # CAVs that entered the network since step k-1
string[] left                   # CAVs that left since step k-1 (their agents may be destroyed)

# V2V messages delivered to their recipients at step k (after the channel's delay, range and loss)
string[] v2v_recipient
string[] v2v_sender
uint8[] v2v_kind                # CavCommands.V2V_*
uint64[] v2v_sent_step          # step id at which the message was sent
