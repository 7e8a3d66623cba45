# SPDX-License-Identifier: MIT
soilbin_add_unit_test(twin_tests SOURCES twin_config_test.cpp LIBS soilbin_twin_replay soilbin_compare)
