# SPDX-License-Identifier: MIT
# The pass set of the diagnosis demo on the small bed (one bed per seed for all three).
pass_set:
  hp: set_small_hp.yaml
  sweep: set_small_sweep.yaml
  vp: set_small_vp.yaml
