# SPDX-License-Identifier: MIT
# The bed of the active-region accuracy check (twin_active_region_test): the tiny test bed
# (test/data/twin/tiny/tiny_scene.yaml) made 0.5 m long, so that a region travelling with the
# HP or the sweep leaves part of it frozen; the sensor 0.025 m deep at box x 0.3 m.
dem:
  materials_file: ../../../../config/dem/paper_materials_spheres.yaml
  time_step_fraction_of_rayleigh: 0.2
  gravity_m_per_s2: [0.0, 0.0, -9.81]
  neighbor_skin_m: 0.002
  max_overlap_fraction: 0.95
  threads: 1
bed:
  box_m: [0.5, 0.12, 0.12]
  fill_height_m: 0.09
  estimated_solid_fraction: 0.55
  radius_min_m: 0.006965
  radius_max_m: 0.00735
  particle_material: sandy_soil
  wall_material: wall_and_tools
  seed: 1401
  deposition_time_step_factor: 2.0
  settle_max_speed_mps: 0.05
  settle_check_interval_s: 0.02
  settle_max_time_s: 0.8
sensor:
  material: displacement_sensor
  mass_kg: 0.0856
  spheres:
    - {offset_m: [-0.015, 0.0, 0.0], radius_m: 0.015}
    - {offset_m: [0.0, 0.0, 0.0], radius_m: 0.015}
    - {offset_m: [0.015, 0.0, 0.0], radius_m: 0.015}
  center_xy_m: [0.3, 0.06]
  depth_m: 0.025
  trench_length_m: 0.08
