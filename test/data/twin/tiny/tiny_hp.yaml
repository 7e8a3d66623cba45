# SPDX-License-Identifier: MIT
twin:
  scene_file: tiny_scene.yaml
  tool: hp
  measured_meshes: [../../../../config/tools/hp_cone.stl]
  other_meshes: [../../../../config/tools/hp_body.stl]
  bed_cache_dir: /tmp/soilbin_twin_beds
  box_start_bin_x_m: 1.16
  tool_start_box_x_m: 0.02
  tool_end_margin_m: 0.05
  tool_depth_override_m: 0.065
  output_period_s: 0.01
  place_sensor: true
