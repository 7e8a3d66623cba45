# State of the soil-bin cart (bin frame, REP-103: x along the bin from the start of the
# measuring section, z up, z = 0 at the soil surface).
Header header
float64 position_m          # cart (tool) position along the bin [m]
float64 velocity_mps        # speed along +x [m/s]
float64 tool_depth_m        # tool depth below the surface [m]
float64 vp_depth_m          # vertical penetrometer cone depth [m] (0 when not pushing)
string tool                 # hp, sweep, hp_sweep, vp
int64 encoder_ticks         # raw horizontal encoder
int64 vertical_encoder_ticks
uint8 phase                 # PHASE_*
uint8 PHASE_IDLE=0
uint8 PHASE_RUNNING=1
uint8 PHASE_STOPPING=2
uint8 PHASE_STOPPED=3
string stop_reason          # none, end_of_section, stop_command, estop, heartbeat_lost, fault
bool limit_start
bool limit_end
bool estop
int32 pass_id
int8 vp_point               # -1 outside a vertical push
