# SPDX-License-Identifier: MIT
# Benchmark program (prints figures; no timing assertions anywhere in tests).
add_executable(dem_bench dem_bench.cpp)
target_link_libraries(dem_bench PRIVATE soilbin_dem)
