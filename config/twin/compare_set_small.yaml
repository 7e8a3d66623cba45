# SPDX-License-Identifier: MIT
# Comparison windows of the small diagnosis set (config/twin/pass_set_small.yaml): the tools
# cross bin x 1.16 .. 1.32 m, the VP pushes to 0.08 m (compared to 0.075 m: the last sample lies just above the push depth).
compare:
  pass:
    start_m: 1.17
    ramp_end_m: 1.20
    end_wall_start_m: 1.29
    end_m: 1.32
    bin_width_m: 0.03
    grid_step_m: 0.005
  vertical:
    depth_min_m: 0.01
    depth_max_m: 0.075
    grid_step_m: 0.0025
    band_edges_m: [0.01, 0.03, 0.055, 0.075]
  noise:
    min_replicates: 3
    # Five beds estimate a covariance of rank 4 for about 30 components: shrink it strongly
    # towards its diagonal (see test/data/twin/tiny/compare_tiny.yaml).
    covariance_shrinkage: 0.7
