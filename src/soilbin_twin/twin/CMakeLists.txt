# SPDX-License-Identifier: MIT
# The digital twin's replay of a measured pass (no ROS).
add_library(soilbin_twin_replay twin_config.cpp twin_replay.cpp)
target_link_libraries(soilbin_twin_replay PUBLIC soilbin_dem soilbin_core)
