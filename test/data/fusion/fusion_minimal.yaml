# SPDX-License-Identifier: MIT
# The smallest valid file: every key takes its default.
fusion: {}
