# SPDX-License-Identifier: MIT
soilbin_add_unit_test(drivers_tests
  SOURCES virtual_bin_test.cpp daq_config_test.cpp lcm_daq_test.cpp
  LIBS soilbin_drivers)
