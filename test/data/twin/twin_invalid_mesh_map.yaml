# expect: twin.measured_meshes' entry 0 = a map (line 8)
# SPDX-License-Identifier: MIT
# A map where an STL file name belongs (the reliability campaign's case: it gave a bare
# yaml-cpp "bad conversion").
twin:
  scene_file: ../../../config/twin/small_scene.yaml
  tool: hp
  measured_meshes: [{file: ../../../config/tools/hp_cone.stl}]
  box_start_bin_x_m: 1.32
