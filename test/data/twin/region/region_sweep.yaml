# SPDX-License-Identifier: MIT
# The small sweep through the 0.5 m bed, the active region from 0.12 m behind its tip to
# 0.2 m ahead of it, and beyond it wherever the soil moves (wake_neighbor_speed_mps). With
# 0.12 m ahead and no waking by neighbours the draught read 1374 N against the full 833 N
# (mean of beds 1401-1403): the frozen soil ahead was a rigid wall. The sweep stops 0.12 m before the far wall: closer, the soil it pushes
# is squeezed against the wall beyond max_overlap_fraction (blow-up on bed 1401).
twin:
  scene_file: region_scene.yaml
  tool: sweep
  measured_meshes: [../../../../config/tools/sweep_small.stl]
  bed_cache_dir: /tmp/soilbin_twin_beds
  box_start_bin_x_m: 1.0
  tool_start_box_x_m: 0.02
  tool_end_margin_m: 0.12
  tool_depth_override_m: 0.04
  output_period_s: 0.01
  place_sensor: false
  active_region:
    ahead_m: 0.2
    behind_m: 0.12
    half_width_m: 0.06
    below_m: 0.04
    wake_margin_m: 0.01
    refreeze_below_speed_mps: 0.01
    wake_neighbor_speed_mps: 0.02
