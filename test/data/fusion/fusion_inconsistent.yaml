# SPDX-License-Identifier: MIT
# Each value in range, but the margins trim away a whole shortest rest.
fusion:
  rest_detector:
    window_s: 0.1
    min_rest_s: 0.1
    margin_s: 0.2
