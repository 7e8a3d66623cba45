# SPDX-License-Identifier: MIT
# deck_hp.yaml on deck_scene_liggghts_model.yaml, the HP stopping 50 mm before the far wall (at
# 30 mm our engine's bed of seed 1004 blows up between the cone and the wall, EPSD rolling).
twin:
  scene_file: deck_scene_liggghts_model.yaml
  tool: hp
  measured_meshes: [../../../../config/tools/hp_cone.stl]
  other_meshes: [../../../../config/tools/hp_body.stl]
  box_start_bin_x_m: 0.1
  tool_start_box_x_m: 0.02
  tool_end_margin_m: 0.05
  tool_depth_override_m: 0.03
  output_period_s: 0.01
  place_sensor: false
