# SPDX-License-Identifier: MIT
# HP with the buried sensor on the paper's bed: the box is the 3 m measuring section, the
# cone at the pass's depth (0.25 m), the sensor 0.2 m deep at bin x 1.5 m.
twin:
  scene_file: paper_scene.yaml
  tool: hp
  measured_meshes: [../tools/hp_cone.stl]
  other_meshes: [../tools/hp_body.stl]
  box_start_bin_x_m: 0.0
  tool_start_box_x_m: 0.03
  tool_end_margin_m: 0.1
  output_period_s: 0.01
  place_sensor: true
