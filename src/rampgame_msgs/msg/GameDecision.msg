# One two-player game as the ego CAV played it at one step (paper, Tables 1-2, Eq. 9-10).

string ego                      # ego vehicle id
string competitor               # competitor vehicle id
uint8 game_type                 # GAME_* below
uint8 role                      # role chosen for the ego: CavCommands.ROLE_LEADER or ROLE_FOLLOWER
float64 ego_cost_lead           # ego's cost of leading (Eq. 7 or 8)
float64 ego_cost_follow         # ego's cost of following
float64 competitor_cost_lead    # competitor's shared cost of leading (cooperative only, else NaN)
float64 competitor_cost_follow  # competitor's shared cost of following (cooperative only, else NaN)
float64 acceleration_lead       # m/s^2, ego acceleration if it leads
float64 acceleration_follow     # m/s^2, ego acceleration if it follows

uint8 GAME_NON_COOPERATIVE = 0  # against a legacy vehicle (Table 1)
uint8 GAME_COOPERATIVE = 1      # between two CAVs (Table 2)
