# SPDX-License-Identifier: MIT
# The scene of the LIGGGHTS deck tests (test/unit/twin/liggghts_deck_test.cpp): the paper's
# soil spheres (config/dem/paper_materials_spheres.yaml, EDEM model) in a 0.12 x 0.08 x 0.1 m
# box, 200 spheres settled for at most 0.5 s, so that LIGGGHTS runs it in seconds.
dem:
  materials_file: ../../../../config/dem/paper_materials_spheres.yaml
  time_step_fraction_of_rayleigh: 0.2
  gravity_m_per_s2: [0.0, 0.0, -9.81]
  neighbor_skin_m: 0.002
bed:
  box_m: [0.12, 0.08, 0.1]
  particle_count: 200
  radius_min_m: 0.006965
  radius_max_m: 0.00735
  particle_material: sandy_soil
  wall_material: wall_and_tools
  seed: 1001
  deposition_time_step_factor: 2.0
  settle_max_speed_mps: 0.05
  settle_check_interval_s: 0.02
  settle_max_time_s: 0.5
