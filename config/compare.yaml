# SPDX-License-Identifier: MIT
# Comparison of the twin with a measurement (soilbin_twin::compare::CompareConfig).
# Every key is optional; the values below are the defaults.
compare:
  hp_cone_area_m2: 3.33e-4         # projected HP cone area [m²] (paper 2.2: 3.33 cm²), 1e-6..0.1
  vp_cone_area_m2: 1.0e-4          # projected VP cone area [m²] (1 cm², config/daq.yaml), 1e-6..0.1
  table4_average: mean_of_metrics  # mean_of_metrics | paper_rows (paper's arithmetic: metrics and max)
  pass:                            # HP cone / sweep position x along the bin [m], -10..100
    start_m: 0.0                   # first position compared
    ramp_end_m: 0.5                # ramp [start, ramp_end): force builds up
    end_wall_start_m: 2.0          # steady [ramp_end, end_wall_start): paper's steady-state mean
    end_m: 3.0                     # end wall [end_wall_start, end]: rise before the wall
    bin_width_m: 0.5               # fixed displacement bins over [start, end] [m], 0.01..10
    grid_step_m: 0.005             # resampling step for curve (L2) errors [m], 1e-4..1
  vertical:
    depth_min_m: 0.02              # shallowest depth compared [m], 0..5
    depth_max_m: 0.40              # deepest depth compared [m], 0..5
    grid_step_m: 0.005             # common depth grid [m], 1e-4..0.5
    band_edges_m: [0.02, 0.10, 0.20, 0.30, 0.40]   # depth bands [m], increasing, inside the range
  trajectory:
    motion_threshold_m: 0.005      # sensor counts as moving beyond this displacement [m], 1e-5..0.5
    grid_step_m: 0.005             # common HP-position grid for the phases [m], 1e-4..0.5
  noise:
    min_replicates: 3              # replicate baseline runs (other bed seeds) needed, 2..1000
    min_sigma: 0.005               # floor on each component's seed-to-seed std (relative), 1e-9..10
    covariance_shrinkage: 0.3      # replicate covariance shrunk towards its diagonal, 0..1
    measurement_variance_ratio: 1.0  # measured bed's variance / twin's (residual cov = (1+ratio) x replicates'), 0..100
  attribution:
    significance_sigma: 3.0        # significance in standard deviations, 0.5..10
    degenerate_cosine: 0.98        # |cos| of whitened fingerprints above this = ambiguous, [0.5, 1)
    min_fingerprint_chi2: 1.0      # a fingerprint weaker than this (whitened norm²) is not detectable
