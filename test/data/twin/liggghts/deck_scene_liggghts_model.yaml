# SPDX-License-Identifier: MIT
# The scene of the cross-engine test (liggghts_deck_test.cpp, LiggghtsRun.BothEnginesFromOurBed...):
# deck_scene.yaml with the contact model both engines have (config/dem/bench_scene_liggghts_model.yaml):
# EPSD rolling (LIGGGHTS epsd2), cohesion on the lens area (sjkr), tangential damping only.
dem:
  materials_file: ../../../../config/dem/paper_materials_spheres_liggghts_model.yaml
  time_step_fraction_of_rayleigh: 0.2
  gravity_m_per_s2: [0.0, 0.0, -9.81]
  neighbor_skin_m: 0.002
  # The HP cone squeezes spheres against the floor of this shallow bed; with EPSD rolling an
  # overlap reaches 0.30 r there (beds 1002, 1004) on the hysteretic spring's soft loading
  # branch. LIGGGHTS has no such guard (not carried over, docs/LIGGGHTS.md): ours is raised
  # from 0.3 so that both engines run the same pass.
  max_overlap_fraction: 0.5
  model:
    damping_factor_mode: tangential
    cohesion_area: lens
    rolling_model: epsd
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
