# SPDX-License-Identifier: MIT
# Comparison windows for the small-bed HP scenario (config/twin/hp_small.yaml): the twin
# covers bin x = 1.34 .. 1.56 m, so the ramp, steady and end-wall windows lie inside it.
compare:
  pass:
    start_m: 1.34
    ramp_end_m: 1.40
    end_wall_start_m: 1.52
    end_m: 1.56
    bin_width_m: 0.05
    grid_step_m: 0.005
