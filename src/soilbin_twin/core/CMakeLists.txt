# SPDX-License-Identifier: MIT
add_library(soilbin_core digest.cpp yaml_config.cpp device_clock_mapper.cpp sequence_tracker.cpp truth_run.cpp analytic_truth.cpp pass_record.cpp tool_geometry.cpp)
target_include_directories(soilbin_core PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(soilbin_core PUBLIC Eigen3::Eigen yaml-cpp)
