# expect: unknown key 'twin.speed_mps'
twin:
  scene_file: ../../../config/twin/small_scene.yaml
  tool: hp
  measured_meshes: [../../../config/tools/hp_cone.stl]
  box_start_bin_x_m: 1.32
  speed_mps: 0.5
