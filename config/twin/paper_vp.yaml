# SPDX-License-Identifier: MIT
# The vertical penetrometer at the five points of the pass (0.5 m apart) on the paper's
# bed, the simulation's 38.5 cm² cone at the paper's 0.02 m/s.
twin:
  scene_file: paper_scene.yaml
  tool: vp
  measured_meshes: [../tools/vp_cone.stl]
  other_meshes: [../tools/vp_rod.stl]
  box_start_bin_x_m: 0.0
  output_period_s: 0.01
  vp_push_speed_mps: 0.02
  vp_wall_margin_m: 0.1
