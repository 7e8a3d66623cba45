# SPDX-License-Identifier: MIT
# HP with the sensor through the 0.5 m bed, the active region from 0.34 m behind the cone tip
# (the HP body and its shank) to 0.12 m ahead of it.
twin:
  scene_file: region_scene.yaml
  tool: hp
  measured_meshes: [../../../../config/tools/hp_cone.stl]
  other_meshes: [../../../../config/tools/hp_body.stl]
  bed_cache_dir: /tmp/soilbin_twin_beds
  box_start_bin_x_m: 1.0
  tool_start_box_x_m: 0.02
  tool_end_margin_m: 0.05
  tool_depth_override_m: 0.065
  output_period_s: 0.01
  place_sensor: true
  active_region:
    ahead_m: 0.12
    behind_m: 0.34
    half_width_m: 0.06
    below_m: 0.04
    wake_margin_m: 0.01
    refreeze_below_speed_mps: 0.01
