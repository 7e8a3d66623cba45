# SPDX-License-Identifier: MIT
# soilbin_dem: the DEM engine (core layer, no ROS).
add_library(soilbin_dem
  materials.cpp
  time_step.cpp
  triangle_mesh.cpp
  clump_template.cpp
  motion_profile.cpp
  simulation.cpp
  scene_config.cpp
  bed_builder.cpp
  effects/registry.cpp
  effects/soil_tool_adhesion_effect.cpp
  effects/depth_compaction_effect.cpp)
target_link_libraries(soilbin_dem PUBLIC soilbin_core Eigen3::Eigen OpenMP::OpenMP_CXX)
# sqrt without the errno branch: same correctly rounded results (hashes unchanged), faster
# inner loops. No -ffast-math / -march here: they would change the pinned results.
target_compile_options(soilbin_dem PRIVATE -fno-math-errno)
