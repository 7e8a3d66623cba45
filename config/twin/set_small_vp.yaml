# SPDX-License-Identifier: MIT
# Vertical penetrometer on the small diagnosis bed: the VP point of the measured pass inside
# the box (bin x 1.25 m of the five 0.5 m apart) pushed to 0.08 m with the simulation's
# 38.5 cm² cone (paper 2.9). Push speed 0.05 m/s instead of the paper's 0.02 m/s: the check
# bench/twin/vp_push_speed.sh (README "VP push speed") shows the resistance unchanged in
# every depth band at 0.05 m/s (within 8 %, below the bed-to-bed scatter); at 0.1 m/s the
# top 3 cm read 32 % low, so 0.1 m/s is not used.
twin:
  scene_file: set_small_scene.yaml
  tool: vp
  measured_meshes: [../tools/vp_cone.stl]
  other_meshes: [../tools/vp_rod.stl]
  box_start_bin_x_m: 1.14
  output_period_s: 0.01
  vp_push_speed_mps: 0.05
  vp_max_depth_m: 0.08
  vp_wall_margin_m: 0.05
  vp_cone_area_m2: 3.85e-3
  vp_record_cone_area_m2: 1.0e-4
