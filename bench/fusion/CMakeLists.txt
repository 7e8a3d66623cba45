# SPDX-License-Identifier: MIT
add_executable(fusion_bench fusion_bench.cpp)
target_link_libraries(fusion_bench PRIVATE soilbin_fusion soilbin_sensors)
