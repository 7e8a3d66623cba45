# SPDX-License-Identifier: MIT
# An HP scenario on the LIGGGHTS test scene (liggghts_deck_test): cone and body 30 mm deep,
# without the buried sensor (the LIGGGHTS deck has none).
twin:
  scene_file: deck_scene.yaml
  tool: hp
  measured_meshes: [../../../../config/tools/hp_cone.stl]
  other_meshes: [../../../../config/tools/hp_body.stl]
  box_start_bin_x_m: 0.1
  tool_start_box_x_m: 0.02
  tool_end_margin_m: 0.03
  tool_depth_override_m: 0.03
  output_period_s: 0.01
  place_sensor: false
