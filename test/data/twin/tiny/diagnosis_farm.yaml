# SPDX-License-Identifier: MIT
# The smallest whole diagnosis on the tiny bed (diagnose_farm_test.sh: serial, --processes 2 and
# mpirun -np 2 must agree evaluation by evaluation): 1 baseline + 3 replicates + 2 fingerprints,
# then the two candidates calibrated side by side, at most 4 evaluations each (14 in all).
diagnosis:
  compare_file: compare_tiny.yaml
  pass_set_file: pass_set_tiny.yaml
  baseline_seed: 1001
  replicate_seeds: [1002, 1003, 1004]
  fingerprint_beds: 1
  catalog:
    - {effect: capillary_cohesion, parameter: surface_tension_n_per_m, step: 50.0, lower: 0.0, upper: 400.0}
    - {effect: soil_tool_friction, parameter: friction_increase, step: 0.3, lower: 0.0, upper: 1.5}
  calibrator: {algorithm: LN_BOBYQA, max_evaluations: 4, xtol_rel: 0.02}
  selection: {top_k: 2}
