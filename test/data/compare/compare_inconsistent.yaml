# SPDX-License-Identifier: MIT
compare:
  pass: {ramp_end_m: 2.5, end_wall_start_m: 2.0}
  vertical: {band_edges_m: [0.02, 0.30, 0.20]}
