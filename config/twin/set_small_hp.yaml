# SPDX-License-Identifier: MIT
# HP with the buried sensor on the small diagnosis bed: the box spans bin x 1.14 .. 1.38 m,
# the cone travels 1.16 .. 1.32 m at 0.075 m depth, the sensor sits at bin x 1.26 m.
twin:
  scene_file: set_small_scene.yaml
  tool: hp
  measured_meshes: [../tools/hp_cone.stl]
  other_meshes: [../tools/hp_body.stl]
  box_start_bin_x_m: 1.14
  tool_start_box_x_m: 0.02
  tool_end_margin_m: 0.06
  tool_depth_override_m: 0.075
  output_period_s: 0.002   # the sensor pose for the virtual bin's IMU (150 Hz) needs finer rows than the forces
  place_sensor: true
