# expect: twin.measured_meshes
twin:
  scene_file: ../../../config/twin/small_scene.yaml
  tool: hp
  measured_meshes: [no_such_cone.stl]
  box_start_bin_x_m: 1.32
