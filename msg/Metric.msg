# One comparison metric between measurement and twin.
string name                  # e.g. hp_cpr_rel_error
float64 measured
float64 simulated
float64 error
string unit                  # unit of measured/simulated (error unit in the name, e.g. _pct)
string window                # where it applies: whole, ramp, steady, end_wall, depth band ...
