# SPDX-License-Identifier: MIT
# Twin scene: spheres of 2900 kg/m^3 (paper Tables 1-2) in the soil-bin section with the
# buried displacement sensor (paper: 0.0856 kg clump at 0.2 m depth, trench 0.08 m long).
dem:
  materials_file: paper_materials_spheres.yaml
  time_step_fraction_of_rayleigh: 0.2
  gravity_m_per_s2: [0.0, 0.0, -9.81]
  neighbor_skin_m: 0.002
bed:
  box_m: [0.6, 0.3, 0.45]
  fill_height_m: 0.32                    # target bed height [m]
  estimated_solid_fraction: 0.55         # (0, 0.74]: turns the height into a particle count
  radius_min_m: 0.006965
  radius_max_m: 0.00735
  particle_material: sandy_soil
  wall_material: wall_and_tools
  seed: 7
  deposition_time_step_factor: 2.0
  settle_max_speed_mps: 0.05
  settle_check_interval_s: 0.02
  settle_max_time_s: 1.5
sensor:
  material: displacement_sensor
  mass_kg: 0.0856                        # measured (paper Table 1) [kg]
  # ASSUMPTION: the paper's sensor clump (Fig. 5c) is not dimensioned; three 15 mm spheres
  # in a row (60 mm x 30 mm envelope) stand in for it. Offsets [m] in the sensor frame.
  spheres:
    - {offset_m: [-0.015, 0.0, 0.0], radius_m: 0.015}
    - {offset_m: [0.0, 0.0, 0.0], radius_m: 0.015}
    - {offset_m: [0.015, 0.0, 0.0], radius_m: 0.015}
  center_xy_m: [0.3, 0.15]               # horizontal position [m]
  depth_m: 0.2                           # centre depth below the settled surface [m]
  trench_length_m: 0.08                  # along x [m], the trench spans the bin width
