# SPDX-License-Identifier: MIT
# bench_scene.yaml with the contact model of the LIGGGHTS decks (bench/dem/liggghts/
# in.materials: hooke/hysteresis + sjkr + epsd2, no particle-wall cohesion) instead of the
# paper's EDEM model, so that bench/dem/run.sh can tell the two engines' tool forces apart
# from the two models' (bench/dem/README.md, "The two contact models"):
# - rolling: epsd (elastic-plastic spring, torque capped at mu_r R* F_n with R* = r/2 for
#   equal spheres, as LIGGGHTS) instead of EDEM's constant torque mu_r F_n R_i;
# - cohesion area: the geometric lens (sjkr) instead of EDEM's original 2 pi R delta;
# - particle-wall cohesion 0 (paper_materials_spheres_liggghts_model.yaml).
# Not mapped: LIGGGHTS' normal dashpot and its k2 growing with the plastic depth.
dem:
  materials_file: paper_materials_spheres_liggghts_model.yaml
  time_step_fraction_of_rayleigh: 0.2    # (0, 1]: EDEM-style fraction of the Rayleigh step
  gravity_m_per_s2: [0.0, 0.0, -9.81]
  neighbor_skin_m: 0.002                 # Verlet skin [m], (0, 1)
  model:
    damping_factor_mode: tangential      # tangential | tangential_and_normal
    cohesion_area: lens                  # edem_original (2 pi R delta) | edem_v2 | lens
    rolling_model: epsd                  # constant_torque (EDEM standard) | epsd | none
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
