# All games played by the CAVs of one agent host at step k, on /game_decisions (sparse).

std_msgs/Header header          # stamp = simulation time of step k
uint64 step                     # step id k
GameDecision[] decisions
