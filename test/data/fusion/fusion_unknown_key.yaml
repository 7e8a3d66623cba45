# SPDX-License-Identifier: MIT
# A misspelt key: must be refused as unknown.
fusion:
  rest_detector:
    window_sec: 0.1
