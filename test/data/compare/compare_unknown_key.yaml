# SPDX-License-Identifier: MIT
compare:
  pass:
    steady_start_m: 0.5
