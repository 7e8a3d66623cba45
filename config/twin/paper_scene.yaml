# SPDX-License-Identifier: MIT
# The paper's bed (section 2.9): 3 x 0.7 x 0.5 m of spheres of 2900 kg/m^3 (Tables 1-2),
# filled to 0.45 m (about 3.5e5 spheres), the displacement sensor 0.2 m deep in the middle
# of the measuring section. A full pass here is about 2e11 particle-steps: hours on a
# workstation (README "Bed sizes"); the small beds of this folder are for tests and the demo.
dem:
  materials_file: ../dem/paper_materials_spheres.yaml
  time_step_fraction_of_rayleigh: 0.2
  gravity_m_per_s2: [0.0, 0.0, -9.81]
  neighbor_skin_m: 0.002
  max_overlap_fraction: 0.9
  # The soil against the sensor (K1 = 5 R* min(Y): the sensor's Y = 5.35e5 Pa, Table 1) is 14
  # times softer than soil against soil: where the HP's pile presses the sensor, a soil sphere
  # indents a sensor element by more than its own radius (F / K1; EDEM has no such guard).
  # Guard that pair at 1.9 soil radii (README "Paper-geometry benchmark").
  pair_max_overlap_fraction:
    - {material_a: sandy_soil, material_b: displacement_sensor, max_overlap_fraction: 1.9}
bed:
  box_m: [3.0, 0.7, 0.5]
  fill_height_m: 0.45
  estimated_solid_fraction: 0.55
  radius_min_m: 0.006965
  radius_max_m: 0.00735
  particle_material: sandy_soil
  wall_material: wall_and_tools
  seed: 1
  deposition_time_step_factor: 2.0
  settle_max_speed_mps: 0.05
  settle_check_interval_s: 0.05
  settle_max_time_s: 3.0
sensor:
  material: displacement_sensor
  mass_kg: 0.0856
  spheres:
    - {offset_m: [-0.015, 0.0, 0.0], radius_m: 0.015}
    - {offset_m: [0.0, 0.0, 0.0], radius_m: 0.015}
    - {offset_m: [0.015, 0.0, 0.0], radius_m: 0.015}
  center_xy_m: [1.5, 0.35]
  depth_m: 0.2
  trench_length_m: 0.08
