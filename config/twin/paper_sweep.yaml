# SPDX-License-Identifier: MIT
# The paper's 0.3 m sweep on the paper's bed at the pass's depth (0.25 m).
twin:
  scene_file: paper_scene.yaml
  tool: sweep
  measured_meshes: [../tools/sweep.stl]
  box_start_bin_x_m: 0.0
  tool_start_box_x_m: 0.1
  tool_end_margin_m: 0.1
  output_period_s: 0.01
  place_sensor: false
