# SPDX-License-Identifier: MIT
# Diagnosis on the tiny bed (twin_diagnosis_e2e_test, bench/diagnosis): the five effects every
# soilbin program registers; the e2e test adds its own one-file effect
# (test/unit/twin/particle_interlocking_effect.cpp, registered in that test only). Fingerprint steps
# are of the size of a visible effect: a much smaller step changes the tiny bed less than
# the chaos of the contact network does, and its fingerprint drowns in noise.
diagnosis:
  compare_file: compare_tiny.yaml
  pass_set_file: pass_set_tiny.yaml
  baseline_seed: 1001
  replicate_seeds: [1002, 1003, 1004, 1005, 1006, 1007]
  # each fingerprint is the mean over the baseline's bed and the first two replicates': the
  # tiny bed is chaotic, so one pair of runs differs by two beds' noise whatever the effect
  fingerprint_beds: 3
  catalog:
    - {effect: depth_compaction, parameter: cohesion_gradient_j_per_m4, step: 6.0e+6, lower: 0.0, upper: 4.0e+7,
       fixed: {reference_height_m: 0.09}}
    - {effect: soil_tool_adhesion, parameter: energy_density_j_per_m3, step: 8.0e+5, lower: 0.0, upper: 6.0e+6}
    - {effect: rate_dependent_damping, parameter: viscosity_pa_s, step: 600.0, lower: 0.0, upper: 3000.0}
    - {effect: capillary_cohesion, parameter: surface_tension_n_per_m, step: 50.0, lower: 0.0, upper: 400.0}
    - {effect: soil_tool_friction, parameter: friction_increase, step: 0.3, lower: 0.0, upper: 1.5}
  calibrator: {algorithm: LN_BOBYQA, max_evaluations: 7, xtol_rel: 0.02}
  selection: {top_k: 2}   # the two best screened candidates are calibrated (CI time)
