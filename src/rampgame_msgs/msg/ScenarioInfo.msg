# The scenario geometry every agent needs, latched (transient local) on /scenario.

std_msgs/Header header          # stamp = simulation time at start; frame_id = "merge"
float64 merge_zone_length       # m, length of the merging zone (acceleration lane), from s = 0
float64 ramp_entry_s            # m, s at which ramp vehicles enter (negative)
float64 mainline_entry_s        # m, s at which mainline vehicles enter (negative)
float64 exit_s                  # m, s at which vehicles leave the study section
int8 mainline_lanes             # number of mainline lanes (logical lanes 0..n-1)
float64 speed_limit             # m/s
float64 step_length             # s
uint32 seed                     # scenario seed
string human_vehicle            # the vehicle a person drives through /driver_input, or empty
string network_file            # the SUMO network the run loaded (absolute path; the live view draws its road)
