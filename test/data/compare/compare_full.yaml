# SPDX-License-Identifier: MIT
compare:
  hp_cone_area_m2: 3.0e-4
  vp_cone_area_m2: 2.0e-4
  table4_average: paper_rows
  pass: {start_m: 0.1, ramp_end_m: 0.6, end_wall_start_m: 2.2, end_m: 2.9, bin_width_m: 0.4, grid_step_m: 0.01}
  vertical: {depth_min_m: 0.05, depth_max_m: 0.35, grid_step_m: 0.01, band_edges_m: [0.05, 0.15, 0.25, 0.35]}
  trajectory: {motion_threshold_m: 0.01, grid_step_m: 0.01}
  noise: {min_replicates: 4, min_sigma: 0.01, measurement_variance_ratio: 0.5, covariance_shrinkage: 0.1}
  attribution: {significance_sigma: 2.5, degenerate_cosine: 0.95, min_fingerprint_chi2: 2.0}
