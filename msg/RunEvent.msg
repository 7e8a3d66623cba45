# Start, end and marks of a pass.
Header header
uint8 type
uint8 START=0
uint8 END=1
uint8 MARK=2
int32 pass_id
string tool                  # hp, sweep, hp_sweep, vp
float64 speed_mps
float64 distance_m
float64 depth_m
string reason                # END: end_of_section, stop_command, estop, heartbeat_lost; MARK: label
