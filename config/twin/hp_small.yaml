# SPDX-License-Identifier: MIT
# Twin of a horizontal-penetrometer pass on the small bed: the part of the pass between
# bin x = 1.34 and 1.56 m (the box spans 1.32 .. 1.64 m), sensor in the middle at 1.48 m.
twin:
  scene_file: small_scene.yaml
  tool: hp
  measured_meshes: [../tools/hp_cone.stl]       # the cone's force is the CPR signal
  other_meshes: [../tools/hp_body.stl]          # rod and tine: they load the soil, not the gauge
  box_start_bin_x_m: 1.32
  tool_start_box_x_m: 0.02
  tool_end_margin_m: 0.08
  tool_depth_override_m: 0.09                   # the small bed is 0.15 m deep
  output_period_s: 0.01
  place_sensor: true
