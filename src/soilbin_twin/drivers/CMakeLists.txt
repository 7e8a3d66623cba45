# SPDX-License-Identifier: MIT
# Hardware side: LCM only, no ROS.
add_library(soilbin_drivers daq_config.cpp virtual_bin.cpp lcm_daq.cpp)
target_link_libraries(soilbin_drivers PUBLIC soilbin_sensors soilbin_lcmtypes)
