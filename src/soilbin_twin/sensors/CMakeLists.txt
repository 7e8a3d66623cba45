# SPDX-License-Identifier: MIT
add_library(soilbin_sensors imu_model.cpp strain_gauge_model.cpp cart_model.cpp)
target_link_libraries(soilbin_sensors PUBLIC soilbin_core)
