# SPDX-License-Identifier: MIT
# A negative window: must be refused naming the file, key, value and range.
fusion:
  rest_detector:
    window_s: -0.1
