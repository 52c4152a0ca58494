# Commands for step k from one agent host (a fleet process or a single agent), as parallel
# arrays, on /cav_commands. The bridge applies each acceleration for exactly the next
# simulation step. Entries also declare the V2V messages the agent sent at step k, so the
# bridge can tell each recipient what it must wait for at the step the message is due.

std_msgs/Header header          # stamp = simulation time of step k
uint64 step                     # step id k these commands answer
string host                     # fully qualified node name of the sending host; the bridge leases a
                                # CAV to the host that commands it and rejects others' commands for it
uint32 partition_index          # a fleet hosts the CAVs v with partition_of(v, partition_count) ==
uint32 partition_count          # partition_index (sumo_bridge.protocol); 0: only the CAVs it names

string[] vehicle_id             # commanded CAV
float64[] acceleration          # m/s^2, held during the next step (the bridge clamps to [-5, 3])
int8[] target_lane              # logical lane to change into, or NO_LANE_CHANGE
uint8[] role                    # ROLE_* below, the CAV's current role (for logs and live view)
int8[] signal_lane              # logical lane the CAV signals it wants (blinker) without changing
                                # into it yet, or NO_LANE_CHANGE; may be left empty (no signals)

# V2V declared as sent at step k (one entry per message)
string[] v2v_sender
string[] v2v_recipient
uint8[] v2v_kind                # V2V_INVITATION or V2V_RESPONSE

string[] game_ego               # the games the commanded CAVs played at step k, one entry per game: the
string[] game_competitor        # ego (a commanded CAV), its competitor and the game's type
uint8[] game_type               # (GameDecision.GAME_*); for the live view, so that every run keeps them

int8 NO_LANE_CHANGE = -128
uint8 ROLE_FREE = 0
uint8 ROLE_LEADER = 1
uint8 ROLE_FOLLOWER = 2
uint8 V2V_INVITATION = 0
uint8 V2V_RESPONSE = 1
