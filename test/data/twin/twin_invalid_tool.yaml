# expect: twin.tool
twin:
  scene_file: ../../../config/twin/small_scene.yaml
  tool: plough
  measured_meshes: [../../../config/tools/hp_cone.stl]
  box_start_bin_x_m: 1.32
