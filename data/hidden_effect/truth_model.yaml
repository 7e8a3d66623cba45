# SPDX-License-Identifier: MIT
# The truth model of the bundled measured pass set (scripts/make_hidden_dataset.sh): the
# baseline DEM plus the hidden effect(s) below, on a bed seed the diagnosis does not use.
# The demo's diagnosis config (config/diagnosis/demo.yaml) does not read this file.
truth_model:
  seed: 907
  effects:   # `soilbin twin --effect` syntax: NAME:KEY=VALUE[,KEY=VALUE...]
    - "capillary_cohesion:surface_tension_n_per_m=120"
