# SPDX-License-Identifier: MIT
add_library(soilbin_fusion
  attitude_math.cpp
  fusion_config.cpp
  kinematic_smoother.cpp
  pass_trajectory.cpp
  rest_detector.cpp
  sample_buffer.cpp
  trajectory_fusion.cpp
  trajectory_metrics.cpp)
target_link_libraries(soilbin_fusion PUBLIC soilbin_core Eigen3::Eigen)
