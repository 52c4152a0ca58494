# Progress and health counters of the running scenario, on /run_status at step 0, whenever one of
# them changes, and once more with finished = true at the end of the run.

std_msgs/Header header          # stamp = simulation time of step k
uint64 step                     # step id k
uint32 vehicles_in_network
uint32 cavs_controlled          # CAVs driven by an agent's command in the last step
uint32 collisions               # SUMO-detected collisions so far
uint32 fallback_steps           # CAV-steps handed back to SUMO because a command was missing
uint32 orphaned_cavs            # CAVs in the network whose host went silent (SUMO drives them)
uint32 rejected_commands        # commands rejected so far (NaN/inf, unknown or foreign id, stale step)
uint32 clamped_commands         # accelerations clamped to the allowed range so far
bool finished                   # true on the last message of the run
