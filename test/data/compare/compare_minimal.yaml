# SPDX-License-Identifier: MIT
compare: {}
