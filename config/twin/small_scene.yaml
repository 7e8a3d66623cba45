# SPDX-License-Identifier: MIT
# A small bed for tests and the demo: spheres of 2900 kg/m^3 (paper Tables 1-2) in a
# 0.32 x 0.14 x 0.2 m box (about 2 600 spheres), the displacement sensor 0.06 m deep.
# The paper's bed (3 x 0.7 x 0.5 m, about 3.5e5 spheres) uses the same materials file.
dem:
  materials_file: ../dem/paper_materials_spheres.yaml
  time_step_fraction_of_rayleigh: 0.2
  gravity_m_per_s2: [0.0, 0.0, -9.81]
  neighbor_skin_m: 0.002
  # Soil-sensor contacts are soft (Y = 5.35e5 Pa via min(), K1 = 5 R* Y = 1.3e4 N/m, paper
  # Table 1): under the HP's push a 50 N contact overlaps 4 mm, 60 % of a soil radius.
  max_overlap_fraction: 0.9
bed:
  box_m: [0.32, 0.14, 0.2]
  fill_height_m: 0.15                    # target bed height [m]
  estimated_solid_fraction: 0.55
  radius_min_m: 0.006965
  radius_max_m: 0.00735
  particle_material: sandy_soil
  wall_material: wall_and_tools
  seed: 11
  deposition_time_step_factor: 2.0
  settle_max_speed_mps: 0.05
  settle_check_interval_s: 0.02
  settle_max_time_s: 1.0
sensor:
  material: displacement_sensor
  mass_kg: 0.0856
  spheres:                               # same stand-in as config/dem/sensor_scene_2900.yaml
    - {offset_m: [-0.015, 0.0, 0.0], radius_m: 0.015}
    - {offset_m: [0.0, 0.0, 0.0], radius_m: 0.015}
    - {offset_m: [0.015, 0.0, 0.0], radius_m: 0.015}
  center_xy_m: [0.16, 0.07]
  depth_m: 0.06
  trench_length_m: 0.08
