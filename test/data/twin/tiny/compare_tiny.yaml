# SPDX-License-Identifier: MIT
# Windows of the tiny set: the tools cross bin x 1.18 .. 1.29 m, the VP pushes to 0.05 m.
compare:
  pass:
    start_m: 1.19
    ramp_end_m: 1.21
    end_wall_start_m: 1.27
    end_m: 1.29
    bin_width_m: 0.025
    grid_step_m: 0.005
  vertical:
    depth_min_m: 0.01
    depth_max_m: 0.045
    grid_step_m: 0.0025
    band_edges_m: [0.01, 0.025, 0.045]
  noise:
    min_replicates: 3
    # Six beds estimate a covariance of rank 5 for 25 components: shrink it strongly towards
    # its diagonal, or the directions the replicates do not span get almost no variance and
    # a baseline bed's luck reads as an effect.
    covariance_shrinkage: 0.7
