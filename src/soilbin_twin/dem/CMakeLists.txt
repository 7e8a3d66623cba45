# SPDX-License-Identifier: MIT
# soilbin_dem: the DEM engine (core layer, no ROS).
# Every effects/*_effect.cpp is compiled in: adding an effect is one file plus its row in
# effects/registry.cpp (no CMake edit; CONFIGURE_DEPENDS picks the new file up).
file(GLOB SOILBIN_EFFECT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/effects/*_effect.cpp)
add_library(soilbin_dem
  materials.cpp
  time_step.cpp
  triangle_mesh.cpp
  clump_template.cpp
  motion_profile.cpp
  simulation.cpp
  engine/neighbor_list.cpp
  engine/active_region.cpp
  engine/geometry_contacts.cpp
  engine/pair_pass.cpp
  engine/clump_integration.cpp
  engine/effects_pass.cpp
  engine/checkpoint.cpp
  engine/pair_kernel.cpp
  engine/pair_kernel_avx2.cpp
  scene_config.cpp
  bed_builder.cpp
  effects/registry.cpp
  effects/effect_stability.cpp
  ${SOILBIN_EFFECT_SOURCES})
target_link_libraries(soilbin_dem PUBLIC soilbin_core Eigen3::Eigen OpenMP::OpenMP_CXX)
# sqrt without the errno branch: same correctly rounded results (hashes unchanged), faster
# inner loops. No -ffast-math / -march here: they would change the pinned results.
target_compile_options(soilbin_dem PRIVATE -fno-math-errno)
# The SIMD pair kernel: no contraction into FMA anywhere in it (bitwise equal to the
# scalar contact law); the AVX2 copy is chosen at run time (__builtin_cpu_supports).
set_source_files_properties(engine/pair_kernel.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off;-Wno-psabi")
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  set_source_files_properties(engine/pair_kernel_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-mno-fma;-ffp-contract=off;-Wno-psabi")
endif()
