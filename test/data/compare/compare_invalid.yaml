# SPDX-License-Identifier: MIT
compare:
  attribution:
    degenerate_cosine: 1.5
