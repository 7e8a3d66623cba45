# SPDX-License-Identifier: MIT
# 0.1 m/s: faster than the quasi-static 0.05 m/s of the small set (README "VP push speed"):
# the truth model and the twin push alike, so the loop's test does not depend on it.
twin:
  scene_file: tiny_scene.yaml
  tool: vp
  measured_meshes: [../../../../config/tools/vp_cone.stl]
  other_meshes: [../../../../config/tools/vp_rod.stl]
  box_start_bin_x_m: 1.16
  output_period_s: 0.01
  vp_push_speed_mps: 0.1
  vp_max_depth_m: 0.05
  vp_wall_margin_m: 0.05
