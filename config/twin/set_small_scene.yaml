# SPDX-License-Identifier: MIT
# The small bed of the diagnosis demo: spheres of 2900 kg/m^3 (paper Tables 1-2) in a
# 0.24 x 0.16 x 0.15 m box filled to 0.11 m (about 1 500 spheres); the displacement sensor
# 0.03 m deep in the middle, 0.045 m above the HP cone's axis (the paper: 0.05 m). One bed
# (per seed) serves the HP, sweep and VP scenarios of config/twin/pass_set_small.yaml.
dem:
  materials_file: ../dem/paper_materials_spheres.yaml
  time_step_fraction_of_rayleigh: 0.2     # the paper's 20 % of the Rayleigh step
  gravity_m_per_s2: [0.0, 0.0, -9.81]
  neighbor_skin_m: 0.002
  max_overlap_fraction: 0.95              # soft soil-sensor contacts (see small_scene.yaml) under a strengthened soil
bed:
  box_m: [0.24, 0.16, 0.15]
  fill_height_m: 0.11
  estimated_solid_fraction: 0.55
  radius_min_m: 0.006965
  radius_max_m: 0.00735
  particle_material: sandy_soil
  wall_material: wall_and_tools
  seed: 101                               # replaced by the diagnosis (baseline and replicate beds)
  deposition_time_step_factor: 2.0
  settle_max_speed_mps: 0.05
  settle_check_interval_s: 0.02
  settle_max_time_s: 1.0
sensor:
  material: displacement_sensor
  mass_kg: 0.0856
  spheres:
    - {offset_m: [-0.015, 0.0, 0.0], radius_m: 0.015}
    - {offset_m: [0.0, 0.0, 0.0], radius_m: 0.015}
    - {offset_m: [0.015, 0.0, 0.0], radius_m: 0.015}
  center_xy_m: [0.12, 0.08]
  depth_m: 0.03
  trench_length_m: 0.08
