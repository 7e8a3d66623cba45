# SPDX-License-Identifier: MIT
pass_set:
  hp: tiny_hp.yaml
  sweep: tiny_sweep.yaml
  vp: tiny_vp.yaml
