# SPDX-License-Identifier: MIT
# The diagnosis of `make demo`: the small-bed pass set (HP with the buried sensor, sweep,
# VP), the catalog of physical effects (src/soilbin_twin/dem/effects/), the beds that make
# the noise floor, and the calibrator. Nothing here names what the data lack: the catalog
# is every effect the engine has. Fingerprint steps are of the size of a visible effect: a
# much smaller step changes a small bed less than the chaos of its contact network does.
diagnosis:
  compare_file: ../twin/compare_set_small.yaml
  pass_set_file: ../twin/pass_set_small.yaml
  baseline_seed: 101
  replicate_seeds: [102, 103, 104, 105, 106]
  # beds each fingerprint is measured on (the baseline's and the first replicates'), 1 .. 1 + replicates;
  # the scatter of a fingerprint's runs falls as 1/beds (README "Diagnosis", item 3)
  fingerprint_beds: 1
  catalog:
    - {effect: depth_compaction, parameter: cohesion_gradient_j_per_m4, step: 5.0e+6, lower: 0.0, upper: 4.0e+7,
       fixed: {reference_height_m: 0.11}}           # the small bed's surface in the DEM box
    - {effect: soil_tool_adhesion, parameter: energy_density_j_per_m3, step: 8.0e+5, lower: 0.0, upper: 6.0e+6}
    - {effect: rate_dependent_damping, parameter: viscosity_pa_s, step: 600.0, lower: 0.0, upper: 3000.0}
    - {effect: capillary_cohesion, parameter: surface_tension_n_per_m, step: 50.0, lower: 0.0, upper: 250.0}
    - {effect: soil_tool_friction, parameter: friction_increase, step: 0.3, lower: 0.0, upper: 1.5}
  calibrator: {algorithm: LN_BOBYQA, max_evaluations: 6, xtol_rel: 0.02}
