# SPDX-License-Identifier: MIT
soilbin_add_unit_test(core_tests
  SOURCES yaml_config_test.cpp truth_run_test.cpp device_clock_mapper_test.cpp
          sequence_tracker_test.cpp layering_test.cpp tool_geometry_test.cpp
  LIBS soilbin_core)
# The repository stands on its own: no path outside the checkout, every cited document and
# section present (reads the source tree through git ls-files).
soilbin_add_unit_test(repository_guard_test SOURCES repository_guard_test.cpp)
