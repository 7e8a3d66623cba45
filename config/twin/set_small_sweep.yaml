# SPDX-License-Identifier: MIT
# Sweep on the small diagnosis bed: the 0.08 m span variant of the paper's sweep
# (config/tools/sweep_small.stl; the 0.3 m blade needs the paper's bed) at 0.05 m depth,
# same box placement and cart motion as set_small_hp.yaml.
twin:
  scene_file: set_small_scene.yaml
  tool: sweep
  measured_meshes: [../tools/sweep_small.stl]
  box_start_bin_x_m: 1.14
  tool_start_box_x_m: 0.02
  tool_end_margin_m: 0.06
  tool_depth_override_m: 0.05
  output_period_s: 0.01
  place_sensor: false
