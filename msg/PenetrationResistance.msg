# Cone penetration resistance: force over the cone's projected area.
Header header
float64 force_n              # force on the cone along its axis [N]
float64 projected_area_m2    # cone base area [m^2] (3.33e-4 HP, 1e-4 VP measured, 3.85e-3 VP simulated)
float64 resistance_pa        # force_n / projected_area_m2 [Pa]
float64 depth_m              # cone depth below the surface [m]
float64 displacement_m       # HP: cart position along the bin; VP: push depth [m]
bool valid                   # false: saturated or NaN sample, do not use
