# SPDX-License-Identifier: MIT
# The paper's pass set on its 3 x 0.7 x 0.5 m bed (config only here: hours per pass).
pass_set:
  hp: paper_hp.yaml
  sweep: paper_sweep.yaml
  vp: paper_vp.yaml
