# SPDX-License-Identifier: MIT
# Reference benchmark scene (issue 4): about 20 000 spheres settled in a 0.6 x 0.3 x 0.35 m
# bin, the paper's soil parameters (Tables 1-2), dt = 20 % of the Rayleigh step (9.18e-6 s).
# The bin and radius range of the LIGGGHTS decks in bench/dem/liggghts/ (in.deposit);
# bench/dem/run.sh times it on the bed LIGGGHTS deposits and, with BULK=1, deposits this
# scene's own bed (bench/dem/README.md).
dem:
  materials_file: paper_materials_spheres.yaml
  time_step_fraction_of_rayleigh: 0.2    # (0, 1]: EDEM-style fraction of the Rayleigh step
  gravity_m_per_s2: [0.0, 0.0, -9.81]
  neighbor_skin_m: 0.002                 # Verlet skin [m], (0, 1)
  model:
    damping_factor_mode: tangential      # tangential | tangential_and_normal
    cohesion_area: edem_original         # edem_original (2 pi R delta) | edem_v2 | lens
    rolling_model: constant_torque       # constant_torque (EDEM standard) | epsd | none
bed:
  box_m: [0.6, 0.3, 0.35]                # inner size of the bin [m]: floor and four walls
  particle_count: 20000                  # spheres, [0, 5e7]; 0: from fill_height_m
  radius_min_m: 0.006965                 # uniform radius distribution [m] (paper 6.965-7.35 mm)
  radius_max_m: 0.00735
  particle_material: sandy_soil
  wall_material: wall_and_tools
  particle_shape: sphere                 # sphere | paper_clump
  seed: 49979687                         # lattice jitter and radii; fixed, never from the clock
  deposition_time_step_factor: 2.0       # [1, 4]: the deposit runs at 2 x dt (still checked)
  settle_max_speed_mps: 0.05             # settled when every particle is slower [m/s]
  settle_check_interval_s: 0.02          # [s]
  settle_max_time_s: 1.5                 # give up after [s]
